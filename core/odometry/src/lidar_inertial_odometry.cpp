#include "mapstation/odometry/lidar_inertial_odometry.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/odometry/icp_residuals.hpp"
#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/odometry/scan_preprocessing.hpp"
#include "mapstation/odometry/scan_to_map_icp.hpp"

namespace mapstation::odometry {

using geometry::Matrix6d;
using geometry::Pose3;
using geometry::Vector6d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// One IMU propagation knot: the state at t and the bias-corrected rate and world acceleration held
// over the segment that starts there (the last knot repeats the previous segment's, so poses can be
// extrapolated a little past either end).
struct Knot {
  ImuState x;
  Vector3d w = Vector3d::Zero();
  Vector3d a_world = Vector3d::Zero();
};

// T_world_imu at time t from the knot list (sorted by time, non-empty).
Pose3 poseAt(const std::vector<Knot>& knots, double t) {
  auto it = std::upper_bound(knots.begin(), knots.end(), t, [](double time, const Knot& k) { return time < k.x.t; });
  const Knot& k = it == knots.begin() ? *it : *(it - 1);
  const double tau = t - k.x.t;
  return geometry::makePose(k.x.R * geometry::rotationFromRodrigues(k.w * tau),
                            k.x.p + k.x.v * tau + 0.5 * k.a_world * tau * tau);
}

// A source point's plane, kept between iterations while the point does not move much.
struct PlaneMatch {
  bool searched = false;
  bool valid = false;
  Vector3d searched_at = Vector3d::Zero();
  LocalPlane plane;
};

}  // namespace

struct LidarInertialOdometry::State {
  State(const LioOptions& o, const Pose3& initial)
      : options(o),
        initial_pose(initial),
        imu_from_lidar(o.imu_from_lidar),
        lidar_from_imu(o.imu_from_lidar.inverse()),
        map(o.map_voxel_size, o.max_points_per_voxel) {}

  LioOptions options;
  Pose3 initial_pose;
  Pose3 imu_from_lidar, lidar_from_imu;
  VoxelHashMap map;
  geometry::ImuStream imu;  // buffered samples, pruned behind the last scan end
  bool initialized = false;
  ImuInitialization initialization;
  ImuState x;
  StateCovariance P = StateCovariance::Identity();
  geometry::Trajectory trajectory, imu_trajectory;

  Pose3 lidarPose(const ImuState& s) const { return s.pose() * imu_from_lidar; }

  // Forward propagation from the current state to `end_time` through the buffered samples
  // (integrateImuWindow, which also carries the covariance); the knots keep each step's motion.
  std::vector<Knot> propagate(double end_time, StateCovariance& P_out, int& samples_used, double& longest_gap,
                              bool& missing_end) const {
    P_out = P;
    samples_used = 0;
    longest_gap = 0.0;
    missing_end = imu.empty() || imu.back().t < end_time;
    std::vector<ImuStepMotion> motion;
    const std::vector<ImuState> states = imu.empty() ? std::vector<ImuState>{x}
                                                     : integrateImuWindow(x, imu, end_time, &P_out,
                                                                          options.imu_noise, &motion);
    std::vector<Knot> knots;
    if (states.size() < 2) {
      // No measurement at all (or the state is already past end_time): the state is held (and flagged).
      if (imu.empty()) longest_gap = end_time - x.t;
      knots.push_back({x, Vector3d::Zero(), Vector3d::Zero()});
      knots.push_back({x, Vector3d::Zero(), Vector3d::Zero()});
      knots.back().x.t = end_time;
      return knots;
    }
    knots.reserve(states.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
      // Knot i holds the motion of the step that starts there; the last repeats the last step's.
      const ImuStepMotion& m = motion[std::min(i, motion.size() - 1)];
      knots.push_back({states[i], m.rate, m.world_acc});
    }
    // The states between the first and the last are at the sample times inside the window. The
    // end is interpolated from the samples around it, or held from the last one when the IMU stops
    // before the scan ends (then flagged as missing_end).
    samples_used = static_cast<int>(states.size()) - 2;
    double last_sample_time = x.t;
    for (std::size_t i = 1; i + 1 < states.size(); ++i) {
      longest_gap = std::max(longest_gap, states[i].t - last_sample_time);
      last_sample_time = states[i].t;
    }
    longest_gap = std::max(longest_gap, end_time - last_sample_time);
    return knots;
  }

