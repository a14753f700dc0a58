#pragma once
// Collision-free motion between two points of the configuration space: line-of-sight over every
// grid cell a segment touches, grid A* (8-connected, no corner cutting) shortened by string pulling,
// and a coarse geodesic distance field for the transfer-cost estimates of the tour solver.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "mapstation/planning/configuration_space.hpp"

namespace mapstation::planning {

class PackedOpenList;  // grid_open_list.hpp (private)

// Visits the grid cells touched by the segment a-b (cell units), in order, with the entry and exit
// parameters t0 <= t1 in [0, 1] of the segment inside each; stops when `visit` returns false.
template <class Visit>
void traverseCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Visit visit);

class GridPaths {
 public:
  // Paths stay in `passable` (normally ConfigurationSpace::reachable); points are local metres.
  GridPaths(const Mask& passable, double resolution);

  // True when every cell the segment a-b touches is passable.
  bool lineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Shortest path a -> b (both included), nullopt when b cannot be reached from a, or (with
  // max_expansions > 0) not within that many expanded grid cells. Without a limit the search is a
  // jump point search (grid_jump_search.cpp), with one an A*: paths of the same length.
  std::optional<std::vector<Eigen::Vector2d>> shortestPath(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                           std::size_t max_expansions = 0);
  // The cells of a shortest 8-connected path (no corner cutting) between two grid cells, both
  // included, each a step from the one before; nullopt as for shortestPath. It is what
  // shortestPath pulls tight.
  std::optional<std::vector<Eigen::Vector2i>> cellPath(const Eigen::Vector2i& from, const Eigen::Vector2i& to,
                                                       std::size_t max_expansions = 0);
  // The straight segment when it is free, else shortestPath (remembered: the same query again
  // costs a lookup).
  std::optional<std::vector<Eigen::Vector2d>> connect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                      std::size_t max_expansions = 0);

  // connect() remembered per pair of end points (either way round): the planner links the same
  // sweep ends again for every decomposition it completes and every refinement of a tour.
  std::optional<std::vector<Eigen::Vector2d>> connectCached(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

  std::size_t searches() const { return searches_; }
  // Grid cells expanded (A*) or scanned (jump point search) by all searches.
  std::size_t expansions() const { return expansions_; }

 private:
  // A new search from cell `start` (every other cell's g_ and parent_ stale: stamp_ != current_),
  // the start in `open` with `priority`.
  void startAt(int start, float priority, PackedOpenList& open);
  // Jump point search from cell (sx, sy) to (gx, gy): every cell of a shortest path into `cells`.
  bool jumpSearch(int sx, int sy, int gx, int gy, std::vector<Eigen::Vector2i>& cells);
  // The cell centres of a grid path from a to b (its ends replaced by a and b), string-pulled:
  // from each kept vertex as far along the path as the line of sight allows.
  std::vector<Eigen::Vector2d> pulledTight(std::vector<Eigen::Vector2d> cells, const Eigen::Vector2d& a,
                                           const Eigen::Vector2d& b) const;

  const Mask& passable_;
  double res_;
  struct FreeDeleter {
    void operator()(std::uint32_t* p) const { std::free(p); }
  };
  std::size_t cells_ = 0;
  std::unique_ptr<float[]> g_;
  std::unique_ptr<int[]> parent_;
  std::unique_ptr<std::uint32_t[], FreeDeleter> stamp_;
  std::uint32_t current_ = 0;
  std::vector<std::uint64_t> open_;  // the searches' open list (grid_open_list.hpp)
  std::size_t searches_ = 0, expansions_ = 0;
  struct PairHash {
    std::size_t operator()(const std::array<double, 4>& k) const;
  };
  std::unordered_map<std::array<double, 4>, std::optional<std::vector<Eigen::Vector2d>>, PairHash> links_;
  struct QueryHash {
    std::size_t operator()(const std::array<double, 5>& k) const;
  };
  // connect()'s grid searches by (a, b, max_expansions): every answer, to give it again.
  std::unordered_map<std::array<double, 5>, std::optional<std::vector<Eigen::Vector2d>>, QueryHash> searched_;
};

// Geodesic distances on a coarse copy of the passable mask (a coarse cell is passable when any of
// its cells is): cheap lower-bound-like estimates of transfer lengths between far-apart points.
class CoarseDistances {
 public:
  // The coarsening factor is chosen so the coarse grid keeps at most `max_nodes` passable cells.
  CoarseDistances(const Mask& passable, double resolution, double target_cell_m, std::size_t max_nodes);
  // Metres from the nearest of `sources` (local metres) to every coarse cell (+inf when unreachable).
  // With a finite `cutoff_m` the search stops there and every cell beyond it (or unreachable)
  // holds cutoff_m: still a lower bound of its distance, for a fraction of the work.
  std::vector<float> distancesFrom(const std::vector<Eigen::Vector2d>& sources,
                                   float cutoff_m = std::numeric_limits<float>::infinity()) const;
  // distancesFrom(sources, cutoff_m) read at `targets` (coarse cells, -1: gives 0) only: the
  // same values, without a pass over the whole coarse grid per call (the transfer estimates ask
  // one search per cell of every decomposition and read only the sweep ends).
  void distancesAt(const std::vector<Eigen::Vector2d>& sources, float cutoff_m, const std::vector<int>& targets,
                   float* out);
  int nodeOf(const Eigen::Vector2d& p) const;  // coarse cell index, -1 outside the grid
  int factor() const { return factor_; }

 private:
  int factor_ = 1, w_ = 0, h_ = 0;
  double cell_m_ = 0.0;
  std::vector<std::uint8_t> passable_;
  // distancesAt's scratch: +inf everywhere between calls, the cells a search wrote listed.
  std::vector<float> scratch_;
  std::vector<int> written_;
  std::vector<std::uint64_t> open_;
};

template <class Visit>
void traverseCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Visit visit) {
  // Amanatides-Woo; where the segment passes exactly through a cell corner, both side cells are
  // visited too (with an empty interval), so a line of sight never slips between two obstacles.
  int x = static_cast<int>(std::floor(a.x())), y = static_cast<int>(std::floor(a.y()));
  const int xe = static_cast<int>(std::floor(b.x())), ye = static_cast<int>(std::floor(b.y()));
  const Eigen::Vector2d d = b - a;
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = d.x() != 0 ? std::abs(1.0 / d.x()) : inf, tdy = d.y() != 0 ? std::abs(1.0 / d.y()) : inf;
  double tx = d.x() != 0 ? ((sx > 0 ? std::floor(a.x()) + 1 - a.x() : a.x() - std::floor(a.x())) * tdx) : inf;
  double ty = d.y() != 0 ? ((sy > 0 ? std::floor(a.y()) + 1 - a.y() : a.y() - std::floor(a.y())) * tdy) : inf;
  double t = 0.0;
  const int steps = std::abs(xe - x) + std::abs(ye - y);
  for (int k = 0; k <= steps; ++k) {
    const double next = std::min({tx, ty, 1.0});
    if (!visit(x, y, t, next)) return;
    if (k == steps) break;
    t = next;
    if (std::abs(tx - ty) < 1e-12 && k + 1 < steps) {
      if (!visit(x + sx, y, t, t) || !visit(x, y + sy, t, t)) return;
      x += sx, y += sy, tx += tdx, ty += tdy;
      ++k;
    } else if (tx < ty) {
      x += sx, tx += tdx;
    } else {
      y += sy, ty += tdy;
    }
  }
}

}  // namespace mapstation::planning
