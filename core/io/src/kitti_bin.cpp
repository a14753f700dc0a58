#include "mapstation/io/kitti_bin.hpp"

#include <fstream>
#include <vector>

#include "little_endian.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::io {

std::size_t kittiBinRecordSize(KittiBinLayout layout) {
  return layout == KittiBinLayout::XyzIntensity ? 16 : 12;
}

const char* kittiBinLayoutName(KittiBinLayout layout) {
  return layout == KittiBinLayout::XyzIntensity ? "x y z intensity (float32, 16 B/point)"
                                                : "x y z (float32, 12 B/point)";
}

geometry::PointCloud readKittiBin(const std::filesystem::path& file, KittiBinLayout layout,
                                  ReadReport* report) {
  const std::uint64_t size = fileSizeOrFail(file);
  const std::size_t record = kittiBinRecordSize(layout);
  if (size % record != 0) {
    const std::uint64_t whole = size / record;
    failAtByte(file, whole * record,
               "truncated record: the file size " + std::to_string(size) + " is not a multiple of " +
                   std::to_string(record) + " bytes (" + kittiBinLayoutName(layout) + "); " +
                   std::to_string(size % record) + " bytes are left after " + std::to_string(whole) +
                   " whole points");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size) fail(file, "cannot read the whole file");

  const std::size_t n = static_cast<std::size_t>(size / record);
  geometry::PointCloud cloud;
  cloud.points.resize(n);
  if (layout == KittiBinLayout::XyzIntensity) cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* p = bytes.data() + i * record;
    cloud.points[i] = Eigen::Vector3d(detail::loadLittleEndian<float>(p), detail::loadLittleEndian<float>(p + 4),
                                      detail::loadLittleEndian<float>(p + 8));
    if (layout == KittiBinLayout::XyzIntensity) cloud.intensity[i] = detail::loadLittleEndian<float>(p + 12);
  }
  dropNonFinitePoints(cloud, report);
  return cloud;
}

void writeKittiBin(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                   KittiBinLayout layout) {
  if (!cloud.isConsistent()) fail(file, "cannot write: the cloud's fields differ in length");
  const std::size_t record = kittiBinRecordSize(layout);
  std::string bytes(cloud.size() * record, '\0');
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto* p = reinterpret_cast<unsigned char*>(bytes.data()) + i * record;
    for (int k = 0; k < 3; ++k) detail::storeLittleEndian(p + 4 * k, static_cast<float>(cloud.points[i][k]));
    if (layout == KittiBinLayout::XyzIntensity) {
      detail::storeLittleEndian(p + 12, cloud.hasIntensity() ? cloud.intensity[i] : 0.0f);
    }
  }
  writeFileAtomically(file, bytes);
}

}  // namespace mapstation::io