  // Samples older than a second before the scan that ended at `scan_end_time` are no longer
  // needed; erased in batches of more than 1000, after every scan, registered or failed, so a
  // long stretch of failing scans keeps the buffer bounded too.
  void pruneImu(double scan_end_time) {
    const auto keep = std::lower_bound(imu.begin(), imu.end(), scan_end_time - 1.0,
                                       [](const geometry::ImuSample& a, double t) { return a.t < t; });
    if (keep - imu.begin() > 1000) imu.erase(imu.begin(), keep);
  }
};

LidarInertialOdometry::LidarInertialOdometry(const LioOptions& options, const Pose3& initial_pose) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("LioOptions: " + problem);
  }
  if (!geometry::isValidPose(initial_pose)) throw std::invalid_argument("LidarInertialOdometry: invalid initial pose");
  state_ = std::make_unique<State>(options, initial_pose);
}

LidarInertialOdometry::~LidarInertialOdometry() = default;
LidarInertialOdometry::LidarInertialOdometry(LidarInertialOdometry&&) noexcept = default;
LidarInertialOdometry& LidarInertialOdometry::operator=(LidarInertialOdometry&&) noexcept = default;

const LioOptions& LidarInertialOdometry::options() const { return state_->options; }
const VoxelHashMap& LidarInertialOdometry::map() const { return state_->map; }
bool LidarInertialOdometry::initialized() const { return state_->initialized; }
const ImuInitialization& LidarInertialOdometry::initialization() const { return state_->initialization; }
const ImuState& LidarInertialOdometry::state() const { return state_->x; }
const StateCovariance& LidarInertialOdometry::covariance() const { return state_->P; }
const geometry::Trajectory& LidarInertialOdometry::trajectory() const { return state_->trajectory; }
const geometry::Trajectory& LidarInertialOdometry::imuRateTrajectory() const { return state_->imu_trajectory; }
std::size_t LidarInertialOdometry::bufferedImuSamples() const { return state_->imu.size(); }

void LidarInertialOdometry::addImu(const geometry::ImuSample& sample) {
  State& s = *state_;
  char text[200];
  if (!std::isfinite(sample.t) || !sample.gyro.allFinite() || !sample.acc.allFinite()) {
    std::snprintf(text, sizeof text, "IMU sample at t = %.9f has a non-finite time or value", sample.t);
    throw std::invalid_argument(text);
  }
  if (!s.imu.empty() && !(sample.t > s.imu.back().t)) {
    std::snprintf(text, sizeof text, "IMU time goes backwards or repeats: %.9f s after %.9f s", sample.t,
                  s.imu.back().t);
    throw std::invalid_argument(text);
  }
  s.imu.push_back(sample);
}

void LidarInertialOdometry::addImu(const geometry::ImuStream& samples) {
  for (const auto& sample : samples) addImu(sample);
}

