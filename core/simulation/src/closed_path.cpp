#include "mapstation/simulation/closed_path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mapstation::simulation {
namespace {

// Each spline segment u in [j, j+1] is split into this many quadrature intervals.
constexpr int kSubdivisions = 4;

// 8-point Gauss-Legendre rule on [-1, 1]: exact for polynomials up to degree 15, so the smooth
// speed |dp/du| of a cubic segment integrates to near machine precision.
constexpr std::array<double, 4> kGaussNodes = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                               0.9602898564975363};
constexpr std::array<double, 4> kGaussWeights = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                                 0.1012285362903763};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// The rounded polygon: straight pieces joined by circular arcs, walked by arc length.
class RoundedPolygon {
 public:
  struct Piece {
    Eigen::Vector2d start;
    Eigen::Vector2d direction;  // straight: unit direction; arc: unit direction at the start
    double length = 0.0;
    double curvature = 0.0;  // 0 for a straight, +-1/r for an arc (positive turning left)
  };

  RoundedPolygon(const std::vector<Eigen::Vector2d>& w, double radius) {
    const std::size_t m = w.size();
    auto dir = [&](std::size_t i) { return Eigen::Vector2d((w[(i + 1) % m] - w[i]).normalized()); };
    // Tangent length of the fillet at each corner: r tan(turn / 2).
    std::vector<double> cut(m, 0.0);
    std::vector<double> turn(m, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector2d in = dir((i + m - 1) % m), out = dir(i);
      turn[i] = std::atan2(cross2(in, out), in.dot(out));
      cut[i] = radius * std::tan(std::abs(turn[i]) / 2.0);
    }
    // Start at the middle of segment 0, then alternate straight pieces and fillets.
    const Eigen::Vector2d mid = 0.5 * (w[0] + w[1]);
    const double half0 = 0.5 * (w[1] - w[0]).norm();
    addStraight(mid, dir(0), half0 - cut[1]);
    for (std::size_t k = 1; k <= m; ++k) {
      const std::size_t corner = k % m;
      const Eigen::Vector2d in = dir((corner + m - 1) % m), out = dir(corner);
      if (std::abs(turn[corner]) > 1e-12) {
        pieces_.push_back({w[corner] - cut[corner] * in, in, radius * std::abs(turn[corner]),
                           (turn[corner] > 0 ? 1.0 : -1.0) / radius});
      }
      const Eigen::Vector2d start = w[corner] + cut[corner] * out;
      const double seg = (w[(corner + 1) % m] - w[corner]).norm();
      if (corner == 0) {
        addStraight(start, out, half0 - cut[0]);  // back to the starting midpoint
      } else {
        addStraight(start, out, seg - cut[corner] - cut[(corner + 1) % m]);
      }
    }
    for (const auto& p : pieces_) length_ += p.length;
  }

  double length() const { return length_; }

  Eigen::Vector2d point(double s) const {
    for (const auto& piece : pieces_) {
      if (s <= piece.length) return along(piece, s);
      s -= piece.length;
    }
    return along(pieces_.back(), pieces_.back().length);
  }

 private:
  void addStraight(const Eigen::Vector2d& start, const Eigen::Vector2d& direction, double length) {
    if (length > 1e-12) pieces_.push_back({start, direction, length, 0.0});
  }

  static Eigen::Vector2d along(const Piece& piece, double s) {
    if (piece.curvature == 0.0) return piece.start + s * piece.direction;
    // Arc: rotate the start direction by curvature * s about the centre.
    const double r = 1.0 / std::abs(piece.curvature);
    const Eigen::Vector2d left(-piece.direction.y(), piece.direction.x());
    const Eigen::Vector2d center = piece.start + (piece.curvature > 0 ? r : -r) * left;
    const double angle = piece.curvature * s;
    const Eigen::Vector2d from_center = piece.start - center;
    const Eigen::Rotation2D<double> rot(angle);
    return center + rot * from_center;
  }

  std::vector<Piece> pieces_;
  double length_ = 0.0;
};

}  // namespace

std::string PathOptions::validate() const {
  std::ostringstream why;
  if (waypoints.size() < 3) return "a closed path needs at least 3 waypoints, got " + std::to_string(waypoints.size());
  if (!(corner_radius > 0.0) || !std::isfinite(corner_radius)) return "corner_radius must be positive";
  if (!(control_spacing > 0.0) || !std::isfinite(control_spacing)) return "control_spacing must be positive";
  const std::size_t m = waypoints.size();
  std::vector<double> cut(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    if (!waypoints[i].allFinite()) return "waypoint " + std::to_string(i) + " is not finite";
    const Eigen::Vector2d in = waypoints[i] - waypoints[(i + m - 1) % m];
    const Eigen::Vector2d out = waypoints[(i + 1) % m] - waypoints[i];
    if (out.norm() < 1e-6) return "waypoints " + std::to_string(i) + " and " + std::to_string((i + 1) % m) + " coincide";
    const double turn = std::atan2(cross2(in, out), in.dot(out));
    if (std::abs(turn) > M_PI * 170.0 / 180.0) {
      why << "the path turns back on itself at waypoint " << i << " (turn " << std::abs(turn) * 180.0 / M_PI
          << " deg; at most 170)";
      return why.str();
    }
    cut[i] = corner_radius * std::tan(std::abs(turn) / 2.0);
  }
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    const double seg = (waypoints[j] - waypoints[i]).norm();
    // Segment 0 also holds the start point (its midpoint), which must lie on its straight part.
    const double needed = i == 0 ? 2.0 * std::max(cut[i], cut[j]) : cut[i] + cut[j];
    if (needed > seg + 1e-9) {
      why << "corner_radius " << corner_radius << " is too large for the segment from waypoint " << i << " to " << j
          << " (" << seg << " m long, the fillets need " << needed << " m)";
      return why.str();
    }
  }
  return {};
}

