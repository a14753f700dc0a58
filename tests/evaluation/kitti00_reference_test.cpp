// Regression against published / stored numbers for KITTI 00 (shared/data/lidar/evo_kitti00,
// see its README): the KITTI devkit drift, evo's APE after SE(3) Umeyama, and evo's RPE.
#include <gtest/gtest.h>

#include "mapstation/evaluation/trajectory_evaluation.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "test_data.hpp"

using namespace mapstation;
using namespace mapstation::evaluation;

namespace {

struct Reference {
  const char* estimate_file;
  double t_rel_pct, r_rel_deg_per_100m, ape_rmse_m;
  double rpe_10m_on_estimate_path_m;  // evo 2018, stored in res_files/*_rpe.zip
};

// The README's figures are given to 4-5 digits; 0.1 % relative is the required agreement.
void expectWithinPermille(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 1e-3 * std::abs(expected)) << what;
}

void checkAgainstReference(const Reference& ref, double rpe_10m_on_reference_path_m) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/evo_kitti00");
  const auto gt = io::readTrajectory(dir / "KITTI_00_gt.txt", io::TrajectoryFormat::Kitti);
  const auto estimate = io::readTrajectory(dir / ref.estimate_file, io::TrajectoryFormat::Kitti);
  ASSERT_EQ(gt.size(), 4541u);
  ASSERT_EQ(estimate.size(), 4541u);

  EvaluationOptions options;
  options.association.method = AssociationMethod::ByIndex;
  options.alignment = AlignmentMode::SE3;
  const EvaluationResult r = evaluateTrajectory(gt, estimate, options);
  EXPECT_EQ(r.associated_pairs, 4541u);
  expectWithinPermille(r.reference_path_length_m, 3724.19, "path length");
  ASSERT_TRUE(r.kitti.available) << r.kitti.message;
  expectWithinPermille(r.kitti.t_rel_pct, ref.t_rel_pct, "KITTI t_rel");
  expectWithinPermille(r.kitti.r_rel_deg_per_100m, ref.r_rel_deg_per_100m, "KITTI r_rel");
  expectWithinPermille(r.ate.translation_m.rmse, ref.ape_rmse_m, "APE RMSE");
  if (rpe_10m_on_reference_path_m > 0.0) {
    ASSERT_TRUE(r.rpe.available());
    expectWithinPermille(r.rpe.translation_m.rmse, rpe_10m_on_reference_path_m, "RPE 10 m");
  }

  // The 2018 archives chose the pairs on the estimate's path (no alignment: RPE ignores it).
  RelativeErrorOptions old_evo;
  old_evo.pairs_on_estimate = true;
  expectWithinPermille(relativeError(gt, estimate, old_evo).translation_m.rmse,
                       ref.rpe_10m_on_estimate_path_m, "RPE 10 m, pairs on the estimate (evo 2018)");
}

}  // namespace

TEST(Kitti00Reference, OrbSlam2MatchesDevkitAndEvo) {
  // orb_ape.zip stats.json: rmse 1.3034497; orb_rpe.zip: rmse 0.22626134.
  checkAgainstReference({"KITTI_00_ORB.txt", 0.6997, 0.2533, 1.3034, 0.22626}, 0.21814);
}

TEST(Kitti00Reference, SptamMatchesDevkitAndEvo) {
  // sptam_ape.zip stats.json: rmse 3.7384879; sptam_rpe.zip: rmse 0.27607109.
  checkAgainstReference({"KITTI_00_SPTAM.txt", 1.4870, 0.5577, 3.7385, 0.27607}, 0.0);
}