LioScanResult LidarInertialOdometry::registerScan(const std::vector<Vector3d>& points, const std::vector<double>& times,
                                                  double scan_end_time) {
  const auto started = std::chrono::steady_clock::now();
  State& s = *state_;
  const LioOptions& o = s.options;
  LioScanResult result;
  result.time = scan_end_time;
  result.input_points = points.size();
  result.pose = s.trajectory.empty() ? s.initial_pose : s.trajectory.back().pose;
  result.state = s.x;
  auto finish = [&](ScanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    return result;
  };
  auto warn = [&](const std::string& text) { result.warning += (result.warning.empty() ? "" : "; ") + text; };

  const double* previous_end = s.trajectory.empty() ? nullptr : &s.trajectory.back().t;
  if (const std::string problem = checkScanInput(points, times, scan_end_time, previous_end); !problem.empty()) {
    return finish(ScanStatus::InvalidInput, problem);
  }

  result.dropped_points = countUnusablePoints(points, times);
  const std::vector<std::size_t> in_range = selectInRange(points, times, o.min_range, o.max_range);
  result.used_points = in_range.size();

  // --- First scan: initialize from the static IMU segment and start the map. -------------------
  if (!s.initialized) {
    s.initialization = initializeFromImu(s.imu, o.init);
    if (!s.initialization.ok) {
      return finish(ScanStatus::InvalidInput, "cannot initialize the inertial filter: " + s.initialization.message);
    }
    if (in_range.size() < kMinScanPoints) {
      return finish(ScanStatus::TooFewPoints, std::to_string(in_range.size()) + " usable points (need " +
                                                  std::to_string(kMinScanPoints) + ") to start the map");
    }
    const ImuInitialization& init = s.initialization;
    const Pose3 world_imu = s.initial_pose * s.lidar_from_imu;
    s.x = ImuState{};
    s.x.t = scan_end_time;
    s.x.R = world_imu.linear();
    s.x.p = world_imu.translation();
    s.x.bg = init.gyro_bias;
    s.x.g = s.x.R * init.gravity_imu;
    // The world frame is fixed by the initial pose: its rotation and position are certain. Static,
    // gravity and the gyro bias are known to the averaging noise; moving, they are rough guesses.
    const bool still = init.is_static;
    s.P.setZero();
    s.P.block<3, 3>(kRot, kRot).diagonal().setConstant(1e-8);
    s.P.block<3, 3>(kPos, kPos).diagonal().setConstant(1e-8);
    s.P.block<3, 3>(kVel, kVel).diagonal().setConstant(still ? 1e-4 : 1.0);
    s.P.block<3, 3>(kBiasGyro, kBiasGyro).diagonal().setConstant(still ? 1e-6 : 1e-4);
    s.P.block<3, 3>(kBiasAcc, kBiasAcc).diagonal().setConstant(1e-2);
    s.P.block<3, 3>(kGravity, kGravity).diagonal().setConstant(still ? 1e-4 : 1e-1);
    if (!still) warn(init.message);
    s.initialized = true;

    const std::vector<std::size_t> frame_idx = geometry::voxelFirstPoints(points, in_range, 0.5 * o.map_voxel_size);
    std::vector<Vector3d> frame;
    frame.reserve(frame_idx.size());
    for (std::size_t i : frame_idx) frame.push_back(s.initial_pose * points[i]);
    s.map.insert(frame);
    s.trajectory.push_back({scan_end_time, s.initial_pose});
    s.imu_trajectory.push_back({scan_end_time, s.initial_pose});
    result.first_scan = true;
    result.pose = s.initial_pose;
    result.state = s.x;
    // Standing still (the usual start) the sweep has no motion to remove; moving, the first map is
    // built from distorted points and the warning says so.
    if (o.return_deskewed_points) result.deskewed_points = points;
    return finish(ScanStatus::Ok, "first scan: inertial filter initialized, map started");
  }

  // --- Forward propagation to the scan end. ----------------------------------------------------
  StateCovariance P_prior;
  bool missing_end = false;
  const std::vector<Knot> knots = s.propagate(scan_end_time, P_prior, result.imu_samples, result.longest_imu_gap,
                                              missing_end);
  const ImuState prior = knots.back().x;
  result.imu_gap = missing_end || result.longest_imu_gap > o.max_imu_gap;
  if (result.imu_gap) {
    char text[200];
    std::snprintf(text, sizeof text, "IMU gap of %.3f s%s (allowed %.3f s): the last measurement was held over it",
                  result.longest_imu_gap, missing_end ? " up to the scan end" : "", o.max_imu_gap);
    warn(text);
  }
  result.pose = s.lidarPose(prior);
  result.state = prior;
  // A failed scan keeps the IMU prediction (dead reckoning), so later scans can register.
  auto failWithPrediction = [&](ScanStatus status, std::string message) {
    s.x = prior;
    s.P = P_prior;
    s.trajectory.push_back({scan_end_time, result.pose});
    for (std::size_t k = 1; k < knots.size(); ++k) s.imu_trajectory.push_back({knots[k].x.t, s.lidarPose(knots[k].x)});
    s.pruneImu(scan_end_time);
    return finish(status, std::move(message) + "; pose is the IMU prediction");
  };
  if (in_range.size() < kMinScanPoints) {
    return failWithPrediction(ScanStatus::TooFewPoints, std::to_string(in_range.size()) + " usable points (need " +
                                                            std::to_string(kMinScanPoints) + ")");
  }

  // --- Backward propagation: every point moved to the LiDAR frame at the scan end. -------------
  const bool deskew = o.deskew && !times.empty();
  if (!times.empty() && !o.deskew) warn("undistortion is off");
  if (times.empty()) warn("the scan has no per-point times: not undistorted");
  double earliest = 0.0, latest = 0.0;
  if (deskew) finiteTimeSpan(times, earliest, latest);
  const Pose3 end_from_world = (knots.back().x.pose() * s.imu_from_lidar).inverse();
  std::optional<ScanDeskewer> deskewer;
  if (deskew) {
    deskewer.emplace(times, [&](double offset) {
      const double t = scan_end_time - (latest - offset);
      return end_from_world * poseAt(knots, t) * s.imu_from_lidar;
    });
  }
  auto prepared = [&](const std::vector<std::size_t>& idx) {
    std::vector<Vector3d> out;
    out.reserve(idx.size());
    for (std::size_t i : idx) out.push_back(deskewer ? (*deskewer)(points[i], i) : points[i]);
    return out;
  };
  const std::vector<std::size_t> source_idx = geometry::voxelFirstPoints(points, in_range, o.voxel_size);
  result.source_points = source_idx.size();
  const std::vector<Vector3d> source_lidar = prepared(source_idx);
  std::vector<Vector3d> source_imu(source_lidar.size());
  for (std::size_t i = 0; i < source_lidar.size(); ++i) source_imu[i] = s.imu_from_lidar * source_lidar[i];

  // --- Iterated error-state Kalman update (FAST-LIO2 eq. 18-20 in information form). -----------
  // Each iteration is a Gauss-Newton step on ||x [-] x_prior||^2_{P^-1} + sum w_i r_i^2 / sigma^2:
  //   (P^-1 + H^T W H) dx = -(P^-1 (x_j [-] x_prior) + H^T W r),  x_{j+1} = x_j [+] dx,
  // and the posterior covariance is (P^-1 + H^T W H)^-1 at the last linearization.
  const StateCovariance P_inv = P_prior.ldlt().solve(StateCovariance::Identity());
  const int k = std::clamp(o.plane_neighbours, 3, VoxelHashMap::kMaxNeighbours);
  const double gate_squared = o.max_correspondence_distance * o.max_correspondence_distance;
  const double support = std::max(o.max_correspondence_distance, s.map.voxelSize());
  const double reassociate_squared = o.reassociation_distance * o.reassociation_distance;
  const double inv_sigma2 = 1.0 / (o.point_sigma * o.point_sigma);
  std::vector<PlaneMatch> matches(source_imu.size());
  ImuState xj = prior;
  StateCovariance A = P_inv;
  std::size_t matched = 0;
  bool converged = false;
  int iterations = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++iterations;
    Matrix6d HtWH = Matrix6d::Zero();
    Vector6d HtWr = Vector6d::Zero();
    matched = 0;
    for (std::size_t i = 0; i < source_imu.size(); ++i) {
      const Vector3d q = xj.R * source_imu[i] + xj.p;
      PlaneMatch& m = matches[i];
      if (!m.searched || (q - m.searched_at).squaredNorm() > reassociate_squared) {
        m.searched = true;
        m.searched_at = q;
        m.valid = false;
        const MapNeighbourhood n = lookupNeighbourhood(s.map, q, k, support, o.planarity_ratio);
        if (n.found >= 3 && n.nearest_squared <= gate_squared && n.shape.shape == NeighbourhoodShape::Plane) {
          m.valid = true;
          m.plane = n.shape.plane;
        }
      }
      if (!m.valid) continue;
      const double r = m.plane.normal.dot(q - m.plane.centroid);
      if (std::abs(r) > o.max_correspondence_distance) continue;
      // dr/dtheta = -n^T R [p]x = (p x R^T n)^T, dr/dp = n^T.
      Vector6d J;
      J.head<3>() = source_imu[i].cross(xj.R.transpose() * m.plane.normal);
      J.tail<3>() = m.plane.normal;
      const double w = geometry::robustWeight(geometry::RobustKernelType::GemanMcClure, o.kernel_scale, r * r) * inv_sigma2;
      HtWH.noalias() += w * J * J.transpose();
      HtWr.noalias() += (w * r) * J;
      ++matched;
    }
    if (matched < kMinScanPoints) {
      result.correspondences = matched;
      return failWithPrediction(ScanStatus::TooFewCorrespondences,
                                "only " + std::to_string(matched) + " points found a map plane within " +
                                    std::to_string(o.max_correspondence_distance) + " m");
    }
    const StateVector offset = boxMinus(xj, prior);
    A = P_inv;
    A.topLeftCorner<6, 6>() += HtWH;
    StateVector b = P_inv * offset;
    b.head<6>() += HtWr;
    const Eigen::LDLT<StateCovariance> ldlt(A);
    const StateVector dx = -ldlt.solve(b);
    if (ldlt.info() != Eigen::Success || !dx.allFinite()) {
      return failWithPrediction(ScanStatus::RegistrationFailed, "singular or non-finite Kalman update");
    }
    xj = boxPlus(xj, dx);
    if (dx.head<6>().norm() < o.convergence) {
      converged = true;
      break;
    }
  }
  const StateCovariance P_post = A.ldlt().solve(StateCovariance::Identity());

  // --- Reported figures and the edge information, over the right perturbation of T_world_lidar.
  const Pose3 pose = s.lidarPose(xj);
  Matrix6d hessian = Matrix6d::Zero();
  double weighted_squares = 0.0, weights = 0.0, squares = 0.0;
  std::size_t final_matched = 0;
  for (std::size_t i = 0; i < source_lidar.size(); ++i) {
    const PlaneMatch& m = matches[i];
    if (!m.valid) continue;
    RowJacobian J;
    const double r = pointToPlaneResidual(pose, source_lidar[i], m.plane, &J);
    if (std::abs(r) > o.max_correspondence_distance) continue;
    const double w = geometry::robustWeight(geometry::RobustKernelType::GemanMcClure, o.kernel_scale, r * r);
    hessian.noalias() += w * J.transpose() * J;
    weighted_squares += w * r * r;
    weights += w;
    squares += r * r;
    ++final_matched;
  }
  constexpr double kMinVariance = 1e-6;  // (1 mm)^2, as in the ICP
  const double variance = std::max(weights > 0.0 ? weighted_squares / weights : 0.0, kMinVariance);
  result.correspondences = final_matched;
  result.plane_correspondences = final_matched;
  result.iterations = iterations;
  result.converged = converged;
  result.fitness = source_lidar.empty() ? 0.0 : static_cast<double>(final_matched) / source_lidar.size();
  result.rmse = final_matched ? std::sqrt(squares / final_matched) : 0.0;
  result.threshold = o.max_correspondence_distance;
  result.hessian = hessian;
  result.information = hessian / variance;

  // --- Map update with the undistorted, thinned points at the updated pose. --------------------
  const std::vector<std::size_t> frame_idx = geometry::voxelFirstPoints(points, in_range, 0.5 * o.map_voxel_size);
  std::vector<Vector3d> frame = prepared(frame_idx);
  for (Vector3d& p : frame) p = pose * p;
  s.map.insert(frame);
  s.map.removeFarFrom(pose.translation(), o.map_radius);

  // --- IMU-rate trajectory: the propagated poses with the update's correction spread over the
  // interval (none at its start, the previous scan's posterior; all of it at the end). ---------
  const Pose3 correction = xj.pose() * prior.pose().inverse();  // world-side
  const Vector6d correction_log = geometry::se3Log(correction);
  const double t0 = knots.front().x.t, span = scan_end_time - t0;
  for (std::size_t j = 1; j < knots.size(); ++j) {
    const double f = span > 0.0 ? (knots[j].x.t - t0) / span : 1.0;
    const Pose3 corrected = geometry::se3Exp(f * correction_log) * knots[j].x.pose();
    s.imu_trajectory.push_back({knots[j].x.t, j + 1 == knots.size() ? pose : corrected * s.imu_from_lidar});
  }
  s.x = xj;
  s.x.t = scan_end_time;
  s.P = 0.5 * (P_post + P_post.transpose());
  s.trajectory.push_back({scan_end_time, pose});
  s.pruneImu(scan_end_time);

  result.pose = pose;
  result.state = s.x;
  result.deskewed = deskew;
  if (o.return_deskewed_points) {
    if (deskewer) {
      result.deskewed_points.reserve(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) result.deskewed_points.push_back((*deskewer)(points[i], i));
    } else {
      result.deskewed_points = points;
    }
  }
  return finish(ScanStatus::Ok, converged ? "registered" : "registered (update not converged)");
}

}  // namespace mapstation::odometry
