// The simulated IMU is consistent with the trajectory: integrating noise-free measurements
// gives the trajectory back, and the noise has the configured statistics.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/simulation/imu_simulator.hpp"
#include "mapstation/simulation/scenario.hpp"

namespace ms = mapstation::simulation;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

ms::SimulatedTrajectory garageTrajectory() {
  return ms::SimulatedTrajectory(ms::loadScenario(ms::scenarioPath(ms::findAssetsDir(), "garage")).trajectory);
}

}  // namespace

TEST(ImuSimulator, NoiseFreeMeasurementsIntegrateBackToTheTrajectory) {
  const ms::SimulatedTrajectory trajectory = garageTrajectory();
  ms::ImuOptions options;
  options.rate = 1000.0;  // noise and biases default to zero
  // A 5 s window during the start and the first turns (t = 5 .. 10 s).
  const double t0 = 5.0, t1 = 10.0;
  const ms::ImuSimulation imu = ms::simulateImu(trajectory, t1, options, 1);
  const auto first = static_cast<std::size_t>(t0 * options.rate);
  const auto last = static_cast<std::size_t>(t1 * options.rate);
  ASSERT_EQ(imu.samples.size(), last + 1);
  const ms::MotionState start = trajectory.state(imu.samples[first].t);
  Matrix3d R = start.world_from_body.linear();
  Vector3d v = start.velocity;
  Vector3d p = start.world_from_body.translation();
  const Vector3d gravity(0, 0, -options.gravity);
  for (std::size_t k = first; k < last; ++k) {
    const auto& a = imu.samples[k];
    const auto& b = imu.samples[k + 1];
    const double dt = b.t - a.t;
    // Midpoint rules: rotation by the mean rate, then world accelerations a = R f + g at both ends.
    const Matrix3d R_next = R * mapstation::geometry::rotationFromRodrigues(0.5 * (a.gyro + b.gyro) * dt);
    const Vector3d acc_a = R * a.acc + gravity, acc_b = R_next * b.acc + gravity;
    p += v * dt + (2.0 * acc_a + acc_b) * dt * dt / 6.0;
    v += 0.5 * (acc_a + acc_b) * dt;
    R = R_next;
  }
  const ms::MotionState end = trajectory.state(imu.samples[last].t);
  EXPECT_LT((p - end.world_from_body.translation()).norm(), 0.01);  // over ~4.5 m travelled
  EXPECT_LT((v - end.velocity).norm(), 0.005);
  EXPECT_LT(mapstation::geometry::rotationAngle(R.transpose() * end.world_from_body.linear()), 1e-3);
}

TEST(ImuSimulator, AtRestTheAccelerometerReadsGravityInTheBodyFrame) {
  const ms::SimulatedTrajectory trajectory = garageTrajectory();
  const ms::MotionState rest = trajectory.state(1.0);
  const auto sample = ms::idealImuSample(rest, 9.81);
  EXPECT_LT(sample.gyro.norm(), 1e-15);
  EXPECT_NEAR(sample.acc.norm(), 9.81, 1e-9);
  EXPECT_TRUE((rest.world_from_body.linear() * sample.acc).isApprox(Vector3d(0, 0, 9.81), 1e-12));
  EXPECT_GT(std::abs(sample.acc.x()) + std::abs(sample.acc.y()), 0.01);  // the floor tilts the body
}

TEST(ImuSimulator, NoiseHasTheConfiguredStatistics) {
  const ms::SimulatedTrajectory trajectory = garageTrajectory();
  ms::ImuOptions options;
  options.rate = 200.0;
  options.noise.gyro_noise_density = 2.4e-4;
  options.noise.accel_noise_density = 1.8e-3;
  options.noise.gyro_bias_initial_sigma = 3e-3;
  // No random walk: the bias stays at its initial draw, so the noise is measurable around it.
  const ms::ImuSimulation imu = ms::simulateImu(trajectory, 1.9, options, 5);  // standing still
  ASSERT_EQ(imu.samples.size(), 381u);
  const auto truth = ms::idealImuSample(trajectory.state(0.0), options.gravity);
  double gyro_sq = 0.0, acc_sq = 0.0;
  for (std::size_t k = 0; k < imu.samples.size(); ++k) {
    EXPECT_EQ(imu.gyro_bias[k], imu.gyro_bias[0]);
    gyro_sq += (imu.samples[k].gyro - truth.gyro - imu.gyro_bias[k]).squaredNorm();
    acc_sq += (imu.samples[k].acc - truth.acc - imu.accel_bias[k]).squaredNorm();
  }
  const double n = 3.0 * static_cast<double>(imu.samples.size());
  // Discrete std = density * sqrt(rate); 1143 draws give the std within about 5 %.
  EXPECT_NEAR(std::sqrt(gyro_sq / n), 2.4e-4 * std::sqrt(200.0), 0.15 * 2.4e-4 * std::sqrt(200.0));
  EXPECT_NEAR(std::sqrt(acc_sq / n), 1.8e-3 * std::sqrt(200.0), 0.15 * 1.8e-3 * std::sqrt(200.0));
  EXPECT_GT(imu.gyro_bias[0].norm(), 1e-4);
  EXPECT_EQ(imu.accel_bias[0].norm(), 0.0);
}

TEST(ImuSimulator, BiasRandomWalkGrowsLikeTheSquareRootOfTime) {
  const ms::SimulatedTrajectory trajectory = garageTrajectory();
  ms::ImuOptions options;
  options.rate = 100.0;
  options.noise.gyro_bias_random_walk = 1e-3;
  // Over T seconds each axis drifts with std rw * sqrt(T); average |drift|^2 over many seeds.
  const double T = 4.0;
  double sum_sq = 0.0;
  const int runs = 40;
  for (int seed = 0; seed < runs; ++seed) {
    const ms::ImuSimulation imu = ms::simulateImu(trajectory, T, options, static_cast<std::uint64_t>(seed));
    sum_sq += (imu.gyro_bias.back() - imu.gyro_bias.front()).squaredNorm();
  }
  const double expected = 3.0 * 1e-3 * 1e-3 * T;
  EXPECT_NEAR(sum_sq / runs, expected, 0.35 * expected);
}

TEST(ImuSimulator, SameSeedSameSamplesAndSampleTimesOnTheGrid) {
  const ms::SimulatedTrajectory trajectory = garageTrajectory();
  ms::ImuOptions options;
  options.noise.gyro_noise_density = 1e-3;
  const auto a = ms::simulateImu(trajectory, 2.0, options, 9);
  const auto b = ms::simulateImu(trajectory, 2.0, options, 9);
  const auto c = ms::simulateImu(trajectory, 2.0, options, 10);
  ASSERT_EQ(a.samples.size(), 401u);
  EXPECT_EQ(a.samples.back().t, 2.0);
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].gyro, b.samples[k].gyro);
    EXPECT_EQ(a.samples[k].t, static_cast<double>(k) / 200.0);
  }
  EXPECT_NE(a.samples[10].gyro, c.samples[10].gyro);
}
