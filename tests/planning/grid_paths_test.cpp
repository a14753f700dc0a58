// GridPaths' two searches against each other and against a plain Dijkstra in double precision
// (written here, the reference): the jump point search (no expansion limit) and the A* (with one)
// find paths of the shortest length on random clutter, walls with gaps, a comb whose only path
// is over 4000 cells long, and a real map, and the same "no path"; every step of a path is a
// move of the grid (one cell, no corner cutting) through passable cells.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/planning/configuration_space.hpp"
#include "mapstation/planning/grid_paths.hpp"
#include "test_data.hpp"

namespace mapstation::planning {
namespace {

constexpr std::size_t kUnlimitedAStar = std::numeric_limits<std::size_t>::max();

// The octile length of a cell path, after checking each step is a legal move.
double checkedLength(const Mask& m, const std::vector<Eigen::Vector2i>& cells) {
  double len = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    EXPECT_TRUE(m.on(cells[k].x(), cells[k].y())) << "cell " << k << " is not passable";
    if (k == 0) continue;
    const Eigen::Vector2i d = cells[k] - cells[k - 1];
    EXPECT_TRUE(std::abs(d.x()) <= 1 && std::abs(d.y()) <= 1 && d != Eigen::Vector2i::Zero()) << "step " << k;
    if (d.x() != 0 && d.y() != 0) {
      EXPECT_TRUE(m.on(cells[k - 1].x() + d.x(), cells[k - 1].y()) && m.on(cells[k - 1].x(), cells[k - 1].y() + d.y()))
          << "step " << k << " cuts a corner";
      len += M_SQRT2;
    } else {
      len += 1.0;
    }
  }
  return len;
}

// The shortest 8-connected path length (no corner cutting) from a to b, by Dijkstra in double
// precision; +inf when there is none.
double referenceLength(const Mask& m, const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
  const int w = m.width;
  std::vector<double> dist(m.v.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int start = a.y() * w + a.x(), goal = b.y() * w + b.x();
  dist[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    if (i == goal) return d;
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !m.on(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (!m.on(x + dx, y) || !m.on(x, y + dy))) continue;
        const double nd = d + (dx != 0 && dy != 0 ? M_SQRT2 : 1.0);
        const int j = (y + dy) * w + x + dx;
        if (nd < dist[j]) dist[j] = nd, open.push({nd, j});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

void compareSearches(const Mask& m, std::mt19937& rng, int pairs) {
  GridPaths paths(m, 0.05);
  std::uniform_int_distribution<int> ux(0, m.width - 1), uy(0, m.height - 1);
  int found = 0, none = 0;
  for (int q = 0; q < pairs;) {
    const Eigen::Vector2i a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    if (!m.on(a.x(), a.y()) || !m.on(b.x(), b.y())) continue;
    ++q;
    const auto jps = paths.cellPath(a, b);
    const auto astar = paths.cellPath(a, b, kUnlimitedAStar);
    const double reference = referenceLength(m, a, b);
    ASSERT_EQ(jps.has_value(), std::isfinite(reference)) << a.transpose() << " -> " << b.transpose();
    ASSERT_EQ(astar.has_value(), std::isfinite(reference)) << a.transpose() << " -> " << b.transpose();
    if (!jps) {
      ++none;
      continue;
    }
    ++found;
    ASSERT_FALSE(jps->empty());
    EXPECT_EQ(jps->front(), a);
    EXPECT_EQ(jps->back(), b);
    // Float path costs: within a millionth of the length.
    EXPECT_NEAR(checkedLength(m, *jps), reference, 1e-6 * reference + 1e-6) << a.transpose() << " -> " << b.transpose();
    EXPECT_NEAR(checkedLength(m, *astar), reference, 1e-6 * reference + 1e-6) << a.transpose() << " -> " << b.transpose();
  }
  EXPECT_GT(found, pairs / 4);
  ::testing::Test::RecordProperty("no_path", none);
}

TEST(GridPaths, JumpPointSearchFindsPathsAsShortAsTheAStarOnRandomClutter) {
  std::mt19937 rng(11);
  for (const double density : {0.05, 0.2, 0.35}) {
    Mask m(90, 70, 1);
    std::bernoulli_distribution blocked(density);
    for (auto& c : m.v) c = blocked(rng) ? 0 : 1;
    compareSearches(m, rng, 150);
  }
}

TEST(GridPaths, JumpPointSearchFindsPathsAsShortAsTheAStarThroughWallsWithGaps) {
  std::mt19937 rng(5);
  Mask m(120, 80, 1);
  for (int x = 15; x < 120; x += 17) {
    const int gap = 5 + (x * 7) % 60;
    for (int y = 0; y < 80; ++y)
      if (y < gap || y > gap + 2) m.at(x, y) = 0;
  }
  for (int y = 20; y < 80; y += 23)
    for (int x = 0; x < 100; ++x)
      if (x % 31 > 2) m.at(x, y) = 0;
  m.at(40, 40) = 0, m.at(41, 41) = 0;  // two cells touching at a corner: no way between them
  compareSearches(m, rng, 300);
}

TEST(GridPaths, BothSearchesFindTheOnlyPathThroughAComb) {
  // Walls every 4 columns with a gap at the top and the bottom in turn: the one path from one
  // corner to the other winds for over 4000 cells. (A priority tolerance of 1e-4 threw valid open
  // entries away beyond about 2048 cells of g + h: no path was found.)
  Mask m(400, 40, 1);
  for (int x = 2, k = 0; x < 400; x += 4, ++k)
    for (int y = 0; y < 40; ++y)
      if (k % 2 == 0 ? y != 39 : y != 0) m.at(x, y) = 0;
  GridPaths paths(m, 0.05);
  const double reference = referenceLength(m, {0, 0}, {399, 0});
  ASSERT_GT(reference, 4000.0);
  const auto jps = paths.cellPath({0, 0}, {399, 0});
  const auto astar = paths.cellPath({0, 0}, {399, 0}, kUnlimitedAStar);
  ASSERT_TRUE(jps.has_value());
  ASSERT_TRUE(astar.has_value());
  EXPECT_NEAR(checkedLength(m, *jps), reference, 1e-6 * reference);
  EXPECT_NEAR(checkedLength(m, *astar), reference, 1e-6 * reference);
}

TEST(GridPaths, ADiagonalGapIsNotAPath) {
  Mask m(10, 10, 0);
  for (int k = 0; k < 5; ++k) m.at(k, k) = 1;  // only diagonal neighbours: corner cutting everywhere
  GridPaths paths(m, 0.05);
  EXPECT_FALSE(paths.cellPath({0, 0}, {4, 4}).has_value());
  EXPECT_FALSE(paths.cellPath({0, 0}, {4, 4}, kUnlimitedAStar).has_value());
  const auto same = paths.cellPath({2, 2}, {2, 2});
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(same->size(), 1u);
}

TEST(GridPaths, JumpPointSearchOnARealMapAsShortAsTheAStar) {
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/ipa_lab_f_scan/lab_f_scan.yaml");
  io::GridLoadOptions load;
  load.gray205_as_unknown = false;
  const auto grid = io::readGridMap(yaml, nullptr, load);
  const ConfigurationSpace cs = buildConfigurationSpace(grid, {}, 0.25, std::nullopt);
  std::mt19937 rng(3);
  compareSearches(cs.reachable, rng, 60);
}

}  // namespace
}  // namespace mapstation::planning
