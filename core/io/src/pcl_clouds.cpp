// PCD writing through PCL: the only translation unit that includes PCL (each one
// costs ~30 s to compile). Reading is our own code (pcd_body.cpp, ply_body.cpp). PCL's console
// output is silenced so our IoError is the one message.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cstring>

#include "cloud_decoding.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io::detail {
namespace {

using pcl::PCLPointField;

void silencePcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }

std::size_t datatypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case PCLPointField::INT8:
    case PCLPointField::UINT8: return 1;
    case PCLPointField::INT16:
    case PCLPointField::UINT16: return 2;
    case PCLPointField::INT32:
    case PCLPointField::UINT32:
    case PCLPointField::FLOAT32: return 4;
    case PCLPointField::INT64:
    case PCLPointField::UINT64:
    case PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

void addField(pcl::PCLPointCloud2& blob, const char* name, std::uint8_t datatype) {
  PCLPointField f;
  f.name = name;
  f.offset = blob.point_step;
  f.datatype = datatype;
  f.count = 1;
  blob.fields.push_back(f);
  blob.point_step += static_cast<std::uint32_t>(datatypeSize(datatype));
}

template <typename T>
void store(std::uint8_t* p, T value) {
  std::memcpy(p, &value, sizeof value);
}

pcl::PCLPointCloud2 toBlob(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                           bool double_coordinates) {
  if (!cloud.isConsistent()) fail(file, "cannot write: the cloud's fields differ in length");
  pcl::PCLPointCloud2 blob;
  const auto coordinate = double_coordinates ? PCLPointField::FLOAT64 : PCLPointField::FLOAT32;
  for (const char* axis : {"x", "y", "z"}) addField(blob, axis, coordinate);
  if (cloud.hasIntensity()) addField(blob, "intensity", PCLPointField::FLOAT32);
  // Time is float64: absolute times (LAS gps_time, unix seconds) need its precision.
  if (cloud.hasTime()) addField(blob, "time", PCLPointField::FLOAT64);
  blob.width = static_cast<std::uint32_t>(cloud.size());
  blob.height = 1;
  blob.is_bigendian = false;
  blob.row_step = blob.point_step * blob.width;
  blob.data.resize(std::size_t(blob.row_step));
  bool dense = true;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* p = blob.data.data() + i * blob.point_step;
    const Eigen::Vector3d& v = cloud.points[i];
    dense = dense && v.allFinite();
    for (int k = 0; k < 3; ++k) {
      if (double_coordinates) store(p + blob.fields[k].offset, v[k]);
      else store(p + blob.fields[k].offset, static_cast<float>(v[k]));
    }
    std::size_t next = 3;
    if (cloud.hasIntensity()) store(p + blob.fields[next++].offset, cloud.intensity[i]);
    if (cloud.hasTime()) store(p + blob.fields[next++].offset, cloud.time[i]);
  }
  blob.is_dense = dense;
  return blob;
}

// PCL writes to a path itself, so we give it the temporary path and rename on success.
template <typename Write>
void writeViaTemporary(const std::filesystem::path& file, const char* what, Write write) {
  const auto temporary = temporaryPathFor(file);
  silencePcl();
  int rc = -1;
  std::string why;
  try {
    rc = write(temporary.string());
  } catch (const std::exception& e) {
    why = std::string(": ") + e.what();
  }
  if (rc < 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    fail(file, std::string("PCL could not write the ") + what + " file" + why);
  }
  commitTemporary(temporary, file);
}

}  // namespace

void writePcdWithPcl(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                     PcdEncoding encoding, bool double_coordinates) {
  const pcl::PCLPointCloud2 blob = toBlob(file, cloud, double_coordinates);
  writeViaTemporary(file, "PCD", [&](const std::string& path) {
    pcl::PCDWriter writer;
    const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
    const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
    switch (encoding) {
      // 17 significant digits round-trip every float64 (and so every float32) exactly.
      case PcdEncoding::Ascii: return writer.writeASCII(path, blob, origin, orientation, 17);
      case PcdEncoding::Binary: return writer.writeBinary(path, blob, origin, orientation);
      default: return writer.writeBinaryCompressed(path, blob, origin, orientation);
    }
  });
}

}  // namespace mapstation::io::detail
