// The loop-closure claim of scripts/bench loops on a smaller drive, as a user runs it: a simulated
// garage drive with drifted odometry (`simulate --drifted-odometry`), imported (`new --odometry`),
// `--batch --steps loops,posegraph`, exported and scored with `eval`. Every accepted loop must lie
// within 0.2 m / 1 deg of the true relative pose, and the pose graph must cut the ATE clearly.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using geometry::Pose3;
using test::runMapstation;

double ateRmse(const fs::path& truth, const fs::path& estimate, const fs::path& json) {
  const auto eval = runMapstation({"eval", "--gt", truth.string(), "--est", estimate.string(), "--align", "se3",
                                   "--json", json.string()});
  EXPECT_EQ(eval.exit_code, 0) << eval.err;
  std::ifstream in(json);
  return nlohmann::json::parse(in).at("ate_rmse_m").get<double>();
}

TEST(LoopClosureClaim, DriftedGarageDriveClosesWithTrueLoopsAndAClearAteDrop) {
  const auto dir = test::freshTempDir("loop_closure_claim");
  const auto sim_dir = dir / "sim";
  // 100 s with the default Avia (as the benchmark): the lap (85 m) closes after ~87 s.
  const auto sim = runMapstation({"simulate", "--out", sim_dir.string(), "--duration", "100", "--seed", "1",
                                  "--drifted-odometry"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path truth_file = sim_dir / "ground_truth" / "scan_poses.tum";
  const fs::path drifted = sim_dir / "ground_truth" / "drifted_odometry.tum";
  const geometry::Trajectory truth = io::readTrajectory(truth_file, io::TrajectoryFormat::Tum);
  {
    std::ofstream times(sim_dir / "times.txt");
    for (const auto& p : truth) times << std::to_string(p.t) << "\n";
  }

  const auto session_dir = dir / "session";
  const auto created = runMapstation({"new", session_dir.string(), "--scans", (sim_dir / "scans" / "*.pcd").string(),
                                      "--odometry", drifted.string(), "--timestamps", (sim_dir / "times.txt").string()});
  ASSERT_EQ(created.exit_code, 0) << created.err;
  const auto batch = runMapstation({"--batch", session_dir.string(), "--steps", "loops,posegraph"});
  ASSERT_EQ(batch.exit_code, 0) << batch.out << batch.err;
  std::printf("%s", batch.out.c_str());

  const session::Session s = session::loadSession(session_dir);
  ASSERT_EQ(s.scans.size(), truth.size());
  std::size_t accepted = 0;
  for (const auto& loop : s.loop_closures) {
    if (loop.status != session::LoopStatus::Accepted) continue;
    ++accepted;
    std::size_t i = s.scans.size(), j = s.scans.size();
    for (std::size_t k = 0; k < s.scans.size(); ++k) {
      if (s.scans[k].id == loop.from) i = k;
      if (s.scans[k].id == loop.to) j = k;
    }
    ASSERT_LT(i, truth.size());
    ASSERT_LT(j, truth.size());
    const Pose3 T = truth[i].pose.inverse() * truth[j].pose;
    const Pose3 E = T.inverse() * loop.measurement;
    const double dt = E.translation().norm();
    const double dr = Eigen::AngleAxisd(E.rotation()).angle() * 180.0 / M_PI;
    EXPECT_LE(dt, 0.2) << "loop " << loop.from << " -> " << loop.to << " (" << loop.method << ")";
    EXPECT_LE(dr, 1.0) << "loop " << loop.from << " -> " << loop.to << " (" << loop.method << ")";
  }
  EXPECT_GE(accepted, 1u);
  EXPECT_LE(s.loop_closures.size(), 200u);

  for (const char* set : {"odometry", "optimized"}) {
    const auto exported = runMapstation({"export", session_dir.string(), "--poses", set, "--format", "tum", "-o",
                                         (dir / (std::string(set) + ".tum")).string()});
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
  }
  const double before = ateRmse(truth_file, dir / "odometry.tum", dir / "eval_odometry.json");
  const double after = ateRmse(truth_file, dir / "optimized.tum", dir / "eval_optimized.json");
  std::printf("[claim] %zu accepted loops of %zu; ATE %.3f m -> %.3f m (%.1fx)\n", accepted, s.loop_closures.size(),
              before, after, before / after);
  EXPECT_GT(before, 0.1);  // there is a drift to remove
  EXPECT_LT(after * 3.0, before);
}

}  // namespace
}  // namespace mapstation
