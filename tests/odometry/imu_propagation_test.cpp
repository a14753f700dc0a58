// IMU propagation and start-up: the error-state transition against numeric differences, dead
// reckoning on an analytic motion, the static / moving initialization, and propagation over short
// windows of real IMU data (gtsam_points/continuous) against its trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/odometry/imu_initializer.hpp"
#include "mapstation/odometry/imu_propagation.hpp"
#include "test_data.hpp"

namespace mapstation::odometry {
namespace {

using Eigen::Vector3d;

ImuState someState() {
  ImuState x;
  x.R = geometry::rotationFromRodrigues(Vector3d(0.3, -0.2, 0.9));
  x.p = Vector3d(1.0, -2.0, 0.5);
  x.v = Vector3d(0.8, 0.3, -0.1);
  x.bg = Vector3d(0.01, -0.02, 0.005);
  x.ba = Vector3d(0.05, 0.02, -0.03);
  x.g = Vector3d(0.1, -0.05, -9.8);
  return x;
}

TEST(ImuPropagation, BoxPlusAndMinusAreInverse) {
  const ImuState x = someState();
  StateVector d;
  for (int i = 0; i < kStateDim; ++i) d(i) = 0.01 * (i + 1) * (i % 2 ? -1.0 : 1.0);
  const StateVector back = boxMinus(boxPlus(x, d), x);
  EXPECT_LT((back - d).norm(), 1e-12);
}

TEST(ImuPropagation, TransitionMatchesNumericDifferences) {
  const ImuState x = someState();
  const Vector3d gyro(0.4, -0.3, 0.8), acc(0.5, 1.2, 9.6);
  const double dt = 0.01;
  const StateCovariance F = imuTransition(x, gyro, acc, dt);
  const ImuState y = propagateImu(x, gyro, acc, dt);
  StateCovariance numeric;
  const double h = 1e-6;
  for (int i = 0; i < kStateDim; ++i) {
    StateVector e = StateVector::Zero();
    e(i) = h;
    const StateVector plus = boxMinus(propagateImu(boxPlus(x, e), gyro, acc, dt), y);
    const StateVector minus = boxMinus(propagateImu(boxPlus(x, -e), gyro, acc, dt), y);
    numeric.col(i) = (plus - minus) / (2.0 * h);
  }
  EXPECT_LT((F - numeric).cwiseAbs().maxCoeff(), 1e-6) << "analytic\n" << F << "\nnumeric\n" << numeric;
}

TEST(ImuPropagation, CovarianceGrowsWithTheProcessNoise) {
  ImuState x = someState();
  StateCovariance P = StateCovariance::Identity() * 1e-6;
  ImuNoiseDensities noise;
  for (int k = 0; k < 100; ++k) x = propagateImu(x, Vector3d(0.1, 0.0, 0.2), Vector3d(0.0, 0.0, 9.8), 0.01, &P, noise);
  // One second: the velocity variance grows by at least accel_noise^2 * 1 s.
  EXPECT_GT(P(kVel, kVel), noise.accel_noise * noise.accel_noise);
  EXPECT_TRUE(P.isApprox(P.transpose(), 1e-12));
  EXPECT_GT(P.ldlt().vectorD().minCoeff(), 0.0);
}

// A body turning at a constant rate while accelerating in the world: ideal samples at 200 Hz.
TEST(ImuPropagation, DeadReckoningFollowsAnAnalyticMotion) {
  const Vector3d omega(0.05, -0.1, 0.5), a_world(0.3, -0.2, 0.1), g(0.0, 0.0, -9.81);
  auto R_at = [&](double t) { return geometry::rotationFromRodrigues(omega * t); };
  geometry::ImuStream samples;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 0.005;
    geometry::ImuSample s;
    s.t = t;
    s.gyro = omega;
    s.acc = R_at(t).transpose() * (a_world - g);
    samples.push_back(s);
  }
  ImuState start;
  start.g = g;
  start.v = Vector3d(1.0, 0.0, 0.0);
  const std::vector<ImuState> states = integrateImuWindow(start, samples, 2.0);
  ASSERT_EQ(states.size(), 401u);  // the start, 399 samples inside, the end
  const ImuState& end = states.back();
  EXPECT_DOUBLE_EQ(end.t, 2.0);
  const Vector3d p_true = start.v * 2.0 + 0.5 * a_world * 4.0;
  // The midpoint attitude keeps the turning body's acceleration from tilting: sub-millimetre.
  EXPECT_LT((end.p - p_true).norm(), 1e-3);
  EXPECT_LT(geometry::rotationAngle(end.R.transpose() * R_at(2.0)), 1e-9);
  EXPECT_LT((end.v - (start.v + 2.0 * a_world)).norm(), 1e-3);
}

TEST(ImuPropagation, InterpolatesAndClampsSamples) {
  geometry::ImuStream s(2);
  s[0].t = 1.0;
  s[1].t = 2.0;
  s[1].gyro = Vector3d(1.0, 2.0, 3.0);
  EXPECT_TRUE(interpolateImu(s, 1.25).gyro.isApprox(Vector3d(0.25, 0.5, 0.75)));
  EXPECT_TRUE(interpolateImu(s, 0.0).gyro.isZero());
  EXPECT_TRUE(interpolateImu(s, 5.0).gyro.isApprox(s[1].gyro));
}

geometry::ImuStream staticSamples(const Eigen::Matrix3d& R_world_imu, const Vector3d& bias, double noise, int count,
                                  unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  geometry::ImuStream samples;
  for (int k = 0; k < count; ++k) {
    geometry::ImuSample s;
    s.t = 10.0 + 0.005 * k;
    s.gyro = bias + Vector3d(n(rng), n(rng), n(rng)) * 0.1;
    s.acc = R_world_imu.transpose() * Vector3d(0.0, 0.0, geometry::kStandardGravity) + Vector3d(n(rng), n(rng), n(rng));
    samples.push_back(s);
  }
  return samples;
}

TEST(ImuInitializer, StaticStartGivesGravityAndGyroBias) {
  const Eigen::Matrix3d R = geometry::rotationFromRodrigues(Vector3d(0.2, -0.3, 1.0));
  const Vector3d bias(0.003, -0.004, 0.002);
  const ImuInitialization init = initializeFromImu(staticSamples(R, bias, 0.02, 400, 1));
  ASSERT_TRUE(init.ok) << init.message;
  EXPECT_TRUE(init.is_static) << init.message;
  EXPECT_EQ(init.samples, 201);  // 1 s at 200 Hz, both ends
  const Vector3d expected = R.transpose() * Vector3d(0.0, 0.0, -geometry::kStandardGravity);
  EXPECT_LT(std::acos(init.gravity_imu.normalized().dot(expected.normalized())), 1e-3);
  EXPECT_NEAR(init.gravity_imu.norm(), geometry::kStandardGravity, 1e-12);
  EXPECT_LT((init.gyro_bias - bias).norm(), 5e-4);
}

TEST(ImuInitializer, MovingStartIsReportedAndLeavesTheBiasToTheFilter) {
  geometry::ImuStream samples = staticSamples(Eigen::Matrix3d::Identity(), Vector3d::Zero(), 0.02, 400, 2);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    samples[k].gyro.z() += 0.6 * std::sin(0.05 * static_cast<double>(k));  // turning back and forth
    samples[k].acc.x() += 1.5 * std::cos(0.04 * static_cast<double>(k));
  }
  const ImuInitialization init = initializeFromImu(samples);
  ASSERT_TRUE(init.ok) << init.message;
  EXPECT_FALSE(init.is_static);
  EXPECT_TRUE(init.gyro_bias.isZero());
  EXPECT_NE(init.message.find("not static"), std::string::npos) << init.message;
}