ClosedPath::ClosedPath(const PathOptions& options) {
  if (const auto why = options.validate(); !why.empty()) throw std::invalid_argument(why);
  const RoundedPolygon rounded(options.waypoints, options.corner_radius);
  const auto n = static_cast<std::size_t>(std::max(8.0, std::round(rounded.length() / options.control_spacing)));
  const double step = rounded.length() / static_cast<double>(n);
  control_.reserve(n);
  for (std::size_t j = 0; j < n; ++j) control_.push_back(rounded.point(step * static_cast<double>(j)));
  cumulative_.assign(n * kSubdivisions + 1, 0.0);
  for (std::size_t k = 0; k < n * kSubdivisions; ++k) {
    const double u0 = static_cast<double>(k) / kSubdivisions, u1 = static_cast<double>(k + 1) / kSubdivisions;
    cumulative_[k + 1] = cumulative_[k] + speedIntegral(u0, u1);
  }
  length_ = cumulative_.back();
}

ClosedPath::SplineDerivatives ClosedPath::evaluate(double u) const {
  // Segment j uses control points j-1 .. j+2 (cyclic); t is the position inside the segment.
  const auto n = static_cast<long>(control_.size());
  double j_floor = std::floor(u);
  double t = u - j_floor;
  long j = static_cast<long>(j_floor) % n;
  if (j < 0) j += n;
  const Eigen::Vector2d& P0 = control_[static_cast<std::size_t>((j - 1 + n) % n)];
  const Eigen::Vector2d& P1 = control_[static_cast<std::size_t>(j)];
  const Eigen::Vector2d& P2 = control_[static_cast<std::size_t>((j + 1) % n)];
  const Eigen::Vector2d& P3 = control_[static_cast<std::size_t>((j + 2) % n)];
  const double t2 = t * t, t3 = t2 * t, s = 1.0 - t;
  SplineDerivatives d;
  // Uniform cubic B-spline basis and its derivatives.
  d.p = (s * s * s * P0 + (3 * t3 - 6 * t2 + 4) * P1 + (-3 * t3 + 3 * t2 + 3 * t + 1) * P2 + t3 * P3) / 6.0;
  d.dp = (-3 * s * s * P0 + (9 * t2 - 12 * t) * P1 + (-9 * t2 + 6 * t + 3) * P2 + 3 * t2 * P3) / 6.0;
  d.ddp = s * P0 + (3 * t - 2) * P1 + (1 - 3 * t) * P2 + t * P3;
  return d;
}

double ClosedPath::speedIntegral(double u0, double u1) const {
  const double half = 0.5 * (u1 - u0), mid = 0.5 * (u0 + u1);
  double sum = 0.0;
  for (std::size_t i = 0; i < kGaussNodes.size(); ++i) {
    sum += kGaussWeights[i] * (evaluate(mid - half * kGaussNodes[i]).dp.norm() + evaluate(mid + half * kGaussNodes[i]).dp.norm());
  }
  return sum * half;
}

double ClosedPath::parameterAt(double s) const {
  // The quadrature interval holding s, then Newton on S(u) = s, whose derivative is |dp/du|.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const auto k = static_cast<std::size_t>(std::clamp<long>(it - cumulative_.begin() - 1, 0, long(cumulative_.size()) - 2));
  const double u0 = static_cast<double>(k) / kSubdivisions, u1 = static_cast<double>(k + 1) / kSubdivisions;
  const double s0 = cumulative_[k], s1 = cumulative_[k + 1];
  double u = u0 + (u1 - u0) * (s - s0) / (s1 - s0);
  for (int iteration = 0; iteration < 20; ++iteration) {
    const double f = s0 + speedIntegral(u0, u) - s;
    const double g = evaluate(u).dp.norm();
    const double next = std::clamp(u - f / g, u0, u1);
    const bool converged = std::abs(next - u) < 1e-15;
    u = next;
    if (converged || std::abs(f) < 1e-13) break;
  }
  return u;
}

PathPoint ClosedPath::at(double s) const {
  double wrapped = std::fmod(s, length_);
  if (wrapped < 0.0) wrapped += length_;
  const SplineDerivatives d = evaluate(parameterAt(wrapped));
  const double g = d.dp.norm();
  PathPoint point;
  point.position = d.p;
  point.tangent = d.dp / g;
  // d2p/ds2 = (p'' - T (T . p'')) / |p'|^2: the part of p'' across the tangent, rescaled.
  point.curvature_vector = (d.ddp - point.tangent * point.tangent.dot(d.ddp)) / (g * g);
  point.curvature = cross2(point.tangent, point.curvature_vector);
  point.heading = std::atan2(point.tangent.y(), point.tangent.x());
  return point;
}

}  // namespace mapstation::simulation
