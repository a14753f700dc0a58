// LAS point records: reading them into a PointCloud and writing a PointCloud as LAS.
#include "mapstation/io/las.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <limits>
#include <vector>

#include "huge_pages.hpp"
#include "las_layout.hpp"
#include "little_endian.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/laz.hpp"

namespace mapstation::io {
namespace las = detail::las;
using detail::adviseHugePages;
using detail::kHugePageWorthIt;
using detail::loadLittleEndian;
using detail::storeLittleEndian;

namespace {

// Records are read in blocks so a large file never needs a second copy of its point data.
constexpr std::size_t kRecordsPerBlock = 1 << 16;

std::string writtenBy() { return "MapStation"; }

}  // namespace

namespace detail::las {

namespace {

// Sizes `v` to n elements, with the new part of a large buffer hinted to huge pages first (see
// huge_pages.hpp).
template <typename T>
void resizeLarge(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n && n * sizeof(T) >= kHugePageWorthIt) {
    // A fresh mapping, not touched yet; grown geometrically, since the clouds of files without
    // a chunk table are prepared chunk by chunk.
    v.reserve(std::max(n, 2 * v.capacity()));
    adviseHugePages(v.data() + v.size(), (n - v.size()) * sizeof(T));
  }
  v.resize(n);
}

}  // namespace

void prepareCloud(const LasHeader& h, std::size_t n, geometry::PointCloud& cloud) {
  const RecordLayout layout = recordLayout(h.point_format);
  resizeLarge(cloud.points, n);
  resizeLarge(cloud.intensity, n);
  if (layout.gps_time >= 0) resizeLarge(cloud.time, n);
  if (layout.rgb >= 0) resizeLarge(cloud.rgb, n);
}

void decodeRecords(const std::filesystem::path& file, const LasHeader& h, const unsigned char* records,
                   std::size_t count, std::size_t first, std::uint64_t file_offset, geometry::PointCloud& cloud) {
  const RecordLayout layout = recordLayout(h.point_format);
  for (std::size_t j = 0; j < count; ++j) {
    const unsigned char* r = records + j * h.record_length;
    const std::size_t i = first + j;
    for (int k = 0; k < 3; ++k) {
      cloud.points[i][k] = h.offset[k] + h.scale[k] * loadLittleEndian<std::int32_t>(r + 4 * k);
    }
    cloud.intensity[i] = loadLittleEndian<std::uint16_t>(r + layout.intensity);
    if (layout.gps_time >= 0) {
      const double t = loadLittleEndian<double>(r + layout.gps_time);
      if (!std::isfinite(t)) {
        const std::string problem = "gps_time of point " + std::to_string(i + 1) + " is not finite";
        if (file_offset == kNoOffset) fail(file, problem);
        failAtByte(file, file_offset + j * h.record_length + static_cast<std::uint64_t>(layout.gps_time), problem);
      }
      cloud.time[i] = t;
    }
    if (layout.rgb >= 0) {
      for (int c = 0; c < 3; ++c) cloud.rgb[i][c] = loadLittleEndian<std::uint16_t>(r + layout.rgb + 2 * c);
    }
  }
}

}  // namespace detail::las

geometry::PointCloud readLas(const std::filesystem::path& file, ReadReport* report) {
  const LasHeader h = readLasHeader(file);
  if (h.compressed) return readLaz(file, report);
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  in.seekg(static_cast<std::streamoff>(h.offset_to_points));

  // readLasHeader checked that count × record length fits in the file, so this is bounded.
  const auto n = static_cast<std::size_t>(h.point_count);
  geometry::PointCloud cloud;
  las::prepareCloud(h, n, cloud);

  // Sized by what the file holds, not by the block size alone: a header with a huge record
  // length and few points must not make us allocate gigabytes.
  std::vector<unsigned char> block(std::min(kRecordsPerBlock, n) * h.record_length);
  for (std::size_t first = 0; first < n; first += kRecordsPerBlock) {
    const std::size_t count = std::min(kRecordsPerBlock, n - first);
    const std::uint64_t block_offset = h.offset_to_points + std::uint64_t(first) * h.record_length;
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(count * h.record_length));
    if (static_cast<std::size_t>(in.gcount()) != count * h.record_length) {
      failAtByte(file, block_offset, "cannot read point records (file changed while reading?)");
    }
    las::decodeRecords(file, h, block.data(), count, first, block_offset, cloud);
  }
  (void)report;  // integer coordinates are always finite: nothing to drop
  return cloud;
}

