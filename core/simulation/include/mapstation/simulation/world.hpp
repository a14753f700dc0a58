#pragma once
// A simulated world: named surface types (each with a LiDAR reflectivity) and the primitives
// built from them. Worlds are data files under assets/worlds (format: assets/README.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/simulation/primitives.hpp"

namespace mapstation::simulation {

struct Surface {
  std::string name;           // e.g. "concrete", "car_paint", "retroreflector"
  double reflectivity = 50.0;  // Livox-style calibrated reflectivity, 0..255
};

struct Primitive {
  Shape shape;
  int surface = 0;    // index into World::surfaces
  std::string label;  // from the file ("pillar"), or its JSON location; shown in error messages
};

struct World {
  std::string name;
  std::string description;
  std::vector<Surface> surfaces;
  std::vector<Primitive> primitives;

  // -1 when there is no surface of that name.
  int surfaceIndex(const std::string& name) const;
  Eigen::AlignedBox3d bounds() const;
  // Distance from `point` to the nearest primitive (0 inside one); `nearest` receives its index.
  // Brute force over all primitives: meant for checks, not for the sensor loop.
  double clearance(const Eigen::Vector3d& point, std::size_t* nearest = nullptr) const;
};

// The most primitives a world file may expand to (its repeats multiply); guards memory.
constexpr std::size_t kMaxWorldPrimitives = 200000;

// Throws io::IoError naming the file and the JSON location of the problem.
World loadWorld(const std::filesystem::path& file);
World worldFromJson(const nlohmann::json& json, const std::filesystem::path& source);

}  // namespace mapstation::simulation
