// Choosing the reader or writer of a cloud file from its extension.
#include "mapstation/io/point_cloud_io.hpp"

#include <algorithm>
#include <cctype>

#include "cloud_decoding.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/laz.hpp"

namespace mapstation::io {
namespace {

std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string lasEncoding(const LasHeader& h) {
  return "LAS " + std::to_string(h.version_major) + "." + std::to_string(h.version_minor) + " point format " +
         std::to_string(h.point_format) + " (" + std::to_string(h.record_length) + " B/point)";
}

}  // namespace

CloudFormat cloudFormatFromPath(const std::filesystem::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".las") return CloudFormat::Las;
  if (ext == ".bin") return CloudFormat::KittiBin;
  if (ext == ".laz") return CloudFormat::Laz;
  fail(file, "unknown point cloud extension '" + file.extension().string() +
                 "' (supported: .pcd, .ply, .las, .laz, .bin)");
}

const char* cloudFormatName(CloudFormat format) {
  switch (format) {
    case CloudFormat::Pcd: return "PCD";
    case CloudFormat::Ply: return "PLY";
    case CloudFormat::Las: return "LAS";
    case CloudFormat::Laz: return "LAZ";
    case CloudFormat::KittiBin: return "KITTI bin";
  }
  return "?";
}

std::size_t dropNonFinitePoints(geometry::PointCloud& cloud, ReadReport* report) {
  const std::size_t dropped = cloud.removeNonFinite();
  if (report && dropped > 0) {
    report->dropped_non_finite += dropped;
    report->warn("dropped " + std::to_string(dropped) + " points with NaN/Inf coordinates");
  }
  return dropped;
}

namespace detail {

DecodedCloud decodeCloudFile(const std::filesystem::path& file, const CloudReadOptions& options,
                             ReadReport* report) {
  const CloudFormat format = cloudFormatFromPath(file);
  fileSizeOrFail(file);  // "file does not exist" before any format-specific message
  DecodedCloud decoded;
  switch (format) {
    case CloudFormat::Pcd:
      decoded = readPcdFile(file);
      dropNonFinitePoints(decoded.cloud, report);
      break;
    case CloudFormat::Ply:
      decoded = readPlyFile(file);
      dropNonFinitePoints(decoded.cloud, report);
      break;
    case CloudFormat::Las: {
      const LasHeader header = readLasHeader(file);
      decoded.encoding = lasEncoding(header);
      decoded.fields = lasFieldNames(header);
      decoded.cloud = readLas(file, report);
      break;
    }
    case CloudFormat::Laz: {
      const LasHeader header = readLasHeader(file);
      if (!header.compressed) {
        fail(file, "the .laz file holds uncompressed LAS point data (no compression bit in the point format byte); rename it to .las");
      }
      LazFileInfo laz;  // filled by the one read of the file
      decoded.cloud = readLaz(file, laz, report);
      decoded.encoding = "LAZ " + std::to_string(header.version_major) + "." + std::to_string(header.version_minor) +
                         " point format " + std::to_string(header.point_format) + " (" +
                         std::to_string(header.record_length) + " B/point), " + std::to_string(laz.chunk_count) +
                         (laz.chunk_count == 1 ? " chunk" : " chunks");
      decoded.fields = lasFieldNames(header);
      break;
    }
    case CloudFormat::KittiBin:
      decoded.cloud = readKittiBin(file, options.kitti_layout, report);
      decoded.encoding = std::string("KITTI bin ") + kittiBinLayoutName(options.kitti_layout);
      decoded.fields = {"x", "y", "z"};
      if (options.kitti_layout == KittiBinLayout::XyzIntensity) decoded.fields.push_back("intensity");
      break;
  }
  return decoded;
}

}  // namespace detail

geometry::PointCloud readPointCloud(const std::filesystem::path& file, ReadReport* report) {
  return readPointCloud(file, CloudReadOptions{}, report);
}

geometry::PointCloud readPointCloud(const std::filesystem::path& file, const CloudReadOptions& options,
                                    ReadReport* report) {
  return detail::decodeCloudFile(file, options, report).cloud;
}

void writePointCloud(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                     const CloudWriteOptions& options) {
  switch (cloudFormatFromPath(file)) {
    case CloudFormat::Pcd:
      detail::writePcdWithPcl(file, cloud, options.pcd_encoding, options.pcd_ply_double_coordinates);
      break;
    case CloudFormat::Ply:
      detail::writePlyFile(file, cloud, options.ply_binary, options.pcd_ply_double_coordinates);
      break;
    case CloudFormat::Las: {
      LasWriteOptions las;
      las.version_minor = options.las_version_minor;
      las.point_format = options.las_point_format;
      las.scale = options.las_scale;
      writeLas(file, cloud, las);
      break;
    }
    case CloudFormat::Laz: {
      LazWriteOptions laz;
      laz.las.version_minor = options.las_version_minor;
      laz.las.point_format = options.las_point_format;
      laz.las.scale = options.las_scale;
      laz.chunk_size = options.laz_chunk_size;
      writeLaz(file, cloud, laz);
      break;
    }
    case CloudFormat::KittiBin:
      writeKittiBin(file, cloud, options.kitti_layout);
      break;
  }
}

}  // namespace mapstation::io
