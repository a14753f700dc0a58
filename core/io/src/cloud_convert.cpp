// Point file conversion (see cloud_convert.hpp): read, decide what the output keeps, write.
#include "mapstation/io/cloud_convert.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "mapstation/io/error.hpp"
#include "mapstation/io/las.hpp"

namespace mapstation::io {
namespace {

// float32 spacing passes 1 mm at 2^14 m (about 16 km); above 10 km we say so.
constexpr double kFloat32MillimetreLimit = 1.0e4;

bool lasHasTime(int point_format) { return point_format == 1 || point_format == 3 || point_format >= 6; }
bool lasHasRgb(int point_format) { return point_format == 2 || point_format == 3 || point_format == 7 || point_format == 8; }

// LAS and the formats built on it (LAZ) keep what their point format holds.
bool isLasFamily(CloudFormat format) {
  return format != CloudFormat::Pcd && format != CloudFormat::Ply && format != CloudFormat::KittiBin;
}

struct Keeps {
  bool intensity = false, time = false, rgb = false;
};

Keeps keepsOf(CloudFormat format, const CloudWriteOptions& w) {
  Keeps k;
  if (format == CloudFormat::Pcd || format == CloudFormat::Ply) {
    k.intensity = k.time = true;  // our PCD and PLY writers store no colour
  } else if (format == CloudFormat::KittiBin) {
    k.intensity = w.kitti_layout == KittiBinLayout::XyzIntensity;
  } else {
    k.intensity = true;
    k.time = lasHasTime(w.las_point_format);
    k.rgb = lasHasRgb(w.las_point_format);
  }
  return k;
}

std::string encodingOf(CloudFormat format, const CloudWriteOptions& w) {
  switch (format) {
    case CloudFormat::Pcd:
      return std::string("PCD ") + (w.pcd_encoding == PcdEncoding::Ascii    ? "ascii"
                                    : w.pcd_encoding == PcdEncoding::Binary ? "binary"
                                                                            : "binary_compressed");
    case CloudFormat::Ply: return std::string("PLY ") + (w.ply_binary ? "binary" : "ascii");
    case CloudFormat::KittiBin: return std::string("KITTI bin ") + kittiBinLayoutName(w.kitti_layout);
    default:
      return std::string(cloudFormatName(format)) + " 1." + std::to_string(w.las_version_minor) + " point format " +
             std::to_string(w.las_point_format);
  }
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::string ConvertOptions::validate() const {
  LasWriteOptions las;
  las.version_minor = write.las_version_minor;
  las.point_format = las_point_format.value_or(write.las_version_minor >= 4 ? 6 : 1);
  las.scale = write.las_scale;
  return las.validate();
}

std::string ConvertResult::summary() const {
  std::string s = std::to_string(points) + " points " + cloudFormatName(input_format) + " -> " + output_encoding +
                  ": kept " + joined(kept);
  if (!dropped.empty()) s += "; dropped " + joined(dropped) + " (not in " + output_encoding + ")";
  if (dropped_non_finite) s += "; " + std::to_string(dropped_non_finite) + " NaN/Inf points left out";
  return s;
}

ConvertResult convertPointCloud(const std::filesystem::path& input, const std::filesystem::path& output,
                                const ConvertOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  ConvertResult r;
  r.input = input;
  r.output = output;
  // Both extensions are checked before the (possibly long) read.
  r.output_format = cloudFormatFromPath(output);
  r.input_format = cloudFormatFromPath(input);
  {
    std::error_code ec;
    const bool out_exists = std::filesystem::exists(output, ec);
    if (out_exists && std::filesystem::exists(input, ec) && std::filesystem::equivalent(input, output, ec)) {
      fail(output, "is the same file as the input " + input.string() + " (choose another OUT)");
    }
    if (out_exists && !options.force) fail(output, "already exists (use --force to replace it)");
  }

  ReadReport report;
  const geometry::PointCloud cloud = readPointCloud(input, options.read, &report);
  r.points = cloud.size();
  r.dropped_non_finite = report.dropped_non_finite;
  r.warnings = report.warnings;

  CloudWriteOptions write = options.write;
  if (options.las_point_format) {
    write.las_point_format = *options.las_point_format;
  } else if (write.las_version_minor >= 4) {
    write.las_point_format = cloud.hasRgb() ? 7 : 6;  // the LAS 1.4 formats (both with time)
  } else {
    write.las_point_format = cloud.hasTime() ? (cloud.hasRgb() ? 3 : 1) : (cloud.hasRgb() ? 2 : 0);
  }
  r.output_encoding = encodingOf(r.output_format, write);

  const Keeps keeps = keepsOf(r.output_format, write);
  r.kept.push_back("xyz");
  const auto field = [&r](bool present, bool kept, const char* name) {
    if (present) (kept ? r.kept : r.dropped).push_back(name);
  };
  field(cloud.hasIntensity(), keeps.intensity, "intensity");
  field(cloud.hasTime(), keeps.time, "time");
  field(cloud.hasRgb(), keeps.rgb, "rgb");

  // convert goes through PointCloud, which holds x y z, intensity, time and colour only: say what
  // of a LAS/LAZ input that leaves behind rather than let a user delete the original unwarned.
  if (isLasFamily(r.input_format)) {
    r.warnings.push_back(
        "only x y z, intensity, gps_time and RGB are converted: the input's classification, return numbers, scan "
        "angle, user data, point source id, extra bytes and VLRs (a CRS included) are not carried over" +
        std::string(isLasFamily(r.output_format) ? ", and coordinates are stored again at the output's scale" : ""));
  }
  // Values that change to fit the output, said rather than silently done.
  if (isLasFamily(r.output_format) && cloud.hasIntensity()) {
    for (float v : cloud.intensity) {
      if (!(v >= 0.0f && v <= 65535.0f) || v != std::round(v)) {
        r.warnings.push_back("intensity rounded and clamped to the integers 0..65535 that LAS stores");
        break;
      }
    }
  }
  const bool float32 = r.output_format == CloudFormat::KittiBin ||
                       ((r.output_format == CloudFormat::Pcd || r.output_format == CloudFormat::Ply) &&
                        !write.pcd_ply_double_coordinates);
  if (float32 && !cloud.empty()) {
    const auto box = cloud.bounds();
    if (box.min().cwiseAbs().maxCoeff() > kFloat32MillimetreLimit ||
        box.max().cwiseAbs().maxCoeff() > kFloat32MillimetreLimit) {
      r.warnings.push_back("coordinates beyond 10 km lose millimetres as float32" +
                           std::string(r.output_format == CloudFormat::KittiBin ? "" : " (store float64 instead)"));
    }
  }
  writePointCloud(output, cloud, write);
  return r;
}

}  // namespace mapstation::io
