// The planner's speed-ups must not change what it plans: the remembered grid searches give the
// answers a fresh search gives, and completing only the decompositions within complete_slack of
// the best tour (and refining the runner-up only within refine_slack) plans what completing all of
// them plans (on a real map).
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <vector>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/planning/grid_paths.hpp"
#include "planning_test_maps.hpp"
#include "test_data.hpp"

namespace mapstation::planning {
namespace {

using geometry::Occupancy;

// A room with a wall across most of it: links from one side to the other need a grid search.
Mask wallRoom() {
  Mask m(80, 60);
  for (int y = 2; y < 58; ++y)
    for (int x = 2; x < 78; ++x) m.at(x, y) = 1;
  for (int y = 2; y < 45; ++y) m.at(40, y) = m.at(41, y) = 0;
  return m;
}

TEST(PlanSpeed, RememberedSearchesAnswerAsAFreshSearch) {
  const Mask m = wallRoom();
  GridPaths remembered(m, 0.05);
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> queries = {
      {{0.5, 0.5}, {3.5, 0.5}}, {{1.0, 2.0}, {3.0, 1.0}}, {{0.2, 0.2}, {3.8, 2.8}}, {{3.5, 0.5}, {0.5, 0.5}}};
  for (const std::size_t limit : {std::size_t{0}, std::size_t{50}}) {
    for (const auto& [a, b] : queries) {
      GridPaths fresh(m, 0.05);
      const auto expected = fresh.connect(a, b, limit);
      const auto first = remembered.connect(a, b, limit);
      const std::size_t searches = remembered.searches();
      const auto again = remembered.connect(a, b, limit);
      EXPECT_EQ(remembered.searches(), searches) << "the second query is answered from memory";
      ASSERT_EQ(first.has_value(), expected.has_value());
      ASSERT_EQ(again.has_value(), expected.has_value());
      if (!expected) continue;
      ASSERT_EQ(first->size(), expected->size());
      ASSERT_EQ(again->size(), expected->size());
      for (std::size_t i = 0; i < expected->size(); ++i) {
        EXPECT_EQ((*first)[i], (*expected)[i]);
        EXPECT_EQ((*again)[i], (*expected)[i]);
      }
    }
  }
  // The wall needs a detour: the search found one (more than the two end points), and a tight
  // expansion budget makes it give up, remembered as such.
  const auto detour = remembered.connect({1.0, 1.0}, {3.0, 1.0});
  ASSERT_TRUE(detour.has_value());
  EXPECT_GT(detour->size(), 2u);
  EXPECT_FALSE(remembered.connect({1.0, 1.0}, {3.0, 1.0}, 5).has_value());
  EXPECT_FALSE(remembered.connect({1.0, 1.0}, {3.0, 1.0}, 5).has_value());
}

TEST(PlanSpeed, SlacksAreValidated) {
  auto g = test::blankGrid(40, 40);
  test::fillRect(g, 5, 5, 35, 35, Occupancy::Free);
  CoveragePlanOptions o;
  o.complete_slack = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(planCoverage(g, {}, o), std::invalid_argument);
  o = {};
  o.refine_slack = std::numeric_limits<double>::infinity();
  EXPECT_THROW(planCoverage(g, {}, o), std::invalid_argument);
}

TEST(PlanSpeed, CompletingTheLikelyDecompositionsPlansWhatCompletingAllPlans) {
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/giraff_sarmis2/Sarmis2_map_adj.yaml");
  const geometry::OccupancyGrid g = io::readGridMap(yaml);
  CoveragePlanOptions likely;
  CoveragePlanOptions all;
  all.complete_slack = -1.0;
  all.refine_slack = -1.0;
  const CoveragePlan a = planCoverage(g, {}, likely), b = planCoverage(g, {}, all);
  // The slack left decompositions out here (three of the four, when the map was measured).
  EXPECT_EQ(b.decompositions_completed, b.decompositions_tried);
  EXPECT_LT(a.decompositions_completed, b.decompositions_completed);
  EXPECT_EQ(a.coverage_time_s, b.coverage_time_s);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

}  // namespace
}  // namespace mapstation::planning
