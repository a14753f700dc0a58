#include "mapstation/planning/boustrophedon_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <numeric>
#include <set>
#include <utility>

namespace mapstation::planning {
namespace {

// samples: a column along a staircase edge at 30° alternates with gaps of 5 samples once the
// configuration space follows the checker's exact radius (no margin); a real obstacle there is at
// least two radii (10 samples at 0.25 m and 5 cm) wide.
constexpr int kMaxJaggedGap = 6;
constexpr int kMinInterval = 2;   // samples; shorter slivers take their neighbours' labels

struct Interval {
  int lo, hi, cell;
};

// Union-find used to merge small cells.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

SweepColumns sweepColumns(const Mask& shape, double angle) {
  SweepColumns sc;
  sc.angle = angle;
  const int w = shape.width, h = shape.height;
  // Rotation by alpha maps the lane direction onto +y (the image columns).
  const double alpha = M_PI / 2.0 - angle;
  sc.ca = std::cos(alpha), sc.sa = std::sin(alpha);
  const double ca = sc.ca, sa = sc.sa;
  double qminx = 1e300, qminy = 1e300, qmaxx = -1e300, qmaxy = -1e300;
  for (const auto& [cx, cy] : {std::pair<double, double>{0, 0}, {double(w), 0}, {0, double(h)}, {double(w), double(h)}}) {
    const double qx = ca * cx - sa * cy, qy = sa * cx + ca * cy;
    qminx = std::min(qminx, qx), qmaxx = std::max(qmaxx, qx);
    qminy = std::min(qminy, qy), qmaxy = std::max(qmaxy, qy);
  }
  sc.qminx = qminx, sc.qminy = qminy;
  const int cols = static_cast<int>(std::ceil(qmaxx - qminx)) + 1;
  const int rows = static_cast<int>(std::ceil(qmaxy - qminy)) + 1;
  // Sample (i, j) of the rotated grid in grid coordinates (cells).
  const auto at = [&](int i, int j) {
    const double qx = qminx + i + 0.5, qy = qminy + j + 0.5;
    return std::pair<double, double>(ca * qx + sa * qy, -sa * qx + ca * qy);
  };
  const auto sample = [&](int i, int j) {
    const auto [cx, cy] = at(i, j);
    return shape.on(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)));
  };
  // Each column samples only the rows where it can meet the shape: at an oblique angle the rotated
  // grid's box is up to twice the grid, and a map's free space often fills a small part of its
  // image. Blocks of kBlock x kBlock cells are marked when they or one of their 8 neighbours hold
  // a shape cell (a border of blocks around the grid included). Consecutive samples of a column
  // are one cell apart, so a sample less than kBlock samples from one inside the shape lies in a
  // marked block. A pass over every kBlock-th sample finds the first and last marked ones: every
  // inside sample lies at or after the first and less than kBlock after the last. Only those rows
  // are sampled; the samples inside, and so the intervals, are those of every row.
  constexpr int kBlock = 16;
  const int bw = (w + kBlock - 1) / kBlock + 2, bh = (h + kBlock - 1) / kBlock + 2;
  std::vector<std::uint8_t> held(static_cast<std::size_t>(bw) * bh, 0), marked(held.size(), 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = shape.v.data() + static_cast<std::size_t>(y) * w;
    std::uint8_t* blocks = held.data() + static_cast<std::size_t>(y / kBlock + 1) * bw + 1;
    for (int x = 0; x < w; ++x) blocks[x / kBlock] |= row[x] != 0 ? 1 : 0;
  }
  for (int by = 1; by + 1 < bh; ++by)
    for (int bx = 1; bx + 1 < bw; ++bx)
      if (held[static_cast<std::size_t>(by) * bw + bx])
        for (int k = 0; k < 9; ++k) marked[static_cast<std::size_t>(by + k / 3 - 1) * bw + bx + k % 3 - 1] = 1;
  const auto near_shape = [&](int i, int j) {
    const auto [cx, cy] = at(i, j);
    const int bx = static_cast<int>(std::floor(cx / kBlock)) + 1, by = static_cast<int>(std::floor(cy / kBlock)) + 1;
    return bx >= 0 && by >= 0 && bx < bw && by < bh && marked[static_cast<std::size_t>(by) * bw + bx];
  };
  sc.intervals.resize(cols);
  for (int i = 0; i < cols; ++i) {
    auto& cur = sc.intervals[i];
    int first = -1, last = -1;
    for (int j = 0; j < rows; j += kBlock) {
      if (near_shape(i, j)) last = j, first = first < 0 ? j : first;
    }
    if (first < 0) continue;
    const int end = std::min(rows, last + kBlock);
    for (int j = first; j < end;) {
      if (!sample(i, j)) { ++j; continue; }
      const int lo = j;
      while (j < end && sample(i, j)) ++j;
      // A column running along a rasterized edge alternates in and out every cell or two: close
      // such gaps (real obstacles in the configuration space are at least two radii wide).
      if (!cur.empty() && lo - cur.back().second - 1 <= kMaxJaggedGap) {
        cur.back().second = j - 1;
      } else {
        cur.emplace_back(lo, j - 1);
      }
    }
    cur.erase(std::remove_if(cur.begin(), cur.end(),
                             [](const std::pair<int, int>& iv) { return iv.second - iv.first + 1 < kMinInterval; }),
              cur.end());
  }
  return sc;
}