std::string LasWriteOptions::validate() const {
  if (version_minor < 2 || version_minor > 4) {
    return "LAS version 1." + std::to_string(version_minor) + " cannot be written (1.2, 1.3 or 1.4)";
  }
  std::string why;
  if (!lasFormatAllowed(version_minor, point_format, &why)) return why;
  if (!std::isfinite(scale) || scale <= 0.0) return "LAS scale must be positive and finite";
  return {};
}

namespace detail::las {

EncodedCloud encodeCloud(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                         const LasWriteOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) fail(file, "cannot write: " + problem);
  if (!cloud.isConsistent()) fail(file, "cannot write: the cloud's fields differ in length");
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) {
      fail(file, "cannot write point " + std::to_string(i + 1) + ": LAS cannot store NaN/Inf coordinates");
    }
  }

  LasHeader h;
  h.version_minor = options.version_minor;
  h.point_format = options.point_format;
  h.record_length = static_cast<std::uint16_t>(lasStandardRecordLength(h.point_format));
  h.point_count = cloud.size();
  h.header_size = static_cast<std::uint16_t>(headerSizeForMinor(h.version_minor));
  h.offset_to_points = h.header_size;
  // LAS 1.4 requires the WKT bit for formats 6-10 (we write no CRS record at all).
  h.global_encoding = h.point_format >= 6 ? (1u << 4) : 0u;
  h.system_id = writtenBy();
  h.software = writtenBy() + " io";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  h.creation_day = static_cast<std::uint16_t>(utc.tm_yday + 1);
  h.creation_year = static_cast<std::uint16_t>(utc.tm_year + 1900);
  h.scale = Eigen::Vector3d::Constant(options.scale);
  const Eigen::AlignedBox3d box = cloud.bounds();
  h.offset = cloud.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(box.min().array().floor());

  const las::RecordLayout layout = recordLayout(h.point_format);
  const std::size_t record = h.record_length;
  std::string points(cloud.size() * record, '\0');
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto* r = reinterpret_cast<unsigned char*>(points.data()) + i * record;
    for (int k = 0; k < 3; ++k) {
      const double steps = std::round((cloud.points[i][k] - h.offset[k]) / h.scale[k]);
      if (steps < std::numeric_limits<std::int32_t>::min() || steps > std::numeric_limits<std::int32_t>::max()) {
        fail(file, "cannot write point " + std::to_string(i + 1) + ": coordinate " +
                       std::to_string(cloud.points[i][k]) + " is too far from the offset " +
                       std::to_string(h.offset[k]) + " for scale " + std::to_string(h.scale[k]) +
                       " (int32 overflow; use a larger scale)");
      }
      const auto q = static_cast<std::int32_t>(steps);
      storeLittleEndian<std::int32_t>(r + 4 * k, q);
      const double stored = h.offset[k] + h.scale[k] * q;
      lo[k] = std::min(lo[k], stored);
      hi[k] = std::max(hi[k], stored);
    }
    const float intensity = cloud.hasIntensity() ? cloud.intensity[i] : 0.0f;
    const float clamped = std::isfinite(intensity) ? std::clamp(std::round(intensity), 0.0f, 65535.0f) : 0.0f;
    storeLittleEndian<std::uint16_t>(r + layout.intensity, static_cast<std::uint16_t>(clamped));
    // Return number 1 of 1: bits 0-2 / 3-5 in the legacy formats, nibbles in formats 6-10.
    r[14] = h.point_format >= 6 ? 0x11 : 0x09;
    if (layout.gps_time >= 0) {
      const double t = cloud.hasTime() ? cloud.time[i] : 0.0;
      if (!std::isfinite(t)) fail(file, "cannot write point " + std::to_string(i + 1) + ": its time is not finite");
      storeLittleEndian<double>(r + layout.gps_time, t);
    }
    if (layout.rgb >= 0 && cloud.hasRgb()) {
      for (int c = 0; c < 3; ++c) storeLittleEndian<std::uint16_t>(r + layout.rgb + 2 * c, cloud.rgb[i][c]);
    }
  }
  h.min = cloud.empty() ? Eigen::Vector3d::Zero() : lo;
  h.max = cloud.empty() ? Eigen::Vector3d::Zero() : hi;
  return {h, std::move(points)};
}

}  // namespace detail::las

void writeLas(const std::filesystem::path& file, const geometry::PointCloud& cloud,
              const LasWriteOptions& options) {
  const las::EncodedCloud encoded = las::encodeCloud(file, cloud, options);
  writeFileAtomically(file, las::encodeHeader(encoded.header) + encoded.records);
}

}  // namespace mapstation::io
