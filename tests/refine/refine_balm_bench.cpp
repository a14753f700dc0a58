// Benchmark (not a test): multiview NDT refinement of the 30 BALM keyframes from their LIO poses.
// Prints the settings as key=value lines, then one row per configuration: time per iteration,
// total time, CPU time, peak memory, map sharpness before and after (always measured on every
// point of every scan, whatever the refinement used) and the pose change.
// Every configuration runs in a child process of its own (fork), which loads the keyframes itself,
// so its peak memory (ru_maxrss) and CPU time are its own, not the largest of the rows before it.
// The parent starts no threads (a fork copies only the calling thread).
//   refine_bench [--data FOLDER] [--iterations N] [--only PREFIX]   (rows whose name starts with PREFIX)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include "../odometry/balm_keyframes.hpp"
#include "mapstation/geometry/voxel_downsample.hpp"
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

// What a child sends back through its pipe: plain values only.
struct Quality {
  double mme = 0.0, thickness = 0.0, sigma = 0.0;
};
struct DataReport {
  int ok = 0;
  std::size_t scans = 0, points = 0;
  int first = 0, last = 0;
  Quality before;
  char summary[512] = {0};
  char error[256] = {0};
};
struct RowReport {
  int ok = 0;
  int threads = 0, iterations = 0;
  std::size_t points = 0;
  double seconds_total = 0.0, cpu_seconds = 0.0;
  double loaded_mb = 0.0, peak_mb = 0.0;
  Quality start, after;
  double change_mean_cm = 0.0, change_max_cm = 0.0, change_max_deg = 0.0;
  char error[256] = {0};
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
      scans.push_back(mapstation::geometry::voxelDownsample(xyz, voxel).points);
    }
  }
  return scans;
}

Quality quality(const mr::MapQuality& q) { return {q.mean_map_entropy, q.mean_plane_thickness, q.mean_plane_sigma}; }

std::vector<Pose3> lioPoses(const mapstation::test::BalmKeyframes& data) {
  std::vector<Pose3> poses;
  for (const auto& p : data.reference) poses.push_back(p.pose);
  return poses;
}

// Runs `work` in a child process and returns what it wrote; a child that dies says so in `error`.
template <typename Report>
Report inChild(const std::function<Report()>& work) {
  int fds[2];
  if (pipe(fds) != 0) {
    Report r;
    std::snprintf(r.error, sizeof r.error, "pipe failed");
    return r;
  }
  std::fflush(stdout);  // or the child's copy of the buffer is printed twice
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Report r;
    try {
      r = work();
    } catch (const std::exception& e) {
      std::snprintf(r.error, sizeof r.error, "%s", e.what());
    }
    const ssize_t written = write(fds[1], &r, sizeof r);
    _exit(written == static_cast<ssize_t>(sizeof r) ? 0 : 1);
  }
  close(fds[1]);
  Report r;
  const ssize_t got = pid > 0 ? read(fds[0], &r, sizeof r) : -1;
  close(fds[0]);
  int status = 0;
  if (pid > 0) waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof r)) {
    r = Report{};
    std::snprintf(r.error, sizeof r.error, pid > 0 ? "child died (wait status %d)" : "fork failed", status);
  }
  return r;
}

const mr::MapQualityOptions kQualityOptions;

DataReport describeData(const std::string& folder) {
  const mapstation::test::BalmKeyframes data = mapstation::test::loadBalmKeyframes(folder);
  DataReport d;
  if (data.scans.size() < 2) {
    std::snprintf(d.error, sizeof d.error, "need at least two full{k}.pcd scans");
    return d;
  }
  const auto full = subsampled(data, 0.0);
  for (const auto& s : full) d.points += s.size();
  d.scans = data.scans.size();
  d.first = data.indices.front();
  d.last = data.indices.back();
  const mr::MapQuality before = mr::measureMapQuality(full, lioPoses(data), kQualityOptions);
  d.before = quality(before);
  std::snprintf(d.summary, sizeof d.summary, "%s", before.summary().c_str());
  d.ok = 1;
  return d;
}

