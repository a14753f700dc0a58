#pragma once
// The shapes a simulated world is built from, each with an exact ray intersection, its bounds
// and the distance from a point (used to check that a trajectory keeps clear of obstacles).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <variant>

namespace mapstation::simulation {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit length
};

// Where a ray meets a surface: distance along the (unit) ray and the unit normal facing the ray.
struct SurfaceHit {
  double distance = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// A solid box: centre, half extents along its own axes, rotation world_from_box (identity for
// an axis-aligned box).
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Constant(0.5);
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

// A solid finite cylinder with flat caps: centre of the base cap, unit axis, length, radius.
struct Cylinder {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double length = 1.0;
  double radius = 0.5;
};

// A flat parallelogram {origin + a edge_u + b edge_v : a, b in [0, 1]}, seen from both sides
// (ramps, floor markings, doors and signs on walls).
struct Quad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d edge_u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d edge_v = Eigen::Vector3d::UnitY();
};

using Shape = std::variant<Box, Cylinder, Quad>;

// Hits closer than this are ignored, so a ray starting on a surface does not hit that surface.
constexpr double kMinHitDistance = 1e-9;

// The nearest hit with distance in [kMinHitDistance, max_distance]. A ray starting inside a
// solid hits its inside (the exit face), as a sensor inside an object would see.
std::optional<SurfaceHit> intersect(const Box& box, const Ray& ray, double max_distance);
std::optional<SurfaceHit> intersect(const Cylinder& cylinder, const Ray& ray, double max_distance);
std::optional<SurfaceHit> intersect(const Quad& quad, const Ray& ray, double max_distance);
std::optional<SurfaceHit> intersect(const Shape& shape, const Ray& ray, double max_distance);

Eigen::AlignedBox3d bounds(const Shape& shape);

// Euclidean distance from `point` to the shape; 0 inside a solid.
double distance(const Shape& shape, const Eigen::Vector3d& point);

// The shape moved by `offset` (used to replicate primitives in world files).
Shape translated(const Shape& shape, const Eigen::Vector3d& offset);

}  // namespace mapstation::simulation
