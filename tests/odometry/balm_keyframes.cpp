#include "balm_keyframes.hpp"
#include "cpu_time.hpp"


#include <algorithm>
#include <regex>

#include "mapstation/evaluation/absolute_error.hpp"
#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"

namespace mapstation::test {

BalmKeyframes loadBalmKeyframes(const std::filesystem::path& folder) {
  const geometry::Trajectory all = io::readBalmPoses(folder / "alidarPose.csv");
  BalmKeyframes data;
  const std::regex name(R"(full(\d+)\.pcd)");
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    std::smatch match;
    const std::string file = entry.path().filename().string();
    if (std::regex_match(file, match, name)) data.indices.push_back(std::stoi(match[1]));
  }
  std::sort(data.indices.begin(), data.indices.end());
  for (int k : data.indices) {
    const auto file = folder / ("full" + std::to_string(k) + ".pcd");
    if (k < 0 || static_cast<std::size_t>(k) >= all.size()) {
      io::fail(folder / "alidarPose.csv", "no pose " + std::to_string(k) + " for " + file.filename().string());
    }
    data.scans.push_back(io::readPointCloud(file));
    data.reference.push_back(all[static_cast<std::size_t>(k)]);
  }
  return data;
}

BalmRun runOdometryOnBalm(const BalmKeyframes& data, const odometry::LidarOdometryOptions& options) {
  BalmRun run;
  if (data.scans.empty()) return run;
  // As in the pipeline step: the deskewed copies are not needed (and these scans have no times).
  odometry::LidarOdometryOptions run_options = options;
  run_options.return_deskewed_points = false;
  odometry::LidarOdometry odometry(run_options, data.reference.front().pose);
  std::size_t source_points = 0;
  for (std::size_t i = 0; i < data.scans.size(); ++i) {
    const double cpu_before = processCpuMilliseconds();
    const auto result = odometry.registerScan(data.scans[i].points, data.scans[i].time, data.reference[i].t);
    run.cpu_milliseconds.push_back(processCpuMilliseconds() - cpu_before);
    run.failures += result.ok() ? 0 : 1;
    run.milliseconds.push_back(result.milliseconds);
    source_points += result.source_points;
    run.estimate.push_back({data.reference[i].t, result.pose});
  }
  run.mean_source_points = source_points / data.scans.size();
  const auto as_is = evaluation::absoluteError(data.reference, run.estimate);
  run.ate_rmse_m = as_is.translation_m.rmse;
  run.ate_max_m = as_is.translation_m.max;
  run.rotation_rmse_deg = as_is.rotation_deg.rmse;
  const auto fit = evaluation::alignTrajectory(data.reference, run.estimate, evaluation::AlignmentMode::SE3);
  run.ate_se3_rmse_m = evaluation::absoluteError(data.reference, fit.apply(run.estimate)).translation_m.rmse;
  return run;
}

}  // namespace mapstation::test
