#include "mapstation/planning/grid_paths.hpp"

#include "grid_open_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <limits>
#include <functional>
#include <queue>

namespace mapstation::planning {

GridPaths::GridPaths(const Mask& passable, double resolution) : passable_(passable), res_(resolution) {
  const std::size_t n = passable.v.size();
  // Left uninitialised (g_, parent_) or zeroed by calloc (stamp_, fresh zero pages for a large
  // grid): a search reads g_ and parent_ only where stamp_ marks them written, and the pages of
  // cells no search reaches are never touched.
  cells_ = n;
  g_.reset(new float[n]);
  parent_.reset(new int[n]);
  stamp_.reset(static_cast<std::uint32_t*>(std::calloc(n == 0 ? 1 : n, sizeof(std::uint32_t))));
  if (!stamp_) throw std::bad_alloc();
}

bool GridPaths::lineOfSight(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m) const {
  const Eigen::Vector2d a = a_m / res_, b = b_m / res_;
  // Both ends in one cell (most chords of a curve): the traversal would visit that cell alone.
  const int ax = static_cast<int>(std::floor(a.x())), ay = static_cast<int>(std::floor(a.y()));
  if (ax == static_cast<int>(std::floor(b.x())) && ay == static_cast<int>(std::floor(b.y()))) return passable_.on(ax, ay);
  bool free = true;
  traverseCells(a, b, [&](int x, int y, double, double) { return free = passable_.on(x, y); });
  return free;
}

void GridPaths::startAt(int start, float priority, PackedOpenList& open) {
  if (++current_ == 0) {
    std::fill(stamp_.get(), stamp_.get() + cells_, 0u);
    current_ = 1;
  }
  stamp_[start] = current_;
  g_[start] = 0.f;
  parent_[start] = -1;
  open.push(priority, start);
}

std::optional<std::vector<Eigen::Vector2d>> GridPaths::shortestPath(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                                    std::size_t max_expansions) {
  const Eigen::Vector2i ca(static_cast<int>(std::floor(a.x() / res_)), static_cast<int>(std::floor(a.y() / res_)));
  const Eigen::Vector2i cb(static_cast<int>(std::floor(b.x() / res_)), static_cast<int>(std::floor(b.y() / res_)));
  const auto grid_cells = cellPath(ca, cb, max_expansions);
  if (!grid_cells) return std::nullopt;
  std::vector<Eigen::Vector2d> cells;
  cells.reserve(grid_cells->size());
  for (const auto& c : *grid_cells) cells.emplace_back((c.x() + 0.5) * res_, (c.y() + 0.5) * res_);
  return pulledTight(std::move(cells), a, b);
}

std::optional<std::vector<Eigen::Vector2i>> GridPaths::cellPath(const Eigen::Vector2i& from, const Eigen::Vector2i& to,
                                                                std::size_t max_expansions) {
  ++searches_;
  const int w = passable_.width, hgt = passable_.height;
  const std::uint8_t* pass = passable_.v.data();
  const int ax = from.x(), ay = from.y(), bx = to.x(), by = to.y();
  if (!passable_.on(ax, ay) || !passable_.on(bx, by)) return std::nullopt;
  std::vector<Eigen::Vector2i> cells;
  if (max_expansions == 0) {
    if (!jumpSearch(ax, ay, bx, by, cells)) return std::nullopt;
    return cells;
  }
  const auto h = [&](int x, int y) { return octileDistance(x, y, bx, by); };
  PackedOpenList open(open_);
  const int goal = by * w + bx;
  startAt(ay * w + ax, h(ax, ay), open);
  bool found = false;
  std::size_t expanded = 0;
  while (!open.empty()) {
    float f;
    const int idx = open.pop(f);
    const int x = idx % w, y = idx / w;
    // Stale unless its priority is the cell's g + h now, computed as it was pushed (a tolerance on
    // f - h would fail on long paths: f's rounding grows past any fixed one beyond 2048 cells).
    if (f != g_[idx] + h(x, y)) continue;
    if (idx == goal) { found = true; break; }
    if (++expanded > max_expansions && max_expansions > 0) break;
    // The 3 x 3 neighbourhood's passability read once (bit k = cell (k % 3 - 1, k / 3 - 1)),
    // without bounds checks away from the border.
    unsigned around = 0;
    if (x > 0 && y > 0 && x + 1 < w && y + 1 < hgt) {
      const std::uint8_t* row = pass + (idx - w - 1);
#pragma GCC unroll 9
      for (int k = 0; k < 9; ++k) around |= (row[(k / 3) * w + k % 3] != 0 ? 1u : 0u) << k;
    } else {
      for (int k = 0; k < 9; ++k) around |= (passable_.on(x + k % 3 - 1, y + k / 3 - 1) ? 1u : 0u) << k;
    }
    const float g_here = g_[idx];
    // Unrolled (k / 3 and k % 3 were computed at run time in the loop, most of an expansion's
    // arithmetic; unrolled they are constants). Not over a table of offsets: GCC 12 with
    // -fsanitize=undefined miscompiled that (paths through walls in the sanitizer build).
#pragma GCC unroll 9
    for (int k = 0; k < 9; ++k) {
      if (k == 4 || !(around >> k & 1u)) continue;
      const int dx = k % 3 - 1, dy = k / 3 - 1;
      const bool diagonal = dx != 0 && dy != 0;
      // No corner cutting: both side cells (dx, 0) and (0, dy) passable.
      if (diagonal && (!(around >> (4 + dx) & 1u) || !(around >> (4 + 3 * dy) & 1u))) continue;
      const int nx = x + dx, ny = y + dy;
      const int n = ny * w + nx;
      const float ng = g_here + (diagonal ? static_cast<float>(M_SQRT2) : 1.f);
      if (stamp_[n] == current_ && g_[n] <= ng) continue;
      stamp_[n] = current_;
      g_[n] = ng;
      parent_[n] = idx;
      open.push(ng + h(nx, ny), n);
    }
  }
  expansions_ += expanded;
  if (!found) return std::nullopt;
  for (int idx = goal; idx >= 0; idx = parent_[idx]) cells.emplace_back(idx % w, idx / w);
  std::reverse(cells.begin(), cells.end());
  return cells;
}

std::vector<Eigen::Vector2d> GridPaths::pulledTight(std::vector<Eigen::Vector2d> cells, const Eigen::Vector2d& a,
                                                    const Eigen::Vector2d& b) const {
  cells.front() = a;
  cells.back() = b;
  // String pulling: from each kept vertex, go as far along the grid path as the line of sight allows.
  std::vector<Eigen::Vector2d> out{a};
  std::size_t anchor = 0;
  while (anchor + 1 < cells.size()) {
    std::size_t j = anchor + 1;
    while (j + 1 < cells.size() && lineOfSight(cells[anchor], cells[j + 1])) ++j;
    out.push_back(cells[j]);
    anchor = j;
  }
  return out;
}

std::optional<std::vector<Eigen::Vector2d>> GridPaths::connect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                               std::size_t max_expansions) {
  if (lineOfSight(a, b)) return std::vector<Eigen::Vector2d>{a, b};
  // The searches are deterministic: the same query gives the same answer, so it is remembered
  // (the full planner generates the sweeps of the cells several decompositions share once per
  // decomposition, the same links between the same lane ends each time).
  const std::array<double, 5> key{a.x(), a.y(), b.x(), b.y(), static_cast<double>(max_expansions)};
  if (const auto it = searched_.find(key); it != searched_.end()) return it->second;
  return searched_.emplace(key, shortestPath(a, b, max_expansions)).first->second;
}

