// Convergence from perturbed guesses on real outdoor pairs (issue 20): reference * perturbation of
// 0.3 m / 3 deg and 1 m / 10 deg (seeded random directions), with the options `mapstation
// register` uses. KITTI and BALM: every run within 3 cm / 0.5 deg of the reference. hku_mb (sparse
// Livox keyframes 3-6 m apart, little overlap): floors at the counts measured when this test was
// written (registration_convergence_bench prints them; BENCHMARK.md has the run), so a regression
// shows. The references are not ground truth (real_pairs.hpp).
#include <gtest/gtest.h>

#include "mapstation/registration/register_clouds.hpp"
#include "real_pairs.hpp"
#include "test_data.hpp"

namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::geometry::Pose3;

namespace {

struct Guess {
  double metres, degrees;
};
const Guess kGuesses[] = {{0.3, 3.0}, {1.0, 10.0}};
constexpr int kSeeds = 2;

reg::RegistrationOptions cliOptions(reg::RegistrationMethod method) {
  reg::RegistrationOptions o;  // the register command's defaults
  o.method = method;
  o.threads = 2;
  o.ndt.inlier_distance = o.icp.correspondence_distances.back();
  return o;
}

// Runs from every guess and seed; returns how many ended within (cm, deg), failing the test for
// each one outside when `every` is set.
int converged(const std::vector<mt::RealPair>& pairs, reg::RegistrationMethod method, double cm, double deg,
              bool every) {
  int ok = 0;
  for (const mt::RealPair& p : pairs) {
    for (const Guess& g : kGuesses) {
      for (int seed = 1; seed <= kSeeds; ++seed) {
        const Pose3 guess = p.reference * mt::perturbation(g.metres, g.degrees, static_cast<std::uint32_t>(seed));
        const reg::RegistrationResult r = reg::registerClouds(p.source, p.target, guess, cliOptions(method));
        const mt::PoseError e = mt::poseError(r.T_target_source, p.reference);
        const bool within = r.usable() && e.cm <= cm && e.deg <= deg;
        ok += within;
        if (every) {
          EXPECT_TRUE(within) << reg::registrationMethodName(method) << " " << p.name << " from " << g.metres << " m / "
                              << g.degrees << " deg, seed " << seed << ": " << e.cm << " cm, " << e.deg << " deg; "
                              << r.summary();
        }
      }
    }
  }
  return ok;
}

}  // namespace

TEST(RegistrationConvergence, KittiPairFromPerturbedGuesses) {
  MAPSTATION_SHARED_DATA_OR_SKIP(lidar, "lidar/gtsam_points/kitti_00");
  const std::vector<mt::RealPair> pairs = {mt::kittiPair(lidar.parent_path().parent_path())};
  for (auto m : {reg::RegistrationMethod::Ndt, reg::RegistrationMethod::PlaneIcp}) converged(pairs, m, 3.0, 0.5, true);
}

TEST(RegistrationConvergence, BalmKeyframesFromPerturbedGuesses) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/balm_realworld_30_59");
  const auto lidar = dir.parent_path();
  std::vector<mt::RealPair> pairs = mt::balmPairs(lidar, {30, 42, 54}, 1);  // consecutive, 0.4-0.7 m
  for (auto& p : mt::balmPairs(lidar, {30, 42}, 8)) pairs.push_back(std::move(p));  // 3.1-3.3 m, 32-46 deg
  for (auto m : {reg::RegistrationMethod::Ndt, reg::RegistrationMethod::PlaneIcp}) converged(pairs, m, 3.0, 0.5, true);
}

TEST(RegistrationConvergence, HkuKeyframesThreeToSixMetresApart) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/hku_mb_keyframes");
  const auto lidar = dir.parent_path();
  const std::vector<int> starts = {40, 100, 160, 220, 280, 340, 400};
  std::vector<mt::RealPair> pairs = mt::hkuPairs(lidar, starts, 3.0, 10.0, 45.0);
  for (auto& p : mt::hkuPairs(lidar, starts, 6.0, 10.0, 45.0)) pairs.push_back(std::move(p));
  ASSERT_EQ(pairs.size(), 10u);
  const int runs = static_cast<int>(pairs.size()) * 2 * kSeeds;
  // Measured: plane ICP 30 of 40, NDT 16 of 40 (within 10 cm / 1 deg of the SC-PGO poses). The floors
  // sit two runs below: a borderline run may land either side under other optimisation flags (the
  // sanitizer build is -O1), which is not a regression.
  const int icp = converged(pairs, reg::RegistrationMethod::PlaneIcp, 10.0, 1.0, false);
  const int ndt = converged(pairs, reg::RegistrationMethod::Ndt, 10.0, 1.0, false);
  EXPECT_GE(icp, 28) << "plane ICP: " << icp << " of " << runs;
  EXPECT_GE(ndt, 14) << "NDT: " << ndt << " of " << runs;
}
