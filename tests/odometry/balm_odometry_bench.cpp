// Benchmark (not a test): LiDAR-only odometry on the 30 BALM keyframes. Prints the settings as
// key=value lines, then one row per configuration: time per scan and ATE against the LIO poses.
//   odometry_balm_bench [--data FOLDER] [--repeats N] [--per-scan]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "balm_keyframes.hpp"

using mapstation::odometry::LidarOdometryOptions;

namespace {

struct Row {
  const char* name;
  LidarOdometryOptions options;
};

struct MeanStd {
  double mean = 0.0, std = 0.0;
};

// Over the registered scans: the first one only starts the map.
MeanStd meanStd(const std::vector<double>& values) {
  MeanStd m;
  const std::size_t n = values.size() - 1;
  for (std::size_t i = 1; i < values.size(); ++i) m.mean += values[i] / n;
  for (std::size_t i = 1; i < values.size(); ++i) m.std += (values[i] - m.mean) * (values[i] - m.mean) / n;
  m.std = std::sqrt(m.std);
  return m;
}

void printRow(const char* name, const LidarOdometryOptions& o, const mapstation::test::BalmRun& run) {
  const MeanStd wall = meanStd(run.milliseconds), cpu = meanStd(run.cpu_milliseconds);
  std::printf("%-18s %7d %6.2f %7zu %7.1f +- %5.1f %7.1f +- %5.1f %8.2f %7.2f %8.2f %8.3f %6d\n", name, o.threads,
              o.voxel_size, run.mean_source_points, wall.mean, wall.std, cpu.mean, cpu.std, 100.0 * run.ate_rmse_m,
              100.0 * run.ate_max_m, 100.0 * run.ate_se3_rmse_m, run.rotation_rmse_deg, run.failures);
}

void printPerScan(const mapstation::test::BalmKeyframes& data, const mapstation::test::BalmRun& run) {
  std::printf("\nper scan (default options):\n%6s %10s %10s %10s\n", "scan", "err cm", "err deg", "cpu ms");
  for (std::size_t i = 0; i < run.estimate.size(); ++i) {
    const auto d = mapstation::geometry::relativePose(data.reference[i].pose, run.estimate[i].pose);
    std::printf("full%-2d %10.2f %10.3f %10.1f\n", data.indices[i], 100.0 * d.translation().norm(),
                mapstation::geometry::rotationAngle(d.linear()) * 180.0 / M_PI, run.cpu_milliseconds[i]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string folder = MAPSTATION_BALM_DIR;
  int repeats = 1;
  bool per_scan = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) {
      folder = argv[++i];
    } else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--per-scan")) {
      per_scan = true;
    } else {
      std::fprintf(stderr, "usage: %s [--data FOLDER] [--repeats N] [--per-scan]\n", argv[0]);
      return 2;
    }
  }
  mapstation::test::BalmKeyframes data;
  try {
    data = mapstation::test::loadBalmKeyframes(folder);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cannot load %s: %s\n", folder.c_str(), e.what());
    return 1;
  }
  if (data.scans.size() < 2) {
    std::fprintf(stderr, "%s: need at least two full{k}.pcd scans\n", folder.c_str());
    return 1;
  }
  std::size_t points = 0;
  for (const auto& s : data.scans) points += s.size();
  std::printf("data=%s\nscans=%zu (full%d..full%d)\nmean_points_per_scan=%zu\nrepeats=%d\n", folder.c_str(),
              data.scans.size(), data.indices.front(), data.indices.back(), points / data.scans.size(), repeats);
  std::printf("reference=alidarPose.csv (LIO poses, not ground truth); the odometry starts at the first one\n");
  std::printf("timing=registerScan wall time and process CPU time, first scan excluded; deskew unused (the\n"
              "       scans are deskewed already)\n");
  std::printf("ate=translation RMSE as estimated (same start) and after an SE(3) Umeyama fit (evo_ape -a)\n\n");

  const LidarOdometryOptions defaults;
  LidarOdometryOptions two_threads = defaults;
  two_threads.threads = 2;
  LidarOdometryOptions no_retry = defaults;
  no_retry.retry_from_previous_pose = false;
  LidarOdometryOptions planes_only = defaults;
  planes_only.point_to_point_reach = 0.0;
  const Row rows[] = {
      {"default", defaults},
      {"default", two_threads},
      {"no retry", no_retry},
      {"planes only", planes_only},
      {"indoor-walking", LidarOdometryOptions::indoorWalking()},
      {"outdoor-vehicle", LidarOdometryOptions::outdoorVehicle()},
  };
  std::printf("%-18s %7s %6s %7s %16s %16s %8s %7s %8s %8s %6s\n", "config", "threads", "voxel", "src pts",
              "wall ms/scan", "cpu ms/scan", "ATE cm", "max cm", "se3 cm", "rot deg", "failed");
  // Warm-up (page cache, allocator), not reported.
  mapstation::test::runOdometryOnBalm(data, defaults);
  for (const Row& row : rows) {
    for (int r = 0; r < repeats; ++r) printRow(row.name, row.options, mapstation::test::runOdometryOnBalm(data, row.options));
  }
  if (per_scan) printPerScan(data, mapstation::test::runOdometryOnBalm(data, defaults));
  return 0;
}
