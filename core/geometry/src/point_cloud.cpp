#include "mapstation/geometry/point_cloud.hpp"

namespace mapstation::geometry {
namespace {

template <typename T>
bool absentOrSized(const std::vector<T>& field, std::size_t n) {
  return field.empty() || field.size() == n;
}

// Keeps element i of `field` where keep[i]; absent fields stay absent.
template <typename T>
void compact(std::vector<T>& field, const std::vector<bool>& keep) {
  if (field.empty()) return;
  std::size_t out = 0;
  for (std::size_t i = 0; i < field.size(); ++i) {
    if (keep[i]) field[out++] = field[i];
  }
  field.resize(out);
}

// A field survives an append only where both sides have it (an empty side has every field).
template <typename T>
void appendField(std::vector<T>& mine, std::size_t mine_n, const std::vector<T>& theirs,
                 std::size_t theirs_n) {
  const bool mine_has = mine_n == 0 || !mine.empty();
  const bool theirs_has = theirs_n == 0 || !theirs.empty();
  if (mine_has && theirs_has) {
    mine.insert(mine.end(), theirs.begin(), theirs.end());
  } else {
    mine.clear();
  }
}

}  // namespace

bool PointCloud::isConsistent() const {
  const std::size_t n = points.size();
  return absentOrSized(intensity, n) && absentOrSized(time, n) && absentOrSized(rgb, n);
}

std::size_t PointCloud::removeNonFinite() {
  std::vector<bool> keep(points.size());
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    keep[i] = points[i].allFinite();
    dropped += keep[i] ? 0 : 1;
  }
  if (dropped == 0) return 0;
  compact(points, keep);
  compact(intensity, keep);
  compact(time, keep);
  compact(rgb, keep);
  return dropped;
}

Eigen::AlignedBox3d PointCloud::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  return box;
}

void PointCloud::append(const PointCloud& other) {
  const std::size_t before = points.size();
  appendField(intensity, before, other.intensity, other.size());
  appendField(time, before, other.time, other.size());
  appendField(rgb, before, other.rgb, other.size());
  points.insert(points.end(), other.points.begin(), other.points.end());
}

}  // namespace mapstation::geometry