// One configuration, from loading the keyframes to the map quality after; the peak is read right
// after refinePoses (the quality measurement afterwards is not the refinement's memory).
RowReport runRow(const std::string& folder, const Row& row, const Quality& before) {
  RowReport r;
  const mapstation::test::BalmKeyframes data = mapstation::test::loadBalmKeyframes(folder);
  const std::vector<Pose3> input = lioPoses(data);
  mr::RefineProblem problem;
  problem.scans = subsampled(data, row.scan_voxel);
  problem.poses = row.perturb_m > 0.0 ? mapstation::test::perturbed(input, row.perturb_m, row.perturb_deg, 5) : input;
  for (const auto& s : problem.scans) r.points += s.size();
  r.loaded_mb = peakMegabytes();
  const double cpu_start = cpuSeconds();
  const mr::RefineResult result = mr::refinePoses(problem, row.options);
  r.cpu_seconds = cpuSeconds() - cpu_start;
  r.peak_mb = peakMegabytes();
  r.threads = result.threads_used;
  r.iterations = result.iterations;
  r.seconds_total = result.seconds_total;
  const auto full = subsampled(data, 0.0);
  r.start = row.perturb_m > 0.0 ? quality(mr::measureMapQuality(full, problem.poses, kQualityOptions)) : before;
  r.after = quality(mr::measureMapQuality(full, result.poses, kQualityOptions));
  const mr::PoseChange change = mr::poseChange(problem.poses, result.poses);
  r.change_mean_cm = 100.0 * change.mean_translation;
  r.change_max_cm = 100.0 * change.max_translation;
  r.change_max_deg = change.max_rotation * 180.0 / M_PI;
  r.ok = 1;
  return r;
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
  const DataReport data = inChild<DataReport>([&] { return describeData(folder); });
  if (!data.ok) {
    std::fprintf(stderr, "cannot load %s: %s\n", folder.c_str(), data.error);
    return 1;
  }
  const mr::RefineOptions defaults;
  std::printf("data=%s\nscans=%zu (full%d..full%d)\npoints=%zu\ninput_poses=alidarPose.csv (LIO)\n", folder.c_str(),
              data.scans, data.first, data.last, data.points);
  std::printf("iterations=%d (convergence thresholds 0, so every row runs them all)\n", iterations);
  std::printf("bucket_size=%.2f partition_size=%.1f min_points_per_bucket=%d min_scans_per_bucket=%d "
              "eigenvalue_ratio=%g min_variance=%g\n",
              defaults.bucket_size, defaults.partition_size, defaults.min_points_per_bucket,
              defaults.min_scans_per_bucket, defaults.eigenvalue_ratio, defaults.min_variance);
  std::printf("priors=none (first pose fixed)\n");
  std::printf("quality=every point; MME radius %.2f m over ~%zu query points; plane thickness = mean smallest "
              "eigenvalue of %.2f m buckets with >= %d points and l0 <= %.2f l1\n",
              kQualityOptions.entropy_radius, kQualityOptions.max_entropy_queries, kQualityOptions.bucket_size,
              kQualityOptions.min_points_per_plane, kQualityOptions.planarity_ratio);
  std::printf("timing=refinePoses wall time (s/iter, total s) and its CPU time (cpu s, all threads); the quality "
              "measurements are not timed\n");
  std::printf("before=%s\n", data.summary);
  std::printf("processes=one child process per row (fork), which loads the keyframes itself\n");
  std::printf("loaded_mb=the row's peak RSS before refinePoses (the keyframes loaded and subsampled)\n");
  std::printf("peak_mb=the row's peak RSS at the end of refinePoses (getrusage in its own process)\n\n");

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
  std::printf("%-19s  %3s  %6s  %8s  %5s  %8s  %8s  %8s  %9s  %8s  %18s  %27s  %13s  %12s  %8s\n", "config", "thr", "voxel",
              "points", "iters", "s/iter", "total s", "cpu s", "loaded MB", "peak MB", "MME before>after",
              "thickness m^2 (drop)", "sigma mm", "change cm", "max deg");
  int failed = 0;
  for (const Row& row : rows) {
    const RowReport r = inChild<RowReport>([&] { return runRow(folder, row, data.before); });
    if (!r.ok) {
      std::printf("%-19s  failed: %s\n", row.name, r.error);
      ++failed;
      continue;
    }
    const double drop = 100.0 * (1.0 - r.after.thickness / r.start.thickness);
    std::printf("%-19s  %3d  %6.2f  %8zu  %5d  %8.3f  %8.2f  %8.2f  %9.0f  %8.0f  %8.4f>%8.4f  %9.3e>%9.3e (%4.1f%%)  "
                "%5.2f>%5.2f  %5.2f/%5.2f  %8.3f\n",
                row.name, r.threads, row.scan_voxel, r.points, r.iterations, r.seconds_total / r.iterations,
                r.seconds_total, r.cpu_seconds, r.loaded_mb, r.peak_mb, r.start.mme, r.after.mme, r.start.thickness,
                r.after.thickness, drop, 1000.0 * r.start.sigma, 1000.0 * r.after.sigma, r.change_mean_cm,
                r.change_max_cm, r.change_max_deg);
    std::fflush(stdout);
  }
  std::printf("\nchange cm = mean/max translation change per scan; max deg = largest rotation change\n");
  return failed > 0 ? 1 : 0;
}
