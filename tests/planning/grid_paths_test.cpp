// GridPaths' two searches against each other: the jump point search (no expansion limit) and the
// A* (with one) find paths of the same length on random clutter, walls with gaps and rooms, and
// the same "no path"; every step of the jump point search's path is a move of the grid (one cell,
// no corner cutting) through passable cells. Also a real map's transfers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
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
    ASSERT_EQ(jps.has_value(), astar.has_value()) << a.transpose() << " -> " << b.transpose();
    if (!jps) {
      ++none;
      continue;
    }
    ++found;
    ASSERT_FALSE(jps->empty());
    EXPECT_EQ(jps->front(), a);
    EXPECT_EQ(jps->back(), b);
    EXPECT_NEAR(checkedLength(m, *jps), checkedLength(m, *astar), 1e-3) << a.transpose() << " -> " << b.transpose();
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
