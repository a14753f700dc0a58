#include "mapstation/odometry/lidar_odometry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mapstation/odometry/adaptive_threshold.hpp"
#include "mapstation/odometry/scan_preprocessing.hpp"
#include "mapstation/odometry/scan_to_map_icp.hpp"

namespace mapstation::odometry {

using geometry::Pose3;
using geometry::Vector6d;

const char* scanStatusName(ScanStatus status) {
  switch (status) {
    case ScanStatus::Ok: return "ok";
    case ScanStatus::InvalidInput: return "invalid input";
    case ScanStatus::TooFewPoints: return "too few points";
    case ScanStatus::TooFewCorrespondences: return "too few correspondences";
    case ScanStatus::RegistrationFailed: return "registration failed";
  }
  return "unknown";
}

std::string ScanResult::summary() const {
  char line[320];
  if (!ok()) {
    std::snprintf(line, sizeof line, "%s: %s (%zu points, %.1f ms)", scanStatusName(status), message.c_str(),
                  input_points, milliseconds);
  } else if (first_scan) {
    std::snprintf(line, sizeof line, "first scan: map started with %zu points (%.1f ms)", used_points, milliseconds);
  } else {
    const double planes = correspondences ? 100.0 * plane_correspondences / correspondences : 0.0;
    std::snprintf(line, sizeof line,
                  "ok: %zu points -> %zu registered, %zu matched (%.0f%% planes) within %.2f m, %d iterations%s, "
                  "rmse %.3f m, eigenvalue ratio %.2g%s, %.1f ms",
                  used_points, source_points, correspondences, planes, threshold, iterations,
                  converged ? "" : " (not converged)", rmse, min_eigenvalue_ratio,
                  degenerate_directions ? (", " + std::to_string(degenerate_directions) + " degenerate directions").c_str()
                                        : "",
                  milliseconds);
  }
  return line;
}

struct LidarOdometry::State {
  explicit State(const LidarOdometryOptions& o, const Pose3& initial)
      : options(o),
        initial_pose(initial),
        map(o.map_voxel_size, o.max_points_per_voxel),
        threshold(thresholdOptions(o)) {}

  static AdaptiveThresholdOptions thresholdOptions(const LidarOdometryOptions& o) {
    AdaptiveThresholdOptions t;
    t.initial_threshold = o.initial_threshold;
    t.min_motion = o.min_motion;
    t.min_threshold = o.min_threshold;
    // The 27 voxels around a point hold everything within one map voxel of it: the search reach.
    t.max_threshold = o.map_voxel_size;
    t.max_range = o.max_range;
    return t;
  }

  LidarOdometryOptions options;
  Pose3 initial_pose;
  VoxelHashMap map;
  AdaptiveThreshold threshold;
  geometry::Trajectory trajectory;

  // v = log(T_{k-2}^-1 T_{k-1}) / (t_{k-1} - t_{k-2}): the body-frame twist of the last interval.
  Vector6d velocity() const {
    if (trajectory.size() < 2) return Vector6d::Zero();
    const auto& a = trajectory[trajectory.size() - 2];
    const auto& b = trajectory.back();
    return geometry::se3Log(geometry::relativePose(a.pose, b.pose)) / (b.t - a.t);
  }
};

LidarOdometry::LidarOdometry(const LidarOdometryOptions& options, const Pose3& initial_pose) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("LidarOdometryOptions: " + problem);
  }
  if (!geometry::isValidPose(initial_pose)) throw std::invalid_argument("LidarOdometry: invalid initial pose");
  state_ = std::make_unique<State>(options, initial_pose);
}

LidarOdometry::~LidarOdometry() = default;
LidarOdometry::LidarOdometry(LidarOdometry&&) noexcept = default;
LidarOdometry& LidarOdometry::operator=(LidarOdometry&&) noexcept = default;