TEST(ImuInitializer, RefusesTooFewSamplesAndAccelerationInG) {
  EXPECT_FALSE(initializeFromImu(staticSamples(Eigen::Matrix3d::Identity(), Vector3d::Zero(), 0.01, 5, 3)).ok);
  geometry::ImuStream in_g = staticSamples(Eigen::Matrix3d::Identity(), Vector3d::Zero(), 0.0, 100, 4);
  for (auto& s : in_g) s.acc *= 1e-2;  // nearly zero specific force
  const ImuInitialization init = initializeFromImu(in_g);
  EXPECT_FALSE(init.ok);
  EXPECT_NE(init.message.find("nearly zero"), std::string::npos) << init.message;
  EXPECT_FALSE(ImuInitializerOptions{}.validate().size());
  ImuInitializerOptions bad;
  bad.window = 0.0;
  EXPECT_FALSE(bad.validate().empty());
}

// Real IMU (100 Hz) and the trajectory of the same run (10 Hz, T_world_imu, z up): starting
// from the trajectory's pose and velocity, 1 s of dead reckoning must stay close to it. This pins
// the conventions (specific force vs acceleration, gravity sign, body-frame rates) on real data.
TEST(ImuPropagation, ShortWindowsOfRealImuFollowTheTrajectory) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/gtsam_points/continuous");
  const geometry::ImuStream imu = io::readImu(dir / "imu.txt");
  const geometry::Trajectory traj = io::readTrajectory(dir / "traj.txt", io::TrajectoryFormat::Tum);
  ASSERT_GT(imu.size(), 20000u);
  ASSERT_GT(traj.size(), 2000u);
  // Gyro bias from the first second (the recording starts at rest).
  const ImuInitialization init = initializeFromImu(imu);
  ASSERT_TRUE(init.ok) << init.message;
  double sum_position = 0.0, sum_rotation = 0.0, worst_position = 0.0;
  int windows = 0;
  for (std::size_t k = 10; k + 12 < traj.size(); k += 50) {
    const auto& a = traj[k];
    if (a.t < imu.front().t + 1.0 || a.t + 1.0 > imu.back().t) continue;
    ImuState start;
    start.t = a.t;
    start.R = a.pose.linear();
    start.p = a.pose.translation();
    // Central difference of the 10 Hz positions: the velocity at a.t to about a centimetre per second.
    start.v = (traj[k + 1].pose.translation() - traj[k - 1].pose.translation()) / (traj[k + 1].t - traj[k - 1].t);
    start.bg = init.gyro_bias;
    start.g = Vector3d(0.0, 0.0, -init.accel_norm);  // the local |f| at rest absorbs the scale error
    const auto& b = traj[k + 10];  // one second later
    const ImuState end = integrateImuWindow(start, imu, b.t).back();
    const double dp = (end.p - b.pose.translation()).norm();
    const double dr = geometry::rotationAngle(end.R.transpose() * b.pose.linear()) * 180.0 / M_PI;
    sum_position += dp;
    sum_rotation += dr;
    worst_position = std::max(worst_position, dp);
    ++windows;
  }
  ASSERT_GT(windows, 40);
  const double mean_position = sum_position / windows, mean_rotation = sum_rotation / windows;
  std::printf("real IMU, %d windows of 1 s: mean position error %.3f m (worst %.3f m), mean rotation error %.3f deg\n",
              windows, mean_position, worst_position, mean_rotation);
  // A wrong gravity sign or frame gives metres and tens of degrees; the residual here is the
  // unmodelled accelerometer bias and the velocity taken from 10 Hz positions.
  EXPECT_LT(mean_position, 0.04);
  EXPECT_LT(worst_position, 0.10);
  EXPECT_LT(mean_rotation, 0.1);
}

}  // namespace
}  // namespace mapstation::odometry
