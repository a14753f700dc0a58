// The planner's speed-ups must not change what it plans: the remembered grid searches give the
// answers a fresh search gives, and completing only the decompositions within complete_slack of
// the best tour (and refining the runner-up only within refine_slack) plans what completing all of
// them plans (on a real map).
#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>
#include <utility>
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
  o = {};
  o.sweep_prescreen_margin = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(planCoverage(g, {}, o), std::invalid_argument);
  o = {};
  o.sweep_variant_margin = std::numeric_limits<double>::infinity();
  EXPECT_THROW(planCoverage(g, {}, o), std::invalid_argument);
}

// The same coverage time and the same path, point for point.
void expectSamePlan(const CoveragePlan& a, const CoveragePlan& b) {
  EXPECT_EQ(a.coverage_time_s, b.coverage_time_s);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

// A map file planned with the default options and with `other` (a speed-up turned off).
std::pair<CoveragePlan, CoveragePlan> planDefaultAndWith(const std::string& yaml, const CoveragePlanOptions& other) {
  const geometry::OccupancyGrid g = io::readGridMap(yaml);
  return {planCoverage(g, {}, CoveragePlanOptions{}), planCoverage(g, {}, other)};
}

TEST(PlanSpeed, CompletingTheLikelyDecompositionsPlansWhatCompletingAllPlans) {
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/giraff_sarmis2/Sarmis2_map_adj.yaml");
  CoveragePlanOptions all;
  all.complete_slack = -1.0;
  all.refine_slack = -1.0;
  const auto [a, b] = planDefaultAndWith(yaml, all);
  // The slack left decompositions out here (two of the three, when the map was measured; three
  // of four before cluttered textbook decompositions were left out, textbook_cell_ratio).
  EXPECT_EQ(b.decompositions_completed, b.decompositions_tried);
  EXPECT_LT(a.decompositions_completed, b.decompositions_completed);
  expectSamePlan(a, b);
}

TEST(PlanSpeed, DirectionsFarBeyondTheKeepSlackAreNotSweptAndThePlanIsTheSame) {
  // The prescreens (sweep_prescreen_margin, sweep_variant_margin) leave out directions whose
  // estimate or first sweep is far beyond the keep slack's limit. Neither is a bound; on these
  // maps (as on all 32 benchmark maps) they change no plan. On fetch_office_2016 the kept
  // decomposition had 528 nodes against 540 when measured: a second start corner within the
  // slack was left out, and the tour is the same.
  for (const char* map : {"gridmaps/giraff_sarmis2/Sarmis2_map_adj.yaml", "gridmaps/fetch_office_2016/3_1_16_localization.yaml"}) {
    MAPSTATION_SHARED_DATA_OR_SKIP(yaml, map);
    CoveragePlanOptions all;
    all.sweep_prescreen_margin = -1.0;
    all.sweep_variant_margin = -1.0;
    const auto [a, b] = planDefaultAndWith(yaml, all);
    EXPECT_GT(a.sweep_directions_prescreened, 0u) << map;
    EXPECT_EQ(b.sweep_directions_prescreened, 0u) << map;
    EXPECT_LT(a.sweeps_built, b.sweeps_built) << map;
    EXPECT_LE(a.sweep_candidates, b.sweep_candidates) << map;
    expectSamePlan(a, b);
  }
}

TEST(PlanSpeed, CoarseDistancesAtTargetsAreTheFieldsValues) {
  // distancesAt (the transfer estimates) reads distancesFrom's field at the targets, also when
  // called again and again on the same scratch.
  const Mask m = wallRoom();
  CoarseDistances coarse(m, 0.05, 0.25, 40000);
  std::vector<int> targets{-1};
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x) targets.push_back(coarse.nodeOf({(x + 0.5) * 0.25, (y + 0.5) * 0.25}));
  const std::vector<std::vector<Eigen::Vector2d>> sources = {
      {{0.5, 0.5}}, {{3.5, 0.5}, {3.6, 0.6}}, {{1.0, 2.0}, {3.0, 2.0}, {0.2, 2.8}}};
  for (const float cutoff : {std::numeric_limits<float>::infinity(), 1.0f, 2.5f}) {
    for (const auto& src : sources) {
      const std::vector<float> field = coarse.distancesFrom(src, cutoff);
      std::vector<float> at(targets.size(), -7.f);
      coarse.distancesAt(src, cutoff, targets, at.data());
      for (std::size_t i = 0; i < targets.size(); ++i) {
        EXPECT_EQ(at[i], targets[i] < 0 ? 0.f : field[targets[i]]) << "target " << i << ", cutoff " << cutoff;
      }
    }
  }
}

TEST(PlanSpeed, ClutteredTextbookDecompositionsAreLeftOut) {
  // A textbook (non-continuing) decomposition with more than textbook_cell_ratio times the cells
  // of the continuing one is split by clutter: on the 32 benchmark maps such ones never gave the
  // plan kept. Here (3.2 times along the first direction, 1.75 along the second, when measured)
  // leaving it out plans the same path as keeping every decomposition.
  MAPSTATION_SHARED_DATA_OR_SKIP(yaml, "gridmaps/giraff_sarmis2/Sarmis2_map_adj.yaml");
  CoveragePlanOptions all;
  all.textbook_cell_ratio = -1.0;
  const auto [a, b] = planDefaultAndWith(yaml, all);
  EXPECT_EQ(b.decompositions_tried, 4u);
  EXPECT_EQ(a.decompositions_tried, 3u);
  expectSamePlan(a, b);
  CoveragePlanOptions bad;
  bad.textbook_cell_ratio = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(planCoverage(io::readGridMap(yaml), {}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mapstation::planning
