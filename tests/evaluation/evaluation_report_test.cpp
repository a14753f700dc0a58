#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mapstation/evaluation/evaluation_report.hpp"
#include "synthetic_trajectories.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

TEST(EvaluationReport, JsonCarriesTheHeadlineNumbers) {
  const auto reference = test::windingTrajectory(600);
  auto estimate = test::transformed(reference, test::someRigidTransform(), 1.0);
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    estimate[i].pose.translation().z() += 0.01 * static_cast<double>(i % 5);
  }
  const EvaluationResult r = evaluateTrajectory(reference, estimate);
  const auto j = nlohmann::json::parse(evaluationJson(r));
  EXPECT_DOUBLE_EQ(j.at("ate_rmse_m").get<double>(), r.ate.translation_m.rmse);
  EXPECT_DOUBLE_EQ(j.at("ate").at("translation").at("median_m").get<double>(), r.ate.translation_m.median);
  EXPECT_DOUBLE_EQ(j.at("rpe").at("delta").get<double>(), 10.0);
  EXPECT_EQ(j.at("rpe").at("delta_unit").get<std::string>(), "m");
  EXPECT_DOUBLE_EQ(j.at("rpe").at("trans_rmse_m").get<double>(), r.rpe.translation_m.rmse);
  EXPECT_DOUBLE_EQ(j.at("rpe").at("rot_rmse_deg").get<double>(), r.rpe.rotation_deg.rmse);
  ASSERT_TRUE(r.kitti.available);
  EXPECT_DOUBLE_EQ(j.at("kitti").at("t_rel_pct").get<double>(), r.kitti.t_rel_pct);
  EXPECT_DOUBLE_EQ(j.at("kitti").at("r_rel_deg_per_100m").get<double>(), r.kitti.r_rel_deg_per_100m);
  EXPECT_EQ(j.at("kitti").at("per_length").size(), r.kitti.per_length.size());
  EXPECT_EQ(j.at("alignment").at("mode").get<std::string>(), "se3");
  EXPECT_EQ(j.at("associated_pairs").get<std::size_t>(), 600u);
  EXPECT_FALSE(j.contains("kitti_unavailable"));
}

TEST(EvaluationReport, JsonLeavesOutWhatCouldNotBeMeasured) {
  const auto reference = test::windingTrajectory(8);  // ~9 m: no 10 m RPE pair, no KITTI segment
  const EvaluationResult r = evaluateTrajectory(reference, reference);
  const auto j = nlohmann::json::parse(evaluationJson(r));
  EXPECT_FALSE(j.contains("kitti"));
  EXPECT_FALSE(j.contains("rpe"));
  EXPECT_TRUE(j.at("kitti_unavailable").is_string());
  EXPECT_TRUE(j.at("rpe_unavailable").is_string());
  EXPECT_NEAR(j.at("ate_rmse_m").get<double>(), 0.0, 1e-9);
}

TEST(EvaluationReport, TableHasOneRowPerMetric) {
  const auto reference = test::windingTrajectory(600);
  const EvaluationResult r = evaluateTrajectory(reference, reference);
  const std::string table = formatEvaluationTable(r);
  for (const char* row : {"ATE translation (m)", "ATE rotation (deg)", "RPE 10 m translation (m)",
                          "RPE 10 m rotation (deg)", "KITTI drift  t_rel", "alignment    se3"}) {
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  }
  const std::string short_table = formatEvaluationTable(evaluateTrajectory(test::windingTrajectory(8),
                                                                           test::windingTrajectory(8)));
  EXPECT_NE(short_table.find("KITTI drift  n/a"), std::string::npos) << short_table;
  EXPECT_NE(short_table.find("no pose pair"), std::string::npos) << short_table;
}
