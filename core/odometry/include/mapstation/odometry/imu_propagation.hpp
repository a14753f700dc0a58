#pragma once
// The inertial state of the LiDAR-inertial odometry and its propagation with IMU samples, as in
// FAST-LIO (Xu et al., "FAST-LIO2", T-RO 2022, Sections IV-B/C). The state lives on
// SO(3) x R^15: x = (R, p, v, b_g, b_a, g), the IMU (body) pose in the world, its velocity in the
// world, the gyro and accelerometer biases and the gravity vector in the world. The error state
// is 18-dimensional, in this order, with the rotation perturbed on the right (R = R_hat Exp(dtheta)).
//
// Continuous model (w_m, a_m the measured rate and specific force; n_* white noise):
//   dR/dt = R [w_m - b_g - n_g]x     dp/dt = v     dv/dt = R (a_m - b_a - n_a) + g
//   db_g/dt = n_bg    db_a/dt = n_ba    dg/dt = 0
#include <Eigen/Core>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::odometry {

constexpr int kStateDim = 18;
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateCovariance = Eigen::Matrix<double, kStateDim, kStateDim>;
// Offsets of the blocks in the error state.
enum StateBlock : int { kRot = 0, kPos = 3, kVel = 6, kBiasGyro = 9, kBiasAcc = 12, kGravity = 15 };

struct ImuState {
  double t = 0.0;  // seconds
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world_from_imu rotation
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      // IMU position in the world
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      // velocity in the world
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();     // gyro bias (rad/s)
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();     // accelerometer bias (m/s^2)
  Eigen::Vector3d g = Eigen::Vector3d(0.0, 0.0, -geometry::kStandardGravity);  // gravity (world)

  geometry::Pose3 pose() const { return geometry::makePose(R, p); }  // T_world_imu
};

// x [+] dx and a [-] b (b [+] (a [-] b) == a): R Exp(dtheta), the rest added.
ImuState boxPlus(const ImuState& x, const StateVector& dx);
StateVector boxMinus(const ImuState& a, const ImuState& b);

// Continuous noise densities as on an IMU data sheet (Kalibr's names). Filters usually inflate
// them to absorb unmodelled effects (vibration, timing, scale errors).
struct ImuNoiseDensities {
  double gyro_noise = 1e-2;        // rad/s/sqrt(Hz)
  double accel_noise = 1e-1;       // m/s^2/sqrt(Hz)
  double gyro_bias_walk = 1e-4;    // rad/s^2/sqrt(Hz)
  double accel_bias_walk = 1e-3;   // m/s^3/sqrt(Hz)
};

// What one propagation step holds constant: the bias-corrected rate w = gyro - b_g and the world
// acceleration R Exp(w dt / 2) (acc - b_a) + g (the specific force turned with the attitude at the
// middle of the step, see imuTransition). Poses inside the step follow from them.
struct ImuStepMotion {
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();       // rad/s, body frame
  Eigen::Vector3d world_acc = Eigen::Vector3d::Zero();  // m/s^2, world frame, gravity included
};
ImuStepMotion imuStepMotion(const ImuState& x, const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc, double dt);

// One propagation step of length dt >= 0 with the measurements held constant over it (the caller
// passes the mean of the samples at both ends, FAST-LIO's midpoint choice). With `covariance`
// non-null it is propagated as well: P <- F P F^T + Q, F the error-state transition (first order).
ImuState propagateImu(const ImuState& x, const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc, double dt,
                      StateCovariance* covariance = nullptr, const ImuNoiseDensities& noise = {});

// The error-state transition F of one step (exposed for the numeric Jacobian test).
StateCovariance imuTransition(const ImuState& x, const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc, double dt);

// The measurement at time t, linearly interpolated between the two samples around it (clamped to
// the first / last sample outside the stream). `samples` sorted by time, non-empty.
geometry::ImuSample interpolateImu(const geometry::ImuStream& samples, double t);

// Dead reckoning over a window: starting at `start`, integrates to `end_time` through every
// sample time in between; returns the state at the start, at each sample time inside the window
// and at end_time (times strictly increasing). The filter's forward propagation: with `covariance`
// non-null it is propagated over every step (see propagateImu), and with `motion` non-null it
// receives each step's ImuStepMotion (one fewer than the states).
std::vector<ImuState> integrateImuWindow(const ImuState& start, const geometry::ImuStream& samples, double end_time,
                                         StateCovariance* covariance = nullptr, const ImuNoiseDensities& noise = {},
                                         std::vector<ImuStepMotion>* motion = nullptr);

}  // namespace mapstation::odometry
