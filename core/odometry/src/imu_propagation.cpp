#include "mapstation/odometry/imu_propagation.hpp"

#include <algorithm>
#include <cmath>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/geometry/so3_jacobians.hpp"

namespace mapstation::odometry {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using geometry::so3RightJacobian;

ImuState boxPlus(const ImuState& x, const StateVector& dx) {
  ImuState y = x;
  y.R = x.R * geometry::rotationFromRodrigues(dx.segment<3>(kRot));
  y.p += dx.segment<3>(kPos);
  y.v += dx.segment<3>(kVel);
  y.bg += dx.segment<3>(kBiasGyro);
  y.ba += dx.segment<3>(kBiasAcc);
  y.g += dx.segment<3>(kGravity);
  return y;
}

StateVector boxMinus(const ImuState& a, const ImuState& b) {
  StateVector d;
  d.segment<3>(kRot) = geometry::rodriguesFromRotation(b.R.transpose() * a.R);
  d.segment<3>(kPos) = a.p - b.p;
  d.segment<3>(kVel) = a.v - b.v;
  d.segment<3>(kBiasGyro) = a.bg - b.bg;
  d.segment<3>(kBiasAcc) = a.ba - b.ba;
  d.segment<3>(kGravity) = a.g - b.g;
  return d;
}

// The specific force is rotated into the world with the attitude at the middle of the step,
// R_mid = R Exp(w dt / 2): with the start attitude instead, a turning body would tilt its
// acceleration by half a step's rotation, a bias of |f| |w| dt / 2 (~1 cm/s^2 at 0.5 rad/s, 200 Hz).
StateCovariance imuTransition(const ImuState& x, const Vector3d& gyro, const Vector3d& acc, double dt) {
  const Vector3d w = gyro - x.bg;
  const Vector3d a = acc - x.ba;
  const Matrix3d half = geometry::rotationFromRodrigues(0.5 * dt * w);
  const Matrix3d R_mid = x.R * half;
  const Matrix3d M = R_mid * geometry::hat(a);
  // d(world acceleration) = -M half^T dtheta + (dt/2) M Jr(w dt/2) dbg - R_mid dba + dg
  const Matrix3d acc_rot = -M * half.transpose();
  const Matrix3d acc_bg = 0.5 * dt * M * so3RightJacobian(0.5 * dt * w);
  StateCovariance F = StateCovariance::Identity();
  // dtheta+ = Exp(w dt)^T dtheta - Jr(w dt) dt dbg
  F.block<3, 3>(kRot, kRot) = geometry::rotationFromRodrigues(w * dt).transpose();
  F.block<3, 3>(kRot, kBiasGyro) = -so3RightJacobian(w * dt) * dt;
  // dp+ = dp + dt dv + dt^2/2 d(world acceleration)
  const double h = 0.5 * dt * dt;
  F.block<3, 3>(kPos, kVel) = Matrix3d::Identity() * dt;
  F.block<3, 3>(kPos, kRot) = h * acc_rot;
  F.block<3, 3>(kPos, kBiasGyro) = h * acc_bg;
  F.block<3, 3>(kPos, kBiasAcc) = -h * R_mid;
  F.block<3, 3>(kPos, kGravity) = Matrix3d::Identity() * h;
  // dv+ = dv + dt d(world acceleration)
  F.block<3, 3>(kVel, kRot) = dt * acc_rot;
  F.block<3, 3>(kVel, kBiasGyro) = dt * acc_bg;
  F.block<3, 3>(kVel, kBiasAcc) = -dt * R_mid;
  F.block<3, 3>(kVel, kGravity) = Matrix3d::Identity() * dt;
  return F;
}

ImuStepMotion imuStepMotion(const ImuState& x, const Vector3d& gyro, const Vector3d& acc, double dt) {
  ImuStepMotion m;
  m.rate = gyro - x.bg;
  m.world_acc = x.R * geometry::rotationFromRodrigues(0.5 * dt * m.rate) * (acc - x.ba) + x.g;
  return m;
}

ImuState propagateImu(const ImuState& x, const Vector3d& gyro, const Vector3d& acc, double dt,
                      StateCovariance* covariance, const ImuNoiseDensities& noise) {
  ImuState y = x;
  y.t = x.t + dt;
  if (dt <= 0.0) return y;
  const ImuStepMotion m = imuStepMotion(x, gyro, acc, dt);
  y.R = x.R * geometry::rotationFromRodrigues(m.rate * dt);
  y.p = x.p + x.v * dt + 0.5 * m.world_acc * dt * dt;
  y.v = x.v + m.world_acc * dt;
  if (covariance) {
    const StateCovariance F = imuTransition(x, gyro, acc, dt);
    StateCovariance& P = *covariance;
    P = F * P * F.transpose();
    // Discrete process noise: a density n gives a variance n^2 dt over a step of dt.
    const double q_rot = noise.gyro_noise * noise.gyro_noise * dt;
    const double q_vel = noise.accel_noise * noise.accel_noise * dt;
    const double q_bg = noise.gyro_bias_walk * noise.gyro_bias_walk * dt;
    const double q_ba = noise.accel_bias_walk * noise.accel_bias_walk * dt;
    for (int i = 0; i < 3; ++i) {
      P(kRot + i, kRot + i) += q_rot;
      P(kVel + i, kVel + i) += q_vel;
      P(kPos + i, kPos + i) += 0.25 * q_vel * dt * dt;
      P(kBiasGyro + i, kBiasGyro + i) += q_bg;
      P(kBiasAcc + i, kBiasAcc + i) += q_ba;
    }
    P = 0.5 * (P + P.transpose());
  }
  return y;
}

geometry::ImuSample interpolateImu(const geometry::ImuStream& samples, double t) {
  if (t <= samples.front().t) return samples.front();
  if (t >= samples.back().t) return samples.back();
  const auto it = std::upper_bound(samples.begin(), samples.end(), t,
                                   [](double time, const geometry::ImuSample& s) { return time < s.t; });
  const geometry::ImuSample& b = *it;
  const geometry::ImuSample& a = *(it - 1);
  const double span = b.t - a.t;
  const double s = span > 0.0 ? (t - a.t) / span : 0.0;
  geometry::ImuSample out = a;
  out.t = t;
  out.gyro = (1.0 - s) * a.gyro + s * b.gyro;
  out.acc = (1.0 - s) * a.acc + s * b.acc;
  return out;
}

std::vector<ImuState> integrateImuWindow(const ImuState& start, const geometry::ImuStream& samples, double end_time,
                                         StateCovariance* covariance, const ImuNoiseDensities& noise,
                                         std::vector<ImuStepMotion>* motion) {
  std::vector<ImuState> states{start};
  if (samples.empty() || !(end_time > start.t)) return states;
  auto first = std::upper_bound(samples.begin(), samples.end(), start.t,
                                [](double time, const geometry::ImuSample& s) { return time < s.t; });
  geometry::ImuSample previous = interpolateImu(samples, start.t);
  auto step_to = [&](const geometry::ImuSample& next) {
    const ImuState& x = states.back();
    const Vector3d gyro = 0.5 * (previous.gyro + next.gyro), acc = 0.5 * (previous.acc + next.acc);
    const double dt = next.t - x.t;
    if (motion) motion->push_back(imuStepMotion(x, gyro, acc, dt));
    states.push_back(propagateImu(x, gyro, acc, dt, covariance, noise));
    states.back().t = next.t;
    previous = next;
  };
  for (auto it = first; it != samples.end() && it->t < end_time; ++it) step_to(*it);
  step_to(interpolateImu(samples, end_time));
  return states;
}

}  // namespace mapstation::odometry
