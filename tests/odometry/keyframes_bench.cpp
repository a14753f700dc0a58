// Benchmark (not a test): our LiDAR-only odometry and the naive scan-to-scan point-to-plane ICP on
// real keyframe sequences (shared/data/lidar/hku_mb_keyframes by default), scored by SE(3)-aligned
// ATE against the sequence's loop-corrected poses. Prints the settings as key=value lines, then
// one row per method: wall and CPU ms per keyframe (1 thread), ATE RMSE and max, rotation, steps
// off by more than 0.2 m / 3 degrees, failed and degenerate scans.
//   odometry_keyframes_bench [--data DIR] [--reference optimized_poses.txt] [--config JSON]
//                            [--naive-voxel 0.2] [--no-naive] [--no-ours] [--trace]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "keyframe_sequence.hpp"
#include "steps/odometry_step.hpp"

namespace {

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) sum += v[i];
  return v.size() > 1 ? sum / static_cast<double>(v.size() - 1) : 0.0;
}

void printRow(const char* name, const mapstation::test::KeyframeRun& r) {
  std::printf("| %-40s | %8.1f | %8.1f | %8.3f | %8.3f | %7.2f | %5d | %4d | %4d |\n", name, mean(r.milliseconds),
              mean(r.cpu_milliseconds), r.ate_se3_rmse_m, r.ate_se3_max_m, r.rotation_rmse_deg, r.bad_steps,
              r.failures, r.degenerate);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = MAPSTATION_HKU_DIR, reference = "optimized_poses.txt", config = "{}";
  double naive_voxel = 0.2;
  bool naive = true, trace = false, ours_row = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") data = next();
    else if (a == "--reference") reference = next();
    else if (a == "--config") config = next();
    else if (a == "--naive-voxel") naive_voxel = std::stod(next());
    else if (a == "--no-naive") naive = false;
    else if (a == "--trace") trace = true;
    else if (a == "--no-ours") ours_row = false;
    else {
      std::fprintf(stderr, "usage: odometry_keyframes_bench [--data DIR] [--reference FILE] [--config JSON] "
                           "[--naive-voxel M] [--no-naive] [--no-ours] [--trace]\n");
      return 2;
    }
  }
  const auto options = mapstation::pipeline::odometryOptionsFromJson(nlohmann::json::parse(config));
  const auto sequence = mapstation::test::loadKeyframeSequence(data, reference);
  std::printf("data=%s\nreference=%s\nscans=%zu\nconfig=%s\nthreads=1\n", data.c_str(), reference.c_str(),
              sequence.scans.size(), config.c_str());
  std::printf("| %-40s | %8s | %8s | %8s | %8s | %7s | %5s | %4s | %4s |\n", "method", "wall ms", "CPU ms", "ATE m",
              "max m", "rot deg", "bad", "fail", "degn");
  std::printf("|%s|\n", std::string(124, '-').c_str());
  const auto ours = ours_row ? mapstation::test::runOdometryOnKeyframes(sequence, options) : mapstation::test::KeyframeRun{};
  char ours_name[64];
  std::snprintf(ours_name, sizeof ours_name, "ours, LiDAR-only (voxels %.2f/%.2f m)", ours.source_voxel, ours.map_voxel);
  if (ours_row) printRow(ours_name, ours);
  if (trace) {
    // Every step whose motion is off the reference's by more than 0.2 m / 3 degrees.
    for (std::size_t i = 1; i < ours.estimate.size(); ++i) {
      using mapstation::geometry::relativePose;
      const auto truth = relativePose(sequence.reference[i - 1].pose, sequence.reference[i].pose);
      const auto est = relativePose(ours.estimate[i - 1].pose, ours.estimate[i].pose);
      const auto diff = relativePose(truth, est);
      const double deg = Eigen::AngleAxisd(diff.linear()).angle() * 180.0 / M_PI;
      if (diff.translation().norm() <= 0.2 && deg <= 3.0) continue;
      std::printf("  scan %zu dt %.2f s: truth step %.2f m %.1f deg, error %.2f m %.1f deg: %s\n", i,
                  sequence.times[i] - sequence.times[i - 1], truth.translation().norm(),
                  Eigen::AngleAxisd(truth.linear()).angle() * 180.0 / M_PI, diff.translation().norm(), deg,
                  ours.summaries[i].c_str());
    }
  }
  if (naive) {
    char name[64];
    std::snprintf(name, sizeof name, "naive scan-to-scan plane ICP %.2f m", naive_voxel);
    printRow(name, mapstation::test::runScanToScanIcp(sequence, naive_voxel));
  }
  return 0;
}
