#include "mapstation/simulation/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mapstation::simulation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Orients `normal` against the ray so the reported normal always faces the sensor.
Eigen::Vector3d facing(const Eigen::Vector3d& normal, const Eigen::Vector3d& direction) {
  return normal.dot(direction) > 0.0 ? Eigen::Vector3d(-normal) : normal;
}

// Picks the first of two candidate distances inside [kMinHitDistance, max_distance].
bool pickDistance(double t_near, double t_far, double max_distance, double& t, bool& is_near) {
  if (t_near >= kMinHitDistance && t_near <= max_distance) {
    t = t_near;
    is_near = true;
    return true;
  }
  if (t_far >= kMinHitDistance && t_far <= max_distance) {
    t = t_far;
    is_near = false;
    return true;
  }
  return false;
}

}  // namespace

std::optional<SurfaceHit> intersect(const Box& box, const Ray& ray, double max_distance) {
  // Slab test in the box's own frame: the ray enters the box at the largest of the per-axis
  // entry distances and leaves at the smallest exit distance.
  const Eigen::Vector3d o = box.rotation.transpose() * (ray.origin - box.center);
  const Eigen::Vector3d d = box.rotation.transpose() * ray.direction;
  double t_near = -kInf, t_far = kInf;
  int axis_near = 0, axis_far = 0;
  for (int i = 0; i < 3; ++i) {
    const double h = box.half_size[i];
    if (std::abs(d[i]) < 1e-300) {
      if (o[i] < -h || o[i] > h) return std::nullopt;  // parallel to the slab and outside it
      continue;
    }
    const double inv = 1.0 / d[i];
    double t0 = (-h - o[i]) * inv, t1 = (h - o[i]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis_near = i;
    }
    if (t1 < t_far) {
      t_far = t1;
      axis_far = i;
    }
    if (t_near > t_far) return std::nullopt;
  }
  double t = 0.0;
  bool is_near = true;
  if (!pickDistance(t_near, t_far, max_distance, t, is_near)) return std::nullopt;
  Eigen::Vector3d local_normal = Eigen::Vector3d::Zero();
  local_normal[is_near ? axis_near : axis_far] = 1.0;
  return SurfaceHit{t, facing(box.rotation * local_normal, ray.direction)};
}

std::optional<SurfaceHit> intersect(const Cylinder& c, const Ray& ray, double max_distance) {
  // Split the ray into the part along the axis (a) and across it (the radial part w + s v).
  const Eigen::Vector3d rel = ray.origin - c.base;
  const double a0 = rel.dot(c.axis), da = ray.direction.dot(c.axis);
  const Eigen::Vector3d w = rel - a0 * c.axis;
  const Eigen::Vector3d v = ray.direction - da * c.axis;
  // Interval where the ray is inside the infinite cylinder: |w + t v|^2 <= r^2.
  double t_side0 = -kInf, t_side1 = kInf;
  const double A = v.squaredNorm();
  const double C = w.squaredNorm() - c.radius * c.radius;
  if (A < 1e-300) {
    if (C > 0.0) return std::nullopt;  // parallel to the axis, outside the radius
  } else {
    const double B = w.dot(v);
    const double disc = B * B - A * C;
    if (disc < 0.0) return std::nullopt;
    const double root = std::sqrt(disc);
    t_side0 = (-B - root) / A;
    t_side1 = (-B + root) / A;
  }
  // Interval between the caps: 0 <= a0 + t da <= length.
  double t_cap0 = -kInf, t_cap1 = kInf;
  if (std::abs(da) < 1e-300) {
    if (a0 < 0.0 || a0 > c.length) return std::nullopt;
  } else {
    t_cap0 = (0.0 - a0) / da;
    t_cap1 = (c.length - a0) / da;
    if (t_cap0 > t_cap1) std::swap(t_cap0, t_cap1);
  }
  const double t_near = std::max(t_side0, t_cap0), t_far = std::min(t_side1, t_cap1);
  if (t_near > t_far) return std::nullopt;
  double t = 0.0;
  bool is_near = true;
  if (!pickDistance(t_near, t_far, max_distance, t, is_near)) return std::nullopt;
  const bool on_cap = is_near ? (t_cap0 > t_side0) : (t_cap1 < t_side1);
  Eigen::Vector3d normal;
  if (on_cap) {
    normal = c.axis;
  } else {
    normal = (w + t * v) / c.radius;
  }
  return SurfaceHit{t, facing(normal.normalized(), ray.direction)};
}

