#pragma once
// The LiDAR models the simulator offers and the ray pattern each emits during one frame.
//  - avia: Livox Avia-like non-repetitive rosette (two counter-rotating prisms, 6 lasers),
//    70.4 x 77.2 deg, 240k points/s.
//  - mid360: Livox Mid-360-like, 360 deg around with a non-repetitive elevation sweep in
//    [-7, 52] deg (4 lasers), 200k points/s.
//  - spinning32: a 32-beam spinning LiDAR (HDL-32E-like beams from -30.67 to +10.67 deg),
//    0.2 deg azimuth steps, 10 rotations/s.
// Sensor frame: x forward, y left, z up. All frames last 0.1 s.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace mapstation::simulation {

enum class LidarModel { Avia, Mid360, Spinning32 };

const char* lidarModelName(LidarModel model);  // "avia", "mid360", "spinning32"
std::optional<LidarModel> lidarModelFromName(const std::string& name);

struct LidarSpec {
  LidarModel model = LidarModel::Avia;
  double frame_period = 0.1;           // seconds per scan
  double points_per_second = 240000;   // rays emitted (returns are fewer when rays escape)
  double min_range = 1.0;              // metres: nearer surfaces give no return (blind zone)
  double max_range = 190.0;            // metres: nothing returns from farther away
  double horizontal_fov_deg = 70.4;    // full width
  double vertical_min_deg = -38.6;     // elevation limits
  double vertical_max_deg = 38.6;
  int channels = 6;                    // lasers (Livox) or beams (spinning)

  std::size_t raysPerFrame() const;
};

LidarSpec lidarSpec(LidarModel model);

struct LidarRay {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, sensor frame
  double time_offset = 0.0;                              // seconds after the frame start
};

// The rays of the frame starting at absolute time t_begin, in time order (`rays` is cleared
// first). The Livox patterns are functions of the absolute time, so successive frames differ.
void frameRays(const LidarSpec& spec, double t_begin, std::vector<LidarRay>& rays);

}  // namespace mapstation::simulation
