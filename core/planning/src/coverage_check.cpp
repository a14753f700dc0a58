#include "mapstation/planning/coverage_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mapstation::planning {

SweptDisc::SweptDisc(int width, int height, double resolution, double radius)
    : covered_(width, height), stamped_(width, height), res_(resolution), r_cells_(radius / resolution) {
  // The disc as one span of cells per row, |dx| <= half_width_[dy + reach]: the same cells the
  // per-cell test dx^2 + dy^2 <= r^2 selects, computed once instead of at every stamp.
  const double r = r_cells_ + 0.5;
  reach_ = static_cast<int>(std::floor(r));
  const double r2 = r * r + 1e-9;
  half_width_.resize(2 * reach_ + 1);
  for (int dy = -reach_; dy <= reach_; ++dy) {
    int hw = -1;
    for (int dx = 0; dx <= reach_; ++dx)
      if (static_cast<double>(dx) * dx + static_cast<double>(dy) * dy <= r2) hw = dx;
    half_width_[dy + reach_] = hw;
  }
}

// The checker's convention: the cell holding the point is marked, and every cell whose centre lies
// within the radius plus half a cell of a marked cell's centre counts as covered.
std::size_t SweptDisc::stamp(const Eigen::Vector2d& p, const Mask& count_in) {
  const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
  // The stamp depends on the marked cell only and marking twice adds nothing: samples half a cell
  // apart mark most cells several times, so each cell is stamped once.
  if (stamped_.inside(cx, cy)) {
    std::uint8_t& s = stamped_.at(cx, cy);
    if (s) return 0;
    s = 1;
  }
  std::size_t added = 0;
  const int w = covered_.width;
  for (int y = std::max(0, cy - reach_); y <= std::min(covered_.height - 1, cy + reach_); ++y) {
    const int hw = half_width_[y - cy + reach_];
    if (hw < 0) continue;
    const int x0 = std::max(0, cx - hw), x1 = std::min(w - 1, cx + hw);
    if (x0 > x1) continue;
    std::uint8_t* row = covered_.v.data() + static_cast<std::size_t>(y) * w;
    const bool same = count_in.width == w && count_in.height == covered_.height;
    const std::uint8_t* in = same ? count_in.v.data() + static_cast<std::size_t>(y) * w : nullptr;
    for (int x = x0; x <= x1; ++x) {
      if (row[x]) continue;
      row[x] = 1;
      added += in ? (in[x] != 0) : count_in.on(x, y);
    }
  }
  return added;
}

std::size_t SweptDisc::addSegment(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, const Mask& count_in) {
  const Eigen::Vector2d a = a_m / res_, b = b_m / res_;
  const double len = (b - a).norm();
  // Samples half a cell apart, as the checker takes them.
  const int n = std::max(1, static_cast<int>(len / 0.5));
  std::size_t added = 0;
  for (int i = 0; i <= n; ++i) added += stamp(a + (b - a) * (static_cast<double>(i) / n), count_in);
  return added;
}

std::size_t SweptDisc::addPath(const std::vector<Eigen::Vector2d>& path, const Mask& count_in) {
  std::size_t added = 0;
  if (path.size() == 1) added += stamp(path[0] / res_, count_in);
  for (std::size_t i = 1; i < path.size(); ++i) added += addSegment(path[i - 1], path[i], count_in);
  return added;
}

PathCheck checkPath(const ConfigurationSpace& cs, const std::vector<Eigen::Vector2d>& path, Mask* covered) {
  PathCheck out;
  const int w = cs.free.width, h = cs.free.height;
  SweptDisc disc(w, h, cs.resolution, cs.radius);
  disc.addPath(path, cs.reachable);
  out.reachable_cells = cs.reachable_cells;
  for (std::size_t i = 0; i < cs.reachable.v.size(); ++i) out.covered_cells += cs.reachable.v[i] && disc.covered().v[i];
  out.covered_fraction = out.reachable_cells ? static_cast<double>(out.covered_cells) / out.reachable_cells : 0.0;
  out.covered_area_m2 = out.covered_cells * cs.resolution * cs.resolution;
  if (covered) *covered = disc.covered();
  // Collision, the checker's convention: a sample (half a cell apart) whose cell lies outside the
  // grid or closer than the radius less one cell (the tolerance) to a non-free cell centre.
  const double r_cells = cs.radius / cs.resolution;
  double min_clear = std::numeric_limits<double>::infinity();
  // The worst clearance over the cells the sample may be floored into after rounding.
  const auto clearanceAt = [&](const Eigen::Vector2d& p) {
    const double tol = kBoundaryToleranceCells;
    const int x0 = static_cast<int>(std::floor(p.x() - tol)), x1 = static_cast<int>(std::floor(p.x() + tol));
    const int y0 = static_cast<int>(std::floor(p.y() - tol)), y1 = static_cast<int>(std::floor(p.y() + tol));
    double worst = std::numeric_limits<double>::infinity();
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if (x < 0 || y < 0 || x >= w || y >= h) return -1.0;
        worst = std::min(worst, static_cast<double>(cs.clearance[static_cast<std::size_t>(y) * w + x]));
      }
    }
    return worst;
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i] / cs.resolution;
    const Eigen::Vector2d b = (i + 1 < path.size() ? path[i + 1] : path[i]) / cs.resolution;
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.5));
    bool hit = false;
    for (int k = 0; k <= n; ++k) {
      const double c = clearanceAt(a + (b - a) * (static_cast<double>(k) / n));
      min_clear = std::min(min_clear, c);
      if (c < r_cells - 1.0) hit = true;
    }
    if (hit && (i + 1 < path.size() || path.size() == 1)) ++out.collisions;
  }
  out.min_clearance_m = path.empty() ? 0.0 : min_clear * cs.resolution;
  return out;
}

std::size_t moveOffCellBoundaries(std::vector<Eigen::Vector2d>& path, const ConfigurationSpace& cs, std::size_t first) {
  std::size_t moved = 0;
  const double tol = kBoundaryToleranceCells, res = cs.resolution;
  const double limit = cs.radius / res - 1.0;  // the checker's collision: clearance below radius less one cell
  const int w = cs.free.width, h = cs.free.height;
  const auto bad = [&](int x, int y) {
    return x < 0 || y < 0 || x >= w || y >= h || cs.clearance[static_cast<std::size_t>(y) * w + x] < limit;
  };
  // Half as far again as the tolerance, so the moved vertex is clear of it by floating point too.
  const double to = 1.5 * tol;
  const auto inside = [&](double c) {
    const double f = c - std::floor(c);
    return f < tol ? std::floor(c) + to : f > 1.0 - tol ? std::floor(c) + 1.0 - to : c;
  };
  for (std::size_t i = first; i < path.size(); ++i) {
    const Eigen::Vector2d c = path[i] / res;
    const int x0 = static_cast<int>(std::floor(c.x() - tol)), x1 = static_cast<int>(std::floor(c.x() + tol));
    const int y0 = static_cast<int>(std::floor(c.y() - tol)), y1 = static_cast<int>(std::floor(c.y() + tol));
    if (x0 == x1 && y0 == y1) continue;
    bool risky = false;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) risky |= bad(x, y);
    if (!risky) continue;
    path[i] = Eigen::Vector2d(inside(c.x()), inside(c.y())) * res;
    ++moved;
  }
  return moved;
}

}  // namespace mapstation::planning