std::size_t GridPaths::PairHash::operator()(const std::array<double, 4>& k) const {
  std::size_t h = 0;
  for (double v : k) h = h * 1000003u ^ std::hash<double>()(v);
  return h;
}

std::size_t GridPaths::QueryHash::operator()(const std::array<double, 5>& k) const {
  std::size_t h = 0;
  for (double v : k) h = h * 1000003u ^ std::hash<double>()(v);
  return h;
}

std::optional<std::vector<Eigen::Vector2d>> GridPaths::connectCached(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const std::array<double, 4> key{a.x(), a.y(), b.x(), b.y()};
  if (const auto it = links_.find(key); it != links_.end()) return it->second;
  if (const auto it = links_.find({b.x(), b.y(), a.x(), a.y()}); it != links_.end()) {
    if (!it->second) return std::nullopt;
    return std::vector<Eigen::Vector2d>(it->second->rbegin(), it->second->rend());
  }
  return links_.emplace(key, connect(a, b)).first->second;
}

CoarseDistances::CoarseDistances(const Mask& passable, double resolution, double target_cell_m, std::size_t max_nodes) {
  const std::size_t fine = passable.count();
  factor_ = std::max(1, static_cast<int>(std::lround(target_cell_m / resolution)));
  while (fine / (static_cast<std::size_t>(factor_) * factor_) > max_nodes) ++factor_;
  w_ = (passable.width + factor_ - 1) / factor_;
  h_ = (passable.height + factor_ - 1) / factor_;
  cell_m_ = factor_ * resolution;
  passable_.assign(static_cast<std::size_t>(w_) * h_, 0);
  for (int y = 0; y < passable.height; ++y) {
    for (int x = 0; x < passable.width; ++x) {
      if (passable.v[static_cast<std::size_t>(y) * passable.width + x]) passable_[(y / factor_) * w_ + x / factor_] = 1;
    }
  }
}

