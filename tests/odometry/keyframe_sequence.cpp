#include "keyframe_sequence.hpp"
#include "cpu_time.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/session/initial_poses.hpp"

namespace mapstation::test {
namespace {

double angleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

}  // namespace

KeyframeSequence loadKeyframeSequence(const std::filesystem::path& folder, const std::string& reference_file) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder / "Scans")) {
    if (entry.path().extension() == ".pcd") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  KeyframeSequence data;
  data.times = session::readScanTimestamps(folder / "times.txt", files.size());
  const geometry::Trajectory poses = io::readTrajectory(folder / reference_file, io::TrajectoryFormat::Kitti);
  if (poses.size() != files.size()) {
    io::fail(folder / reference_file, std::to_string(poses.size()) + " poses for " + std::to_string(files.size()) + " scans");
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    data.scans.push_back(io::readPointCloud(files[i]));
    data.reference.push_back({data.times[i], poses[i].pose});
  }
  return data;
}

void scoreKeyframeRun(const KeyframeSequence& data, KeyframeRun& run) {
  const auto fit = evaluation::alignTrajectory(data.reference, run.estimate, evaluation::AlignmentMode::SE3);
  const auto error = evaluation::absoluteError(data.reference, fit.apply(run.estimate));
  run.ate_se3_rmse_m = error.translation_m.rmse;
  run.ate_se3_max_m = error.translation_m.max;
  run.rotation_rmse_deg = error.rotation_deg.rmse;
  run.bad_steps = 0;
  for (std::size_t i = 1; i < run.estimate.size(); ++i) {
    const geometry::Pose3 truth = geometry::relativePose(data.reference[i - 1].pose, data.reference[i].pose);
    const geometry::Pose3 est = geometry::relativePose(run.estimate[i - 1].pose, run.estimate[i].pose);
    const geometry::Pose3 diff = geometry::relativePose(truth, est);
    if (diff.translation().norm() > 0.2 || angleDeg(diff.linear()) > 3.0) ++run.bad_steps;
  }
}

KeyframeRun runOdometryOnKeyframes(const KeyframeSequence& data, const odometry::LidarOdometryOptions& options) {
  KeyframeRun run;
  odometry::LidarOdometryOptions run_options = options;
  run_options.return_deskewed_points = false;
  odometry::LidarOdometry odometry(run_options);
  for (std::size_t i = 0; i < data.scans.size(); ++i) {
    const double cpu_before = processCpuMilliseconds();
    const auto result = odometry.registerScan(data.scans[i].points, data.scans[i].time, data.times[i]);
    run.cpu_milliseconds.push_back(processCpuMilliseconds() - cpu_before);
    run.milliseconds.push_back(result.milliseconds);
    run.failures += result.ok() ? 0 : 1;
    run.degenerate += result.degenerate_directions > 0 ? 1 : 0;
    run.estimate.push_back({data.times[i], result.pose});
    run.summaries.push_back(result.summary());
  }
  run.map_voxel = odometry.mapVoxelSize();
  run.source_voxel = odometry.sourceVoxelSize();
  scoreKeyframeRun(data, run);
  return run;
}

KeyframeRun runScanToScanIcp(const KeyframeSequence& data, double voxel) {
  KeyframeRun run;
  registration::RegistrationOptions o;
  o.method = registration::RegistrationMethod::PlaneIcp;
  o.voxel_size = voxel;
  geometry::Pose3 pose = geometry::Pose3::Identity(), last_step = geometry::Pose3::Identity();
  for (std::size_t i = 0; i < data.scans.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_before = processCpuMilliseconds();
    if (i > 0) {
      // Constant velocity per keyframe: the last step again.
      const geometry::Pose3 guess = last_step;
      const auto r = registration::registerClouds(data.scans[i].points, data.scans[i - 1].points, guess, o);
      last_step = r.usable() ? r.T_target_source : guess;
      run.failures += r.usable() ? 0 : 1;
      pose = pose * last_step;
    }
    run.cpu_milliseconds.push_back(processCpuMilliseconds() - cpu_before);
    run.milliseconds.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    run.estimate.push_back({data.times[i], pose});
  }
  scoreKeyframeRun(data, run);
  return run;
}

}  // namespace mapstation::test
