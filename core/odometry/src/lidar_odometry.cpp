#include "mapstation/odometry/lidar_odometry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mapstation/odometry/adaptive_threshold.hpp"
#include "mapstation/odometry/scan_preprocessing.hpp"
#include "mapstation/odometry/scan_to_map_icp.hpp"
#include "mapstation/registration/kdtree.hpp"
#include "mapstation/registration/register_clouds.hpp"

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

common::RunSummary ScanResult::run() const {
  common::RunSummary out;
  out.status = !ok() ? common::RunStatus::Failed
               : (converged || first_scan) ? common::RunStatus::Converged
                                           : common::RunStatus::Stopped;
  out.termination = scanStatusName(status);
  out.message = message;
  out.iterations_used = iterations;
  out.seconds = milliseconds / 1000.0;
  return out;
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

namespace {
// A stand-in edge until the first scan has been seen (automatic sizing replaces the map then).
constexpr double kUnsizedVoxel = 1.0;
// Automatic mode thins the scan finer than the map: every map voxel then meets a few source
// points (thinning both to one edge lost 0.6 m ATE on the hku_mb keyframes).
constexpr double kSourceToMapVoxel = 2.0 / 3.0;
}  // namespace

struct LidarOdometry::State {
  explicit State(const LidarOdometryOptions& o, const Pose3& initial)
      : options(o),
        initial_pose(initial),
        map_voxel(o.map_voxel_size > 0.0 ? o.map_voxel_size : kUnsizedVoxel),
        voxel(o.voxel_size > 0.0 ? o.voxel_size : map_voxel),
        map(map_voxel, o.max_points_per_voxel),
        threshold(thresholdOptions(o, map_voxel)) {}

  static AdaptiveThresholdOptions thresholdOptions(const LidarOdometryOptions& o, double map_voxel) {
    AdaptiveThresholdOptions t;
    t.initial_threshold = o.initial_threshold;
    t.min_motion = o.min_motion;
    t.min_threshold = std::min(o.min_threshold, map_voxel);
    // The 27 voxels around a point hold everything within one map voxel of it: the search reach.
    t.max_threshold = map_voxel;
    t.max_range = o.max_range;
    return t;
  }

  bool automatic() const { return options.map_voxel_size == 0.0; }
  // Sizes the map for the data (automatic mode): at the first scan from its point spacing, at the
  // second again with the interval known; the map then holds the first scan only and is rebuilt.
  void size(double interval) {
    map_voxel = options.autoMapVoxelSize(spacing, interval);
    voxel = options.voxel_size > 0.0 ? options.voxel_size : kSourceToMapVoxel * map_voxel;
    map = VoxelHashMap(map_voxel, options.max_points_per_voxel);
    threshold = AdaptiveThreshold(thresholdOptions(options, map_voxel));
  }

  LidarOdometryOptions options;
  Pose3 initial_pose;
  double map_voxel, voxel;  // in use (the options' values, or chosen from the data)
  double spacing = 0.0;     // median nearest-neighbour spacing of the first scan (automatic mode)
  // Automatic mode between the first scan and the next one that gets as far as the sizing: the
  // first scan's points, to rebuild the map with the interval known.
  bool awaiting_interval = false;
  std::vector<Eigen::Vector3d> first_scan;
  VoxelHashMap map;
  AdaptiveThreshold threshold;
  geometry::Trajectory trajectory;
  // The last registered scan's map points in its own frame: the target of the scan-to-scan retry.
  std::vector<Eigen::Vector3d> previous_frame;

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
double LidarOdometry::mapVoxelSize() const { return state_->map_voxel; }
double LidarOdometry::sourceVoxelSize() const { return state_->voxel; }
const geometry::Trajectory& LidarOdometry::trajectory() const { return state_->trajectory; }
Vector6d LidarOdometry::velocity() const { return state_->velocity(); }

namespace {

constexpr double kRetryMargin = 0.8;

std::vector<std::size_t> indexRange(std::size_t n) {
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  return all;
}

std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(indices.size());
  for (std::size_t i : indices) out.push_back(points[i]);
  return out;
}

// Median distance from a point to its nearest neighbour, over an even sample of the scan.
double medianSpacing(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices) {
  if (indices.size() < 2) return 0.0;
  std::vector<Eigen::Vector3d> cloud;
  cloud.reserve(indices.size());
  for (std::size_t i : indices) cloud.push_back(points[i]);
  const registration::KdTree tree(cloud);
  constexpr std::size_t kSamples = 1000;
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / kSamples);
  std::vector<double> spacing;
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    std::uint32_t index[2];
    double squared[2];
    if (tree.knn(cloud[i], 2, index, squared) == 2) spacing.push_back(std::sqrt(squared[1]));
  }
  if (spacing.empty()) return 0.0;
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  return spacing[spacing.size() / 2];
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
  if (s.automatic() && (s.trajectory.empty() || s.awaiting_interval)) {
    if (s.trajectory.empty()) {
      s.spacing = medianSpacing(points, in_range);
      s.size(0.0);
      s.first_scan = gather(points, in_range);
      s.awaiting_interval = true;
    } else {
      // The first interval, capped like the prediction: a long first gap says nothing about speed.
      s.size(predicted_dt);
      std::vector<Eigen::Vector3d> first;
      for (std::size_t i : voxelDownsample(s.first_scan, indexRange(s.first_scan.size()), 0.5 * s.map_voxel)) {
        first.push_back(s.trajectory.front().pose * s.first_scan[i]);
      }
      s.map.insert(first);
      s.first_scan.clear();
      s.first_scan.shrink_to_fit();
      s.awaiting_interval = false;
    }
  }
  // Two thinnings (as in KISS-ICP): a coarse one for registration speed and a finer one (half a map
  // voxel, so several points land in each voxel) to feed the map.
  const std::vector<std::size_t> source_idx = voxelDownsample(points, in_range, s.voxel);
  const std::vector<std::size_t> frame_idx = voxelDownsample(points, in_range, 0.5 * s.map_voxel);
  result.source_points = source_idx.size();
  if (source_idx.size() < kMinScanPoints) {
    return failWithPrediction(ScanStatus::TooFewPoints, "only " + std::to_string(source_idx.size()) +
                                                            " voxels of " + std::to_string(s.voxel) +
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
    icp.max_point_to_point_distance = o.point_to_point_reach * s.map_voxel;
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
      if (pass == 0 && o.scan_to_scan_retry && !aligned.converged && !s.previous_frame.empty()) {
        // T_prev_this from the prediction; the map alignment then starts from where it lands.
        registration::RegistrationOptions r;
        r.method = registration::RegistrationMethod::PlaneIcp;
        r.voxel_size = 0.0;  // both clouds are thinned already
        r.icp.correspondence_distances = {2.0, 1.0, 0.5};
        r.threads = o.threads;
        const auto step = registration::registerPreprocessed(source, s.previous_frame,
                                                             geometry::relativePose(previous, pose), r);
        if (step.usable()) {
          const ScanToMapIcpResult retry = alignScanToMap(source, s.map, previous * step.T_target_source, icp);
          result.iterations += retry.iterations;
          if (retry.ok && (!aligned.ok || retry.score < kRetryMargin * aligned.score)) aligned = retry;
        }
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
  if (o.scan_to_scan_retry) s.previous_frame = frame;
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