int CoarseDistances::nodeOf(const Eigen::Vector2d& p) const {
  const int x = static_cast<int>(std::floor(p.x() / cell_m_)), y = static_cast<int>(std::floor(p.y() / cell_m_));
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return -1;
  return y * w_ + x;
}

namespace {

// The coarse Dijkstra of both queries: 8-connected over `passable` (w x h cells of cell_m), from
// the cells in `sources`, until the nearest open entry is cutoff_m away; `set(n, d)` stores a
// cell's distance in `dist` (which starts +inf where nothing was set). Entries (d, cell) are packed
// as one 64-bit key (d >= 0: the integer order is the pair order), the cheaper comparison of the
// same search.
template <class Set>
void coarseDijkstra(const std::vector<int>& sources, float cutoff_m, int w, int h, double cell_m,
                    const std::vector<std::uint8_t>& passable, const std::vector<float>& dist,
                    std::vector<std::uint64_t>& storage, Set set) {
  PackedOpenList open(storage);
  for (const int n : sources) {
    if (n >= 0 && dist[n] > 0.f) set(n, 0.f), open.push(0.f, n);
  }
  const float diag = static_cast<float>(cell_m * M_SQRT2), straight = static_cast<float>(cell_m);
  while (!open.empty()) {
    float d;
    const int idx = open.pop(d);
    if (d > dist[idx]) continue;
    if (d >= cutoff_m) break;
    const int x = idx % w, y = idx / w;
#pragma GCC unroll 9
    for (int k = 0; k < 9; ++k) {
      const int dx = k % 3 - 1, dy = k / 3 - 1;
      const int nx = x + dx, ny = y + dy;
      if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int n = ny * w + nx;
      if (!passable[n]) continue;
      const float nd = d + ((dx != 0 && dy != 0) ? diag : straight);
      if (nd < dist[n]) set(n, nd), open.push(nd, n);
    }
  }
}

}  // namespace

std::vector<float> CoarseDistances::distancesFrom(const std::vector<Eigen::Vector2d>& sources, float cutoff_m) const {
  std::vector<float> dist(passable_.size(), std::numeric_limits<float>::infinity());
  std::vector<int> cells;
  for (const auto& s : sources) cells.push_back(nodeOf(s));
  std::vector<std::uint64_t> open;
  open.reserve(1024);
  coarseDijkstra(cells, cutoff_m, w_, h_, cell_m_, passable_, dist, open, [&dist](int n, float d) { dist[n] = d; });
  if (std::isfinite(cutoff_m)) {
    // Cells the search did not settle are at least cutoff_m away (or unreachable: any lower
    // bound holds for those).
    for (float& d : dist) d = std::min(d, cutoff_m);
  }
  return dist;
}

void CoarseDistances::distancesAt(const std::vector<Eigen::Vector2d>& sources, float cutoff_m,
                                  const std::vector<int>& targets, float* out) {
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  if (scratch_.size() != passable_.size()) scratch_.assign(passable_.size(), kInfF);
  std::vector<float>& dist = scratch_;
  written_.clear();
  std::vector<int> cells;
  for (const auto& s : sources) cells.push_back(nodeOf(s));
  // The search of distancesFrom, step for step (the same pops in the same order: the same
  // values), remembering the cells it wrote so that the scratch is reset cheaply.
  coarseDijkstra(cells, cutoff_m, w_, h_, cell_m_, passable_, dist, open_, [&](int n, float d) {
    if (dist[n] == kInfF) written_.push_back(n);
    dist[n] = d;
  });
  const bool cut = std::isfinite(cutoff_m);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (targets[i] < 0) {
      out[i] = 0.f;
      continue;
    }
    const float d = dist[targets[i]];
    out[i] = cut ? std::min(d, cutoff_m) : d;
  }
  for (int n : written_) dist[n] = kInfF;
}

}  // namespace mapstation::planning