const LidarOdometryOptions& LidarOdometry::options() const { return state_->options; }
const VoxelHashMap& LidarOdometry::map() const { return state_->map; }
const geometry::Trajectory& LidarOdometry::trajectory() const { return state_->trajectory; }
Vector6d LidarOdometry::velocity() const { return state_->velocity(); }

namespace {

constexpr double kRetryMargin = 0.8;

std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(indices.size());
  for (std::size_t i : indices) out.push_back(points[i]);
  return out;
}

double sweepDuration(const std::vector<double>& times) {
  double first = 0.0, last = 0.0;
  finiteTimeSpan(times, first, last);
  return last - first;
}

}  // namespace

ScanResult LidarOdometry::registerScan(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& times,
                                       double scan_end_time) {
  const auto started = std::chrono::steady_clock::now();
  State& s = *state_;
  const LidarOdometryOptions& o = s.options;
  ScanResult result;
  result.time = scan_end_time;
  result.input_points = points.size();
  result.pose = s.trajectory.empty() ? s.initial_pose : s.trajectory.back().pose;
  auto finish = [&](ScanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    return result;
  };

  const double* previous_end = s.trajectory.empty() ? nullptr : &s.trajectory.back().t;
  if (const std::string problem = checkScanInput(points, times, scan_end_time, previous_end); !problem.empty()) {
    return finish(ScanStatus::InvalidInput, problem);
  }

  // Constant-velocity prediction: T_pred = T_{k-1} exp((t_k - t_{k-1}) v).
  const bool has_previous = !s.trajectory.empty();
  const Vector6d velocity = s.velocity();
  const double dt = has_previous ? scan_end_time - s.trajectory.back().t : 0.0;
  const Pose3 previous = has_previous ? s.trajectory.back().pose : s.initial_pose;
  const double predicted_dt = std::min(dt, o.max_prediction_interval);
  const Pose3 prediction = has_previous ? previous * geometry::se3Exp(predicted_dt * velocity) : s.initial_pose;
  result.pose = prediction;
  // A failed scan still advances the trajectory with the prediction (dead reckoning) once a map
  // exists, so one bad scan does not break the velocity model for the next.
  auto failWithPrediction = [&](ScanStatus status, std::string message) {
    if (has_previous) s.trajectory.push_back({scan_end_time, prediction});
    return finish(status, std::move(message) + (has_previous ? "; pose is the constant-velocity prediction" : ""));
  };

  result.dropped_points = countUnusablePoints(points, times);
  const std::vector<std::size_t> in_range = selectInRange(points, times, o.min_range, o.max_range);
  result.used_points = in_range.size();
  if (in_range.size() < kMinScanPoints) {
    return failWithPrediction(ScanStatus::TooFewPoints, std::to_string(in_range.size()) + " usable points between " +
                                                            std::to_string(o.min_range) + " and " +
                                                            std::to_string(o.max_range) + " m (need " +
                                                            std::to_string(kMinScanPoints) + ")");
  }
  // Two thinnings (as in KISS-ICP): a coarse one for registration speed and a finer one (half a map
  // voxel, so several points land in each voxel) to feed the map.
  const std::vector<std::size_t> source_idx = voxelDownsample(points, in_range, o.voxel_size);
  const std::vector<std::size_t> frame_idx = voxelDownsample(points, in_range, 0.5 * o.map_voxel_size);
  result.source_points = source_idx.size();
  if (source_idx.size() < kMinScanPoints) {
    return failWithPrediction(ScanStatus::TooFewPoints, "only " + std::to_string(source_idx.size()) +
                                                            " voxels of " + std::to_string(o.voxel_size) +
                                                            " m occupied (need " + std::to_string(kMinScanPoints) + ")");
  }

  const bool deskew = o.deskew && !times.empty() && has_previous;
  const double sweep = deskew ? sweepDuration(times) : 0.0;
  Vector6d used_velocity = velocity;
  auto prepared = [&](const std::vector<std::size_t>& idx) {
    return deskew ? deskewPoints(points, times, used_velocity, &idx) : gather(points, idx);
  };

  Pose3 pose = prediction;
  if (s.map.empty()) {
    result.first_scan = true;
  } else {
    ScanToMapIcpOptions icp;
    icp.max_correspondence_distance = s.threshold.correspondenceDistance();
    icp.kernel_scale = s.threshold.kernelScale();
    icp.max_iterations = o.icp_max_iterations;
    icp.convergence = o.icp_convergence;
    icp.plane_neighbours = o.plane_neighbours;
    icp.planarity_ratio = o.planarity_ratio;
    icp.max_point_to_point_distance = o.point_to_point_reach * o.map_voxel_size;
    icp.min_correspondences = kMinScanPoints;
    icp.degeneracy_ratio = o.degeneracy_ratio;
    icp.threads = o.threads;
    result.threshold = icp.max_correspondence_distance;

    ScanToMapIcpResult aligned;
    for (int pass = 0;; ++pass) {
      const std::vector<Eigen::Vector3d> source = prepared(source_idx);
      aligned = alignScanToMap(source, s.map, pose, icp);
      // Erratic motion (a swinging hand-held sensor, sparse keyframes) can make the constant-
      // velocity guess worse than none: when it does not converge, try from the previous pose as
      // well and keep the run that explains the scan better.
      if (pass == 0 && o.retry_from_previous_pose && !aligned.converged && velocity.norm() > 0.0) {
        const ScanToMapIcpResult retry = alignScanToMap(source, s.map, previous, icp);
        result.iterations += retry.iterations;
        // The motion model is the prior: another solution must explain the scan clearly better
        // (in a corridor the walls fit any shift along it equally well).
        if (retry.ok && (!aligned.ok || retry.score < kRetryMargin * aligned.score)) aligned = retry;
      }
      result.iterations += aligned.iterations;
      if (!aligned.ok) {
        result.correspondences = aligned.correspondences;
        const bool starved = aligned.correspondences < icp.min_correspondences;
        return failWithPrediction(starved ? ScanStatus::TooFewCorrespondences : ScanStatus::RegistrationFailed,
                                  aligned.message);
      }
      pose = aligned.pose;
      if (!deskew || pass >= o.deskew_refinements) break;
      // The registered pose gives a better velocity for this sweep than the previous interval did;
      // deskew again and realign unless the correction would move points by less than a millimetre.
      const Vector6d refined = geometry::se3Log(geometry::relativePose(previous, pose)) / dt;
      const Vector6d change = (refined - used_velocity) * sweep;
      used_velocity = refined;
      if (change.head<3>().norm() + change.tail<3>().norm() * o.max_range < 1e-3) break;
    }
    s.threshold.update(geometry::relativePose(prediction, pose), geometry::relativePose(previous, pose));

    result.correspondences = aligned.correspondences;
    result.plane_correspondences = aligned.plane_correspondences;
    result.converged = aligned.converged;
    result.fitness = aligned.fitness;
    result.rmse = aligned.rmse;
    result.degenerate_directions = aligned.degenerate_directions;
    result.min_eigenvalue_ratio = aligned.min_eigenvalue_ratio;
    result.hessian = aligned.hessian;
    result.information = aligned.information;
  }

  // Map update with the final pose, then forget what lies beyond the map radius.
  std::vector<Eigen::Vector3d> frame = prepared(frame_idx);
  for (Eigen::Vector3d& p : frame) p = pose * p;
  s.map.insert(frame);
  s.map.removeFarFrom(pose.translation(), o.map_radius);
  s.trajectory.push_back({scan_end_time, pose});

  result.pose = pose;
  result.deskewed = deskew;
  if (o.return_deskewed_points) result.deskewed_points = deskew ? deskewPoints(points, times, used_velocity) : points;
  return finish(ScanStatus::Ok, result.first_scan ? "first scan: map started" : "registered");
}

}  // namespace mapstation::odometry