Decomposition decompose(const Mask& shape, const Mask& region, double angle, std::size_t min_cell_cells,
                        bool continue_cells) {
  return decompose(sweepColumns(shape, angle), region, min_cell_cells, continue_cells);
}

Decomposition decompose(const SweepColumns& sc, const Mask& region, std::size_t min_cell_cells, bool continue_cells) {
  Decomposition d;
  d.angle = sc.angle;
  const int w = region.width, h = region.height;
  const double ca = sc.ca, sa = sc.sa, qminx = sc.qminx, qminy = sc.qminy;
  const int cols = static_cast<int>(sc.intervals.size());

  std::vector<std::vector<Interval>> columns(cols);
  std::vector<int> parent;
  std::vector<Interval> prev;
  std::set<std::pair<int, int>> edges;
  for (int i = 0; i < cols; ++i) {
    std::vector<Interval> cur;
    cur.reserve(sc.intervals[i].size());
    for (const auto& [lo, hi] : sc.intervals[i]) cur.push_back({lo, hi, -1});
    // Overlap counts between the previous and the current column (4-connected: shared rows).
    std::vector<int> prev_count(prev.size(), 0), cur_count(cur.size(), 0), cur_only(cur.size(), -1);
    for (std::size_t a = 0, b = 0; a < prev.size() && b < cur.size();) {
      if (prev[a].lo <= cur[b].hi && cur[b].lo <= prev[a].hi) {
        ++prev_count[a], ++cur_count[b];
        cur_only[b] = static_cast<int>(a);
      }
      if (prev[a].hi < cur[b].hi) ++a; else ++b;
    }
    // With continue_cells, at a split the cell goes on into the branch it shares the most rows
    // with, and at a join the joined interval continues the incoming cell it shares the most rows
    // with: every cell still meets each column in one interval (one run per lane), with fewer
    // cells and transfers. An interval that both joins and splits starts a new cell.
    std::vector<int> continues(cur.size(), -1);  // prev interval the cur interval continues
    if (continue_cells) {
      const auto overlap = [&](std::size_t a, std::size_t b) {
        return std::min(prev[a].hi, cur[b].hi) - std::max(prev[a].lo, cur[b].lo) + 1;
      };
      std::vector<int> best_cur(prev.size(), -1), best_cur_rows(prev.size(), 0);
      std::vector<int> best_prev(cur.size(), -1), best_prev_rows(cur.size(), 0);
      for (std::size_t a = 0, b = 0; a < prev.size() && b < cur.size();) {
        if (prev[a].lo <= cur[b].hi && cur[b].lo <= prev[a].hi) {
          const int rows = overlap(a, b);
          if (rows > best_cur_rows[a]) best_cur_rows[a] = rows, best_cur[a] = static_cast<int>(b);
          if (rows > best_prev_rows[b]) best_prev_rows[b] = rows, best_prev[b] = static_cast<int>(a);
        }
        if (prev[a].hi < cur[b].hi) ++a; else ++b;
      }
      for (std::size_t b = 0; b < cur.size(); ++b) {
        const int a = best_prev[b];
        if (a < 0) continue;
        if (cur_count[b] == 1 && prev_count[a] > 1 && best_cur[a] == static_cast<int>(b)) continues[b] = a;  // split
        if (cur_count[b] > 1 && prev_count[a] == 1) continues[b] = a;                                       // join
      }
    }
    bool event = false;
    for (std::size_t b = 0; b < cur.size(); ++b) {
      if (cur_count[b] == 1 && prev_count[cur_only[b]] == 1) {
        cur[b].cell = prev[cur_only[b]].cell;
      } else if (continues[b] >= 0) {
        cur[b].cell = prev[continues[b]].cell;
        event = true;
      } else {
        cur[b].cell = static_cast<int>(parent.size());
        parent.push_back(cur[b].cell);
        event = event || cur_count[b] > 0;
      }
    }
    for (std::size_t a = 0; a < prev.size(); ++a) event = event || prev_count[a] > 1;
    if (event) ++d.critical_points;
    for (std::size_t a = 0, b = 0; a < prev.size() && b < cur.size();) {
      if (prev[a].lo <= cur[b].hi && cur[b].lo <= prev[a].hi && prev[a].cell != cur[b].cell) {
        edges.insert({std::min(prev[a].cell, cur[b].cell), std::max(prev[a].cell, cur[b].cell)});
      }
      if (prev[a].hi < cur[b].hi) ++a; else ++b;
    }
    columns[i] = cur;
    prev = std::move(cur);
  }

  // Label every region cell from the rotated intervals (nearest rotated sample, then 3x3).
  const int raw_cells = static_cast<int>(parent.size());
  d.label.assign(static_cast<std::size_t>(w) * h, -1);
  const auto lookup = [&](int i, int j) {
    if (i < 0 || i >= cols) return -1;
    const auto& c = columns[i];
    auto it = std::lower_bound(c.begin(), c.end(), j, [](const Interval& iv, int v) { return iv.hi < v; });
    return it != c.end() && it->lo <= j ? it->cell : -1;
  };
  std::vector<int> unlabelled;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!region.on(x, y)) continue;
      const double cx = x + 0.5, cy = y + 0.5;
      const int i = static_cast<int>(std::floor(ca * cx - sa * cy - qminx));
      const int j = static_cast<int>(std::floor(sa * cx + ca * cy - qminy));
      int l = lookup(i, j);
      for (int k = 0; l < 0 && k < 9; ++k) l = lookup(i + k % 3 - 1, j + k / 3 - 1);
      d.label[static_cast<std::size_t>(y) * w + x] = l;
      if (l < 0) unlabelled.push_back(y * w + x);
    }
  }
  // Region cells the simplified shape left out take the label of the nearest labelled cell: a
  // breadth-first search from the labelled cells in raster order. Only those next to an
  // unlabelled cell can give a label (labels are only ever added), so only they are queued, in
  // the same order: the same labels, without a queue entry per cell of the region.
  std::vector<int> seeds;
  for (const int u : unlabelled) {
    const int x = u % w, y = u / w;
    for (int k = 0; k < 9; ++k) {
      const int nx = x + k % 3 - 1, ny = y + k / 3 - 1;
      if (region.on(nx, ny) && d.label[static_cast<std::size_t>(ny) * w + nx] >= 0) seeds.push_back(ny * w + nx);
    }
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::deque<int> queue(seeds.begin(), seeds.end());
  while (!queue.empty()) {
    const int idx = queue.front();
    queue.pop_front();
    const int x = idx % w, y = idx / w;
    for (int k = 0; k < 9; ++k) {
      const int nx = x + k % 3 - 1, ny = y + k / 3 - 1;
      if (!region.on(nx, ny)) continue;
      int& l = d.label[static_cast<std::size_t>(ny) * w + nx];
      if (l < 0) {
        l = d.label[idx];
        queue.push_back(ny * w + nx);
      }
    }
  }
  if (raw_cells == 0) {
    // Nothing of the shape survived (a region thinner than the simplification): one cell.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (region.on(x, y)) d.label[static_cast<std::size_t>(y) * w + x] = 0;
    parent = {0};
  }

  // Merge small cells into their largest neighbour, smallest first.
  std::vector<std::size_t> size(parent.size(), 0);
  for (int l : d.label) if (l >= 0) ++size[l];
  std::vector<std::vector<int>> neighbours(parent.size());
  for (const auto& [a, b] : edges) neighbours[a].push_back(b), neighbours[b].push_back(a);
  std::vector<int> order(parent.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] < size[b]; });
  std::vector<std::size_t> root_size = size;
  for (int c : order) {
    const int rc = findRoot(parent, c);
    if (root_size[rc] >= min_cell_cells) continue;
    int best = -1;
    for (int n : neighbours[c]) {
      const int rn = findRoot(parent, n);
      if (rn != rc && (best < 0 || root_size[rn] > root_size[best])) best = rn;
    }
    if (best < 0) continue;
    parent[rc] = best;
    root_size[best] += root_size[rc];
    ++d.merged_small_cells;
  }
  // Cells are numbered in the raster order of their first grid cell; each raw cell's root is
  // looked up once.
  std::vector<int> compact(parent.size(), -1), final_label(parent.size(), -1);
  for (auto& l : d.label) {
    if (l < 0) continue;
    if (final_label[l] < 0) {
      const int r = findRoot(parent, l);
      if (compact[r] < 0) compact[r] = d.cell_count++;
      final_label[l] = compact[r];
    }
    l = final_label[l];
  }
  d.cell_size.assign(d.cell_count, 0);
  for (int l : d.label) if (l >= 0) ++d.cell_size[l];
  std::set<std::pair<int, int>> reeb;
  for (const auto& [a, b] : edges) {
    const int ra = compact[findRoot(parent, a)], rb = compact[findRoot(parent, b)];
    if (ra >= 0 && rb >= 0 && ra != rb) reeb.insert({std::min(ra, rb), std::max(ra, rb)});
  }
  d.reeb_edges.assign(reeb.begin(), reeb.end());
  return d;
}

}  // namespace mapstation::planning