std::optional<SurfaceHit> intersect(const Quad& q, const Ray& ray, double max_distance) {
  const Eigen::Vector3d n = q.edge_u.cross(q.edge_v);
  const double denom = n.dot(ray.direction);
  if (std::abs(denom) < 1e-300) return std::nullopt;  // parallel to the plane
  const double t = n.dot(q.origin - ray.origin) / denom;
  if (t < kMinHitDistance || t > max_distance) return std::nullopt;
  // Coordinates (a, b) of the hit in the parallelogram, by Cramer's rule on the plane.
  const Eigen::Vector3d p = ray.origin + t * ray.direction - q.origin;
  const double nn = n.squaredNorm();
  const double a = p.cross(q.edge_v).dot(n) / nn;
  const double b = q.edge_u.cross(p).dot(n) / nn;
  if (a < 0.0 || a > 1.0 || b < 0.0 || b > 1.0) return std::nullopt;
  return SurfaceHit{t, facing(n.normalized(), ray.direction)};
}

std::optional<SurfaceHit> intersect(const Shape& shape, const Ray& ray, double max_distance) {
  return std::visit([&](const auto& s) { return intersect(s, ray, max_distance); }, shape);
}

Eigen::AlignedBox3d bounds(const Shape& shape) {
  struct Visitor {
    Eigen::AlignedBox3d operator()(const Box& b) const {
      // Extent of a rotated box along each world axis: sum of |R_ij| h_j.
      const Eigen::Vector3d extent = b.rotation.cwiseAbs() * b.half_size;
      return {b.center - extent, b.center + extent};
    }
    Eigen::AlignedBox3d operator()(const Cylinder& c) const {
      // A disc of radius r with unit normal n extends r * sqrt(1 - n_i^2) along axis i.
      const Eigen::Vector3d disc = c.radius * (Eigen::Vector3d::Ones() - c.axis.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      const Eigen::Vector3d top = c.base + c.length * c.axis;
      Eigen::AlignedBox3d box(c.base - disc, c.base + disc);
      box.extend(top - disc);
      box.extend(top + disc);
      return box;
    }
    Eigen::AlignedBox3d operator()(const Quad& q) const {
      Eigen::AlignedBox3d box(q.origin, q.origin);
      box.extend(q.origin + q.edge_u);
      box.extend(q.origin + q.edge_v);
      box.extend(q.origin + q.edge_u + q.edge_v);
      return box;
    }
  };
  return std::visit(Visitor{}, shape);
}

double distance(const Shape& shape, const Eigen::Vector3d& point) {
  struct Visitor {
    const Eigen::Vector3d& p;
    double operator()(const Box& b) const {
      const Eigen::Vector3d local = b.rotation.transpose() * (p - b.center);
      return (local.cwiseAbs() - b.half_size).cwiseMax(0.0).norm();
    }
    double operator()(const Cylinder& c) const {
      const Eigen::Vector3d rel = p - c.base;
      const double along = rel.dot(c.axis);
      const double radial = (rel - along * c.axis).norm();
      const double out_axial = std::max({0.0, -along, along - c.length});
      const double out_radial = std::max(0.0, radial - c.radius);
      return std::hypot(out_axial, out_radial);
    }
    double operator()(const Quad& q) const {
      // Closest point of the parallelogram: minimise |origin + a u + b v - p| over [0,1]^2. The
      // unconstrained minimum is checked first, then the four edges.
      const Eigen::Vector3d r = p - q.origin;
      const double uu = q.edge_u.dot(q.edge_u), uv = q.edge_u.dot(q.edge_v), vv = q.edge_v.dot(q.edge_v);
      const double ru = r.dot(q.edge_u), rv = r.dot(q.edge_v);
      const double det = uu * vv - uv * uv;
      if (det > 0.0) {
        const double a = (ru * vv - rv * uv) / det, b = (rv * uu - ru * uv) / det;
        if (a >= 0.0 && a <= 1.0 && b >= 0.0 && b <= 1.0) return (r - a * q.edge_u - b * q.edge_v).norm();
      }
      auto segment = [&](const Eigen::Vector3d& start, const Eigen::Vector3d& edge) {
        const double len2 = edge.squaredNorm();
        const double s = len2 > 0.0 ? std::clamp((p - start).dot(edge) / len2, 0.0, 1.0) : 0.0;
        return (start + s * edge - p).norm();
      };
      return std::min({segment(q.origin, q.edge_u), segment(q.origin, q.edge_v),
                       segment(q.origin + q.edge_u, q.edge_v), segment(q.origin + q.edge_v, q.edge_u)});
    }
  };
  return std::visit(Visitor{point}, shape);
}

Shape translated(const Shape& shape, const Eigen::Vector3d& offset) {
  struct Visitor {
    const Eigen::Vector3d& o;
    Shape operator()(Box b) const {
      b.center += o;
      return b;
    }
    Shape operator()(Cylinder c) const {
      c.base += o;
      return c;
    }
    Shape operator()(Quad q) const {
      q.origin += o;
      return q;
    }
  };
  return std::visit(Visitor{offset}, shape);
}

}  // namespace mapstation::simulation
