// Determinism: the same session and step parameters give the same results on 1 and 2 threads.
// The session is a short simulated garage drive (Avia-like); the step is odometry, with the
// scenario's own settings (what --batch would use) and only `threads` changed. Thread counts
// change the order of floating-point sums (TBB reductions), so the poses may differ by rounding:
// the bound is far below anything the pipeline or an operator could notice (1 µm, 1 µrad).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <iostream>

#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/session_simulator.hpp"
#include "steps/odometry_step.hpp"
#include "test_data.hpp"

namespace mapstation::reliability {
namespace {

class NoProgress : public pipeline::Progress {
 public:
  void report(double, const std::string&) override {}
  bool cancelled() const override { return false; }
};

session::Session odometryWith(const session::Session& input, int threads) {
  nlohmann::json options = input.settings.contains("odometry") ? input.settings["odometry"] : nlohmann::json::object();
  options["threads"] = threads;
  NoProgress progress;
  pipeline::StepResult result = pipeline::makeOdometryStep(options)->run(input, progress);
  EXPECT_NE(result.command, nullptr);
  session::Session out = input;
  if (result.command) result.command->apply(out);
  std::cout << "threads " << threads << ": " << result.summary.text << "\n";
  return out;
}

TEST(Determinism, OdometryOnOneAndTwoThreads) {
  simulation::SimulationOptions sim;
  sim.output_dir = test::freshTempDir("determinism_garage");
  sim.duration = 4.5;  // 45 scans: 2 s standing still, then the first 0.66 m of the drive
  sim.seed = 7;
  sim.threads = 2;
  sim.overwrite = true;
  simulation::simulateSession(sim);
  const session::Session input = session::loadSession(sim.output_dir);
  ASSERT_GE(input.scans.size(), 45u);

  const session::Session one = odometryWith(input, 1);
  const session::Session two = odometryWith(input, 2);
  double max_translation = 0.0, max_rotation = 0.0;
  for (std::size_t k = 0; k < input.scans.size(); ++k) {
    ASSERT_TRUE(one.scans[k].odometry && two.scans[k].odometry) << "scan " << k;
    const geometry::Pose3 delta = one.scans[k].odometry->inverse() * *two.scans[k].odometry;
    max_translation = std::max(max_translation, delta.translation().norm());
    max_rotation = std::max(max_rotation, Eigen::AngleAxisd(delta.rotation()).angle());
  }
  const geometry::Pose3 travelled = one.scans.front().odometry->inverse() * *one.scans.back().odometry;
  EXPECT_GT(travelled.translation().norm(), 0.5) << "the drive must move, or the test shows nothing";
  std::cout << input.scans.size() << " scans, " << travelled.translation().norm() << " m: largest pose difference between 1 and 2 threads "
            << max_translation << " m, " << max_rotation << " rad\n";
  EXPECT_LT(max_translation, 1e-6);
  EXPECT_LT(max_rotation, 1e-6);
  ASSERT_EQ(one.edges.size(), two.edges.size());
  for (std::size_t i = 0; i < one.edges.size(); ++i) {
    EXPECT_EQ(one.edges[i].from, two.edges[i].from);
    EXPECT_EQ(one.edges[i].to, two.edges[i].to);
    EXPECT_LT((one.edges[i].measurement.matrix() - two.edges[i].measurement.matrix()).cwiseAbs().maxCoeff(), 1e-6);
  }

  // And a second run on 2 threads is the same as the first (no run-to-run drift).
  const session::Session again = odometryWith(input, 2);
  for (std::size_t k = 0; k < input.scans.size(); ++k) {
    EXPECT_LT((again.scans[k].odometry->matrix() - two.scans[k].odometry->matrix()).cwiseAbs().maxCoeff(), 1e-6)
        << "scan " << k;
  }
}

}  // namespace
}  // namespace mapstation::reliability
