#pragma once
// The plain point cloud that every reader produces and every algorithm consumes.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mapstation::geometry {

// Optional per-point fields are either empty (absent) or exactly as long as `points`.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;  // metres, in the frame of the file (usually the sensor's)
  std::vector<float> intensity;
  // Per-point time in seconds as the source gives it: absolute for LAS gps_time, an offset from
  // the scan start for PCD/PLY fields named time/t/timestamp/offset_time.
  std::vector<double> time;
  std::vector<std::array<std::uint16_t, 3>> rgb;  // LAS point formats 2, 3, 7, 8

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool hasIntensity() const { return !intensity.empty(); }
  bool hasTime() const { return !time.empty(); }
  bool hasRgb() const { return !rgb.empty(); }

  // Every optional field is absent or as long as `points`.
  bool isConsistent() const;
  // Drops points with a NaN/Inf coordinate (and their fields); returns how many were dropped.
  std::size_t removeNonFinite();
  // Axis-aligned bounds; an empty box for an empty cloud.
  Eigen::AlignedBox3d bounds() const;
  // Appends `other`; a field present in only one of the two is dropped from the result.
  void append(const PointCloud& other);
};

}  // namespace mapstation::geometry
