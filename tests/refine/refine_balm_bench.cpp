// Benchmark (not a test): multiview NDT refinement of the 30 BALM keyframes from their LIO poses.
// Prints the settings as key=value lines, then one row per configuration: time per iteration,
// total time, process peak memory, map sharpness before and after (always measured on every
// point of every scan, whatever the refinement used) and the pose change.
//   refine_bench [--data FOLDER] [--iterations N] [--only PREFIX]   (rows whose name starts with PREFIX)
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../odometry/balm_keyframes.hpp"
#include "mapstation/pipeline/voxel_downsample.hpp"
#include "mapstation/refine/map_quality.hpp"
#include "mapstation/refine/multiview_ndt.hpp"
#include "synthetic_scans.hpp"

namespace mr = mapstation::refine;
using mapstation::geometry::Pose3;

namespace {

struct Row {
  const char* name;
  double scan_voxel;  // 0 = every point
  mr::RefineOptions options;
  double perturb_m = 0.0, perturb_deg = 0.0;  // start from the LIO poses moved this much
};

double peakMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

// Process CPU time (all threads): steadier than wall time on a machine shared with other work.
double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::vector<std::vector<Eigen::Vector3d>> subsampled(const mapstation::test::BalmKeyframes& data, double voxel) {
  std::vector<std::vector<Eigen::Vector3d>> scans;
  for (const auto& cloud : data.scans) {
    if (voxel <= 0.0) {
      scans.push_back(cloud.points);
    } else {
      mapstation::geometry::PointCloud xyz;
      xyz.points = cloud.points;
      scans.push_back(mapstation::pipeline::voxelDownsample(xyz, voxel).points);
    }
  }
  return scans;
}

}  // namespace

int main(int argc, char** argv) {
  std::string folder = MAPSTATION_BALM_DIR;
  int iterations = 30;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) {
      folder = argv[++i];
    } else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) {
      iterations = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--data FOLDER] [--iterations N] [--only PREFIX]\n", argv[0]);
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
  std::vector<Pose3> input;
  for (const auto& p : data.reference) input.push_back(p.pose);
  const auto full = subsampled(data, 0.0);
  std::size_t points = 0;
  for (const auto& s : full) points += s.size();

  const mr::MapQualityOptions quality_options;
  const mr::MapQuality before = mr::measureMapQuality(full, input, quality_options);
  const mr::RefineOptions defaults;
  std::printf("data=%s\nscans=%zu (full%d..full%d)\npoints=%zu\ninput_poses=alidarPose.csv (LIO)\n", folder.c_str(),
              data.scans.size(), data.indices.front(), data.indices.back(), points);
  std::printf("iterations=%d (convergence thresholds 0, so every row runs them all)\n", iterations);
  std::printf("bucket_size=%.2f partition_size=%.1f min_points_per_bucket=%d min_scans_per_bucket=%d "
              "eigenvalue_ratio=%g min_variance=%g\n",
              defaults.bucket_size, defaults.partition_size, defaults.min_points_per_bucket,
              defaults.min_scans_per_bucket, defaults.eigenvalue_ratio, defaults.min_variance);
  std::printf("priors=none (first pose fixed)\n");
  std::printf("quality=every point; MME radius %.2f m over ~%zu query points; plane thickness = mean smallest "
              "eigenvalue of %.2f m buckets with >= %d points and l0 <= %.2f l1\n",
              quality_options.entropy_radius, quality_options.max_entropy_queries, quality_options.bucket_size,
              quality_options.min_points_per_plane, quality_options.planarity_ratio);
  std::printf("timing=refinePoses wall time (s/iter, total s) and process CPU time (cpu s, all threads); the\n"
              "       quality measurements are not timed\n");
  std::printf("before: %s\n", before.summary().c_str());
  std::printf("peak_mb=process peak RSS so far (getrusage), including the loaded scans\n\n");

  auto make = [&](int threads, double cauchy) {
    mr::RefineOptions o;
    o.max_iterations = iterations;
    o.convergence_translation = 0.0;
    o.convergence_rotation = 0.0;
    o.threads = threads;
    o.cauchy_scale = cauchy;
    return o;
  };
  std::vector<Row> rows = {
      {"mndt voxel 0.10", 0.10, make(2, 0.0)},
      {"mndt voxel 0.05", 0.05, make(2, 0.0)},
      {"mndt all points", 0.0, make(2, 0.0)},
      {"mndt all cauchy 3", 0.0, make(2, 3.0)},
      {"mndt all 1 thread", 0.0, make(1, 0.0)},
      // Does it find its way back from a worse start? (before = the perturbed map)
      {"perturbed 5cm/0.5d", 0.10, make(2, 0.0), 0.05, 0.5},
  };
  rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const Row& r) { return std::string(r.name).rfind(only, 0) != 0; }),
             rows.end());
  std::printf("%-19s %3s %6s %8s %5s %8s %8s %8s %8s %17s %21s %13s %13s %8s\n", "config", "thr", "voxel", "points",
              "iters", "s/iter", "total s", "cpu s", "peak MB", "MME before>after", "thickness m^2 (drop)", "sigma mm",
              "change cm", "max deg");
  for (const Row& row : rows) {
    mr::RefineProblem problem;
    problem.scans = subsampled(data, row.scan_voxel);
    problem.poses = row.perturb_m > 0.0 ? mapstation::test::perturbed(input, row.perturb_m, row.perturb_deg, 5) : input;
    const mr::MapQuality start =
        row.perturb_m > 0.0 ? mr::measureMapQuality(full, problem.poses, quality_options) : before;
    std::size_t used = 0;
    for (const auto& s : problem.scans) used += s.size();
    const double cpu_start = cpuSeconds();
    const mr::RefineResult r = mr::refinePoses(problem, row.options);
    const double cpu = cpuSeconds() - cpu_start;
    const double peak = peakMegabytes();
    const mr::MapQuality after = mr::measureMapQuality(full, r.poses, quality_options);
    const mr::PoseChange change = mr::poseChange(problem.poses, r.poses);
    const double drop = 100.0 * (1.0 - after.mean_plane_thickness / start.mean_plane_thickness);
    std::printf("%-19s %3d %6.2f %8zu %5d %8.3f %8.2f %8.2f %8.0f %8.4f>%8.4f %9.3g>%9.3g (%4.1f%%) %5.2f>%5.2f "
                "%5.2f/%5.2f %8.3f\n",
                row.name, r.threads_used, row.scan_voxel, used, r.iterations, r.seconds_total / r.iterations,
                r.seconds_total, cpu, peak, start.mean_map_entropy, after.mean_map_entropy, start.mean_plane_thickness,
                after.mean_plane_thickness, drop, 1000.0 * start.mean_plane_sigma, 1000.0 * after.mean_plane_sigma,
                100.0 * change.mean_translation, 100.0 * change.max_translation, change.max_rotation * 180.0 / M_PI);
    std::fflush(stdout);
  }
  std::printf("\nchange cm = mean/max translation change per scan; max deg = largest rotation change\n");
  return 0;
}
