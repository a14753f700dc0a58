// GridPaths' search without an expansion limit: jump point search (Harabor and Grastien, "Online
// Graph Pruning for Pathfinding on Grid Maps", AAAI 2011) for the 8-connected grid without corner
// cutting that GridPaths' A* searches. It finds paths of the same (shortest) length as the A*,
// expanding only the jump points: the cells where a shortest path may have to turn. The
// transfers across a building were most of the planner's A* expansions (issue 21).
//
// The pruning rules for this move set (a diagonal step needs both cells beside it passable):
// - arriving diagonally at a cell, only the two straight directions of that diagonal and the
//   diagonal itself continue shortest paths (every other neighbour is as near or nearer to the
//   parent without this cell); no neighbour is ever forced;
// - arriving straight, the straight direction continues; the cell beside it, and the diagonal
//   beyond it, are forced where the cell beside the parent is blocked (the parent could have
//   reached them diagonally otherwise, at no more cost);
// - a straight jump stops at a cell with a forced neighbour, a diagonal jump at a cell from which
//   one of its straight jumps stops somewhere; both stop at the goal.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "mapstation/planning/grid_paths.hpp"

#include "grid_open_list.hpp"

namespace mapstation::planning {

bool GridPaths::jumpSearch(int sx, int sy, int gx, int gy, std::vector<Eigen::Vector2i>& cells) {
  const int w = passable_.width;
  const auto free = [this](int x, int y) { return passable_.on(x, y); };
  std::size_t scanned = 0;
  // The first cell beyond (x, y) along (dx, dy) where a shortest path may turn, into (x, y);
  // false when the jump runs into an obstacle first.
  const auto straight = [&](int& x, int& y, int dx, int dy) -> bool {
    for (;;) {
      x += dx, y += dy;
      if (!free(x, y)) return false;
      ++scanned;
      if (x == gx && y == gy) return true;
      if (dx != 0) {
        if ((free(x, y + 1) && !free(x - dx, y + 1)) || (free(x, y - 1) && !free(x - dx, y - 1))) return true;
      } else {
        if ((free(x + 1, y) && !free(x + 1, y - dy)) || (free(x - 1, y) && !free(x - 1, y - dy))) return true;
      }
    }
  };
  const auto jump = [&](int& x, int& y, int dx, int dy) -> bool {
    if (dx == 0 || dy == 0) return straight(x, y, dx, dy);
    for (;;) {
      if (!free(x + dx, y) || !free(x, y + dy)) return false;  // no corner cutting
      x += dx, y += dy;
      if (!free(x, y)) return false;
      ++scanned;
      if (x == gx && y == gy) return true;
      int hx = x, hy = y, vx = x, vy = y;
      if (straight(hx, hy, dx, 0) || straight(vx, vy, 0, dy)) return true;
    }
  };

  const auto h = [&](int x, int y) { return octileDistance(x, y, gx, gy); };
  PackedOpenList open(open_);
  const int goal = gy * w + gx;
  startAt(sy * w + sx, h(sx, sy), open);
  bool found = false;
  int dirs[8][2];
  while (!open.empty()) {
    float f;
    const int idx = open.pop(f);
    const int x = idx % w, y = idx / w;
    // Stale unless its priority is the cell's g + h now, computed as it was pushed (a tolerance on
    // f - h would fail on long paths: f's rounding grows past any fixed one beyond 2048 cells).
    if (f != g_[idx] + h(x, y)) continue;
    if (idx == goal) {
      found = true;
      break;
    }
    int n = 0;
    const int p = parent_[idx];
    if (p < 0) {
      for (int k = 0; k < 9; ++k)
        if (k != 4) dirs[n][0] = k % 3 - 1, dirs[n][1] = k / 3 - 1, ++n;
    } else {
      const int px = p % w, py = p / w;
      const int dx = (x > px) - (x < px), dy = (y > py) - (y < py);
      if (dx != 0 && dy != 0) {
        dirs[n][0] = dx, dirs[n][1] = 0, ++n;
        dirs[n][0] = 0, dirs[n][1] = dy, ++n;
        dirs[n][0] = dx, dirs[n][1] = dy, ++n;
      } else if (dx != 0) {
        dirs[n][0] = dx, dirs[n][1] = 0, ++n;
        for (const int s : {1, -1}) {
          if (free(x, y + s) && !free(x - dx, y + s)) {
            dirs[n][0] = 0, dirs[n][1] = s, ++n;
            dirs[n][0] = dx, dirs[n][1] = s, ++n;
          }
        }
      } else {
        dirs[n][0] = 0, dirs[n][1] = dy, ++n;
        for (const int s : {1, -1}) {
          if (free(x + s, y) && !free(x + s, y - dy)) {
            dirs[n][0] = s, dirs[n][1] = 0, ++n;
            dirs[n][0] = s, dirs[n][1] = dy, ++n;
          }
        }
      }
    }
    const float g_here = g_[idx];
    for (int k = 0; k < n; ++k) {
      int jx = x, jy = y;
      if (!jump(jx, jy, dirs[k][0], dirs[k][1])) continue;
      const int steps = std::max(std::abs(jx - x), std::abs(jy - y));
      const bool diagonal = dirs[k][0] != 0 && dirs[k][1] != 0;
      const float ng = g_here + static_cast<float>(steps * (diagonal ? M_SQRT2 : 1.0));
      const int j = jy * w + jx;
      if (stamp_[j] == current_ && g_[j] <= ng) continue;
      stamp_[j] = current_;
      g_[j] = ng;
      parent_[j] = idx;
      open.push(ng + h(jx, jy), j);
    }
  }
  expansions_ += scanned;
  if (!found) return false;
  // Every cell of the path: the straight and diagonal runs between the jump points.
  cells.clear();
  for (int idx = goal; idx >= 0;) {
    const int p = parent_[idx];
    int x = idx % w, y = idx / w;
    cells.emplace_back(x, y);
    if (p < 0) break;
    const int px = p % w, py = p / w;
    const int dx = (px > x) - (px < x), dy = (py > y) - (py < y);
    while (x + dx != px || y + dy != py) x += dx, y += dy, cells.emplace_back(x, y);
    idx = p;
  }
  std::reverse(cells.begin(), cells.end());
  return true;
}

}  // namespace mapstation::planning
