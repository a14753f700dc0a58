// describePointCloud: the facts `mapstation info` prints about a cloud file.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "cloud_decoding.hpp"
#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::io {
namespace {

std::string fixed(double v, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

}  // namespace

CloudFileInfo describePointCloud(const std::filesystem::path& file, const CloudReadOptions& options) {
  CloudFileInfo info;
  info.file = file;
  info.format = cloudFormatFromPath(file);
  info.file_bytes = fileSizeOrFail(file);
  ReadReport report;
  detail::DecodedCloud decoded = detail::decodeCloudFile(file, options, &report);
  const geometry::PointCloud& cloud = decoded.cloud;
  info.encoding = std::move(decoded.encoding);
  info.fields = std::move(decoded.fields);
  info.point_count = cloud.size();
  info.dropped_non_finite = report.dropped_non_finite;
  info.bounds = cloud.bounds();
  info.has_intensity = cloud.hasIntensity();
  info.has_rgb = cloud.hasRgb();
  if (cloud.hasTime()) {
    const auto [lo, hi] = std::minmax_element(cloud.time.begin(), cloud.time.end());
    if (lo != cloud.time.end()) {
      info.time_min = *lo;
      info.time_max = *hi;
    }
  }
  info.warnings = std::move(report.warnings);
  if (cloud.empty()) info.warnings.push_back("the file holds no points");
  return info;
}

std::string CloudFileInfo::summary() const {
  std::ostringstream out;
  out << "file: " << file.string() << " (" << file_bytes << " bytes)\n";
  out << "format: " << encoding << "\n";
  out << "fields: " << joined(fields) << "\n";
  out << "points: " << point_count;
  if (dropped_non_finite > 0) out << " (" << dropped_non_finite << " with NaN/Inf coordinates dropped)";
  out << "\n";
  if (!bounds.isEmpty()) {
    const Eigen::Vector3d lo = bounds.min(), hi = bounds.max();
    out << "bounds: x " << fixed(lo.x()) << " .. " << fixed(hi.x()) << ", y " << fixed(lo.y()) << " .. "
        << fixed(hi.y()) << ", z " << fixed(lo.z()) << " .. " << fixed(hi.z()) << " m\n";
  }
  if (time_min && time_max) {
    out << "time: " << fixed(*time_min, 6) << " .. " << fixed(*time_max, 6) << " (span "
        << fixed(*time_max - *time_min, 6) << ")\n";
  }
  for (const auto& w : warnings) out << "warning: " << w << "\n";
  return out.str();
}

}  // namespace mapstation::io
