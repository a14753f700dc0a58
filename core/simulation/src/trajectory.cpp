#include "mapstation/simulation/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mapstation::simulation {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// One bump channel and its first two derivatives with respect to the distance s.
struct Wobble {
  double value = 0.0, d1 = 0.0, d2 = 0.0;
};

Wobble wobble(double amplitude, const Eigen::Vector2d& wavelengths, double phase1, double phase2, double s) {
  const double k1 = 2.0 * M_PI / wavelengths.x(), k2 = 2.0 * M_PI / wavelengths.y();
  const double a = 0.5 * amplitude;
  Wobble w;
  w.value = a * (std::sin(k1 * s + phase1) + std::sin(k2 * s + phase2));
  w.d1 = a * (k1 * std::cos(k1 * s + phase1) + k2 * std::cos(k2 * s + phase2));
  w.d2 = -a * (k1 * k1 * std::sin(k1 * s + phase1) + k2 * k2 * std::sin(k2 * s + phase2));
  return w;
}

bool positiveWavelengths(const Eigen::Vector2d& w) { return w.allFinite() && w.minCoeff() > 0.0; }

}  // namespace

// Validates before the path is built, so a bad option fails with its own message.
static const PathOptions& validatedPath(const TrajectoryOptions& options) {
  if (const auto why = options.validate(); !why.empty()) throw std::invalid_argument(why);
  return options.path;
}

std::string TrajectoryOptions::validate() const {
  if (auto why = path.validate(); !why.empty()) return why;
  if (!(speed > 0.0) || speed > 20.0) return "speed must be in (0, 20] m/s";
  if (!std::isfinite(height)) return "height must be finite";
  if (!(still_time >= 0.0) || !std::isfinite(still_time)) return "still_time must not be negative";
  if (!(accel_time > 0.0) || !std::isfinite(accel_time)) return "accel_time must be positive";
  if (!positiveWavelengths(bumps.roll_wavelengths) || !positiveWavelengths(bumps.pitch_wavelengths) ||
      !positiveWavelengths(bumps.height_wavelengths)) {
    return "floor bump wavelengths must be positive";
  }
  if (!std::isfinite(bumps.roll_amplitude_deg) || !std::isfinite(bumps.pitch_amplitude_deg) ||
      !std::isfinite(bumps.height_amplitude) || std::abs(bumps.roll_amplitude_deg) > 20.0 ||
      std::abs(bumps.pitch_amplitude_deg) > 20.0) {
    return "floor bump amplitudes must be finite (and roll/pitch at most 20 deg)";
  }
  return {};
}

SimulatedTrajectory::SimulatedTrajectory(const TrajectoryOptions& options)
    : options_(options), path_(validatedPath(options)) {}

void SimulatedTrajectory::distanceProfile(double t, double& s, double& s_dot, double& s_ddot) const {
  const double v = options_.speed, ta = options_.accel_time;
  const double tau = t - options_.still_time;
  if (tau <= 0.0) {
    s = s_dot = s_ddot = 0.0;
  } else if (tau < ta) {
    // Raised-cosine speed: v(tau) = v/2 (1 - cos(pi tau / ta)); zero acceleration at both ends.
    const double w = M_PI / ta;
    s = 0.5 * v * (tau - std::sin(w * tau) / w);
    s_dot = 0.5 * v * (1.0 - std::cos(w * tau));
    s_ddot = 0.5 * v * w * std::sin(w * tau);
  } else {
    s = 0.5 * v * ta + v * (tau - ta);
    s_dot = v;
    s_ddot = 0.0;
  }
}

MotionState SimulatedTrajectory::state(double t) const {
  double s, sd, sdd;
  distanceProfile(t, s, sd, sdd);
  const PathPoint p = path_.at(s);
  const FloorBumps& b = options_.bumps;
  const Wobble roll = wobble(b.roll_amplitude_deg * kDegToRad, b.roll_wavelengths, 0.7, 2.1, s);
  const Wobble pitch = wobble(b.pitch_amplitude_deg * kDegToRad, b.pitch_wavelengths, 1.9, 0.4, s);
  const Wobble dz = wobble(b.height_amplitude, b.height_wavelengths, 0.3, 1.3, s);

  MotionState m;
  m.t = t;
  m.distance = s;
  // Position, velocity and acceleration by the chain rule through s(t):
  // dp/dt = T s', d2p/dt2 = K s'^2 + T s'' (K: curvature vector d2p/ds2).
  const Eigen::Vector3d position(p.position.x(), p.position.y(), options_.height + dz.value);
  m.velocity << p.tangent * sd, dz.d1 * sd;
  m.acceleration << p.curvature_vector * sd * sd + p.tangent * sdd, dz.d2 * sd * sd + dz.d1 * sdd;

  // Attitude R = Rz(yaw) Ry(pitch) Rx(roll); yaw follows the tangent, so yaw' = curvature * s'.
  const double phi = roll.value, theta = pitch.value, psi = p.heading;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  m.world_from_body = geometry::makePose(R, position);
  const double phi_dot = roll.d1 * sd, theta_dot = pitch.d1 * sd, psi_dot = p.curvature * sd;
  // Body rates from Z-Y-X Euler rates: R^T dR/dt = hat(omega_body).
  m.angular_velocity << phi_dot - psi_dot * std::sin(theta),
      theta_dot * std::cos(phi) + psi_dot * std::cos(theta) * std::sin(phi),
      -theta_dot * std::sin(phi) + psi_dot * std::cos(theta) * std::cos(phi);
  return m;
}

TrajectoryLimits measureLimits(const SimulatedTrajectory& trajectory, double duration, double dt) {
  TrajectoryLimits limits;
  const auto steps = static_cast<long>(std::ceil(duration / dt));
  for (long i = 0; i <= steps; ++i) {
    const double t = std::min(duration, static_cast<double>(i) * dt);
    const MotionState m = trajectory.state(t);
    double s, sd, sdd;
    trajectory.distanceProfile(t, s, sd, sdd);
    const double yaw_rate = trajectory.path().at(s).curvature * sd;
    const Eigen::Matrix3d R = m.world_from_body.linear();
    limits.max_speed = std::max(limits.max_speed, m.velocity.norm());
    limits.max_acceleration = std::max(limits.max_acceleration, m.acceleration.norm());
    limits.max_yaw_rate = std::max(limits.max_yaw_rate, std::abs(yaw_rate));
    limits.max_angular_rate = std::max(limits.max_angular_rate, m.angular_velocity.norm());
    // Roll and pitch of R = Rz Ry Rx: pitch = -asin(R20), roll = atan2(R21, R22).
    limits.max_pitch = std::max(limits.max_pitch, std::abs(std::asin(std::clamp(-R(2, 0), -1.0, 1.0))));
    limits.max_roll = std::max(limits.max_roll, std::abs(std::atan2(R(2, 1), R(2, 2))));
    limits.distance = s;
  }
  return limits;
}

}  // namespace mapstation::simulation
