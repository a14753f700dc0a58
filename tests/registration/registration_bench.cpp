// Benchmark (not a test): our ICP, point-to-plane ICP and NDT against PCL's
// IterativeClosestPoint, IterativeClosestPointWithNormals, NormalDistributionsTransform and
// GeneralizedIterativeClosestPoint on the same pairs, same voxel size and same initial guess.
// Prints the settings as key=value lines, then one table per pair.
//   registration_bench [--data SHARED_DATA_DIR] [--runs 10] [--balm-pairs 29] [--skip-pcl]
// Fairness (issue 20): PCL's ICP, ICP-with-normals and GICP run the same 1.5 -> 0.5 m schedule as
// ours (one align() per distance, each from the last result: PCL takes one distance per run; PCL
// has no robust kernel for them, ours keeps its Huber); PCL's NDT runs twice, with the tutorial's
// parameters and with the best of the convergence bench's sweep. PCL 1.13's solvers have no thread
// setting (only NormalEstimationOMP has one), so speed-ups compare 1 thread with 1 thread; our
// 2-thread rows are printed without a PCL counterpart. Every row prints its error against the
// reference; a row that ends more than 10 cm / 1 deg off (or does not converge) is FAILED and left
// out of the speed-ups.
// "total" includes the preprocessing (downsampling, trees, normals); "reg" is the solve alone
// (PCL's align(), which also builds its target k-d tree). The common fitness of every row is
// measured the same way: share of our 0.25 m-downsampled source within 0.5 m of the target.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/registration/icp.hpp"
#include "mapstation/registration/kdtree.hpp"
#include "mapstation/registration/preprocessing.hpp"
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/registration/transform_file.hpp"
#include "pcl_peers.hpp"

namespace fs = std::filesystem;
namespace reg = mapstation::registration;
using mapstation::bench::PclMethod;
using mapstation::geometry::Pose3;
using Points = std::vector<Eigen::Vector3d>;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Error {
  double cm = NAN, deg = NAN;
};
Error errorOf(const Pose3& estimate, const std::optional<Pose3>& reference) {
  if (!reference) return {};
  const Pose3 d = reference->inverse() * estimate;
  return {100.0 * d.translation().norm(), mapstation::geometry::rotationAngle(d.linear()) * 180.0 / M_PI};
}

Points readPoints(const fs::path& file) { return mapstation::io::readPointCloud(file).points; }

// Settings of one pair: the clouds' scale decides voxel, distances and NDT cells.
struct PairSetup {
  std::string name;
  Points source, target;
  Pose3 guess = Pose3::Identity();
  std::optional<Pose3> reference;
  double voxel = 0.25;
  reg::RegistrationOptions ours;  // method set per row
  mapstation::bench::PclSettings pcl;
};

reg::RegistrationOptions outdoorOptions(double voxel) {
  reg::RegistrationOptions o;
  o.voxel_size = voxel;
  o.icp.correspondence_distances = {1.5, 0.5};
  o.ndt.resolutions = {2.0, 1.0, 0.5};
  o.ndt.inlier_distance = 0.5;
  return o;
}

// A run "far off": left out of every speed-up.
constexpr double kFailedCm = 10.0, kFailedDeg = 1.0;

struct Row {
  std::string method;
  int threads = 1;
  bool failed = false;
  std::size_t source_points = 0, target_points = 0;
  double total_ms = NAN, reg_ms = NAN;
  Error error;
  double fitness = NAN;
  std::string status;
};

void printHeader() {
  std::printf("%-16s %3s %13s %9s %9s %9s %9s %8s  %s\n", "method", "thr", "points s/t", "total ms", "reg ms",
              "err cm", "err deg", "fitness", "status");
}
void printRow(const Row& r) {
  char pts[32];
  std::snprintf(pts, sizeof pts, "%zu/%zu", r.source_points, r.target_points);
  std::printf("%-16s %3d %13s %9.1f %9.1f %9.2f %9.3f %8.3f  %s%s\n", r.method.c_str(), r.threads, pts, r.total_ms,
              r.reg_ms, r.error.cm, r.error.deg, r.fitness, r.failed ? "FAILED: " : "", r.status.c_str());
}

// The common fitness: our downsampled source at T within 0.5 m of our downsampled target.
double commonFitness(const PairSetup& p, const Pose3& T) {
  static thread_local const PairSetup* cached = nullptr;
  static thread_local Points src;
  static thread_local reg::KdTree tree;
  if (cached != &p) {
    src = reg::voxelDownsample(p.source, p.voxel);
    tree = reg::KdTree(reg::voxelDownsample(p.target, p.voxel));
    cached = &p;
  }
  reg::RegistrationResult r;
  reg::evaluateFitness(src, tree, T, p.ours.icp.correspondence_distances.back(), 1, r);
  return r.fitness;
}

Row runOurs(const PairSetup& p, reg::RegistrationMethod method, int threads, int runs) {
  reg::RegistrationOptions o = p.ours;
  o.method = method;
  o.threads = threads;
  std::vector<double> total, solve;
  reg::RegistrationResult result;
  for (int k = 0; k < runs; ++k) {
    const auto start = Clock::now();
    result = reg::registerClouds(p.source, p.target, p.guess, o);
    total.push_back(msSince(start));
    solve.push_back(result.registration_ms);
  }
  Row row;
  row.method = std::string("ours-") + reg::registrationMethodName(method);
  row.threads = threads;
  row.source_points = result.source_points;
  row.target_points = result.target_points;
  row.total_ms = median(total);
  row.reg_ms = median(solve);
  row.error = errorOf(result.T_target_source, p.reference);
  row.fitness = commonFitness(p, result.T_target_source);
  row.status = reg::registrationStatusName(result.status) + std::string(", ") + std::to_string(result.iterations) + " it";
  row.failed = !result.usable() || row.error.cm > kFailedCm || row.error.deg > kFailedDeg;
  return row;
}

Row runPeer(const PairSetup& p, PclMethod method, int threads, int runs, const char* label = nullptr,
            const mapstation::bench::PclSettings* settings = nullptr) {
  mapstation::bench::PclSettings s = settings ? *settings : p.pcl;
  s.threads = threads;
  std::vector<double> total, solve;
  mapstation::bench::PclRun run;
  for (int k = 0; k < runs; ++k) {
    run = mapstation::bench::runPcl(method, p.source, p.target, p.guess, s);
    total.push_back(run.total_ms);
    solve.push_back(run.registration_ms);
  }
  Row row;
  row.method = label ? label : mapstation::bench::pclMethodName(method);
  row.threads = threads;
  row.source_points = run.source_points;
  row.target_points = run.target_points;
  row.total_ms = median(total);
  row.reg_ms = median(solve);
  row.error = errorOf(run.T_target_source, p.reference);
  row.fitness = commonFitness(p, run.T_target_source);
  row.status = (run.converged ? "converged, " : "not converged, ") + std::to_string(run.runs) + " align()";
  row.failed = !run.converged || row.error.cm > kFailedCm || row.error.deg > kFailedDeg;
  return row;
}

const reg::RegistrationMethod kOurs[] = {reg::RegistrationMethod::Icp, reg::RegistrationMethod::PlaneIcp,
                                         reg::RegistrationMethod::Ndt};
const PclMethod kPeers[] = {PclMethod::Icp, PclMethod::IcpWithNormals, PclMethod::Ndt, PclMethod::Gicp};

// "12.3x", or why there is no ratio (a failed row on either side, or no reference to tell).
std::string ratio(const Row& peer, const Row& ours) {
  if (peer.failed || ours.failed) return std::string("n/a (") + (ours.failed ? ours.method : peer.method) + " failed)";
  char text[48];
  std::snprintf(text, sizeof text, "%.1fx%s", peer.total_ms / ours.total_ms,
                std::isnan(peer.error.cm) ? " (no reference: accuracy unchecked)" : "");
  return text;
}

void benchPair(const PairSetup& p, int runs, bool pcl, const mapstation::bench::PclSettings& tuned_ndt) {
  std::printf("\n== %s: %zu / %zu raw points, voxel %.3f m, %d runs (median) ==\n", p.name.c_str(), p.source.size(),
              p.target.size(), p.voxel, runs);
  printHeader();
  std::vector<Row> ours, peers;
  for (auto m : kOurs) printRow(ours.emplace_back(runOurs(p, m, 1, runs)));
  if (pcl) {
    for (auto m : kPeers) printRow(peers.emplace_back(runPeer(p, m, 1, runs)));
    mapstation::bench::PclSettings tuned = p.pcl;
    tuned.ndt_resolutions = tuned_ndt.ndt_resolutions;
    tuned.ndt_step_size = tuned_ndt.ndt_step_size;
    tuned.ndt_transformation_epsilon = tuned_ndt.ndt_transformation_epsilon;
    tuned.ndt_max_iterations = tuned_ndt.ndt_max_iterations;
    printRow(peers.emplace_back(runPeer(p, PclMethod::Ndt, 1, runs, "pcl-ndt-tuned", &tuned)));
    // Speed-up of each of ours over its counterpart (total time, 1 thread each, same run); the NDT
    // one against the better PCL NDT row (the tuned one unless it failed).
    const Row& pcl_ndt = peers[4].failed && !peers[2].failed ? peers[2] : peers[4];
    std::printf("  speed-up (1 thread each, total): icp %s, plane-icp %s, ndt %s (vs %s); vs pcl-gicp: %s / %s / %s\n",
                ratio(peers[0], ours[0]).c_str(), ratio(peers[1], ours[1]).c_str(), ratio(pcl_ndt, ours[2]).c_str(),
                pcl_ndt.method.c_str(), ratio(peers[3], ours[0]).c_str(), ratio(peers[3], ours[1]).c_str(),
                ratio(peers[3], ours[2]).c_str());
  }
  // Ours on 2 threads: PCL 1.13's solvers take no thread count, so there is no PCL row to compare.
  for (auto m : kOurs) printRow(runOurs(p, m, 2, runs));
}

// Consecutive BALM keyframes: source full{k+1} onto target full{k}; reference T_k^-1 T_k+1.
void benchBalm(const fs::path& dir, int pairs, bool pcl, const mapstation::bench::PclSettings& pcl_settings) {
  const auto poses = mapstation::io::readBalmPoses(dir / "alidarPose.csv");
  std::vector<Points> clouds;
  for (int k = 30; k <= 30 + pairs; ++k) clouds.push_back(readPoints(dir / ("full" + std::to_string(k) + ".pcd")));
  std::printf("\n== balm_realworld_30_59: %d consecutive pairs (full k+1 onto full k), voxel 0.25 m, 1 run per pair; "
              "median over pairs ==\n", pairs);
  std::printf("fails = pairs not converged or ending more than %.0f cm / %.0f deg off the LIO poses\n", kFailedCm, kFailedDeg);
  std::printf("%-16s %-9s %3s %9s %9s %9s %9s %9s %6s\n", "method", "start", "thr", "total ms", "reg ms", "med cm",
              "max cm", "max deg", "fails");
  for (int start_mode = 0; start_mode < 2; ++start_mode) {
    for (int threads : {1, 2}) {
      for (int m = 0; m < 7; ++m) {
        if (m >= 3 && (!pcl || threads == 2)) continue;  // PCL 1.13's solvers have no thread option
        std::vector<double> total, solve, cm, deg;
        int fails = 0;
        for (int k = 0; k < pairs; ++k) {
          const Pose3 ref = poses[30 + k].pose.inverse() * poses[31 + k].pose;
          // "odometry" start: the previous pair's motion (what a constant-velocity odometry predicts).
          const Pose3 guess = start_mode == 0 || k == 0 ? Pose3::Identity()
                                                        : Pose3(poses[29 + k].pose.inverse() * poses[30 + k].pose);
          PairSetup p;
          p.source = clouds[k + 1];
          p.target = clouds[k];
          p.guess = guess;
          p.reference = ref;
          p.ours = outdoorOptions(0.25);
          p.pcl = pcl_settings;
          Row row = m < 3 ? runOurs(p, kOurs[m], threads, 1) : runPeer(p, kPeers[m - 3], threads, 1);
          total.push_back(row.total_ms);
          solve.push_back(row.reg_ms);
          cm.push_back(row.error.cm);
          deg.push_back(row.error.deg);
          if (row.failed) ++fails;
        }
        const std::string name = m < 3 ? std::string("ours-") + reg::registrationMethodName(kOurs[m])
                                       : mapstation::bench::pclMethodName(kPeers[m - 3]);
        std::printf("%-16s %-9s %3d %9.1f %9.1f %9.2f %9.2f %9.3f %6d\n", name.c_str(),
                    start_mode == 0 ? "identity" : "odometry", threads, median(total), median(solve), median(cm),
                    *std::max_element(cm.begin(), cm.end()), *std::max_element(deg.begin(), deg.end()), fails);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = MAPSTATION_SHARED_DATA_DIR;
  if (const char* env = std::getenv("MAPSTATION_SHARED_DATA")) data = env;
  int runs = 10, balm_pairs = 29;
  bool pcl = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) {
      data = argv[++i];
    } else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--balm-pairs") && i + 1 < argc) {
      balm_pairs = std::clamp(std::atoi(argv[++i]), 0, 29);
    } else if (!std::strcmp(argv[i], "--skip-pcl")) {
      pcl = false;
    } else {
      std::fprintf(stderr, "usage: registration_bench [--data SHARED_DATA_DIR] [--runs 10] [--balm-pairs 29] [--skip-pcl]\n");
      return 2;
    }
  }
  const fs::path lidar = data / "lidar";
  if (!fs::exists(lidar / "small_gicp_pair")) {
    std::fprintf(stderr, "registration_bench: %s not found (the shared data folder)\n", (lidar / "small_gicp_pair").c_str());
    return 1;
  }
  const reg::RegistrationOptions defaults = outdoorOptions(0.25);
  mapstation::bench::PclSettings pcl_defaults;
  pcl_defaults.correspondence_distances = defaults.icp.correspondence_distances;  // the same schedule as ours
  // The tuned NDT: the best of registration_convergence_bench --pcl-ndt-sweep (BENCHMARK.md).
  mapstation::bench::PclSettings tuned_ndt;
  tuned_ndt.ndt_resolutions = {2.0, 1.0};  // chained, as in the sweep
  tuned_ndt.ndt_step_size = 0.5;
  tuned_ndt.ndt_transformation_epsilon = 1e-4;
  tuned_ndt.ndt_max_iterations = 100;
  std::printf("data=%s\nruns=%d\nvoxel=0.25\nours.icp.correspondence_distances=1.5,0.5\nours.icp.kernel=%s:%.2f\n"
              "ours.ndt.resolutions=2,1,0.5 (%d / %d neighbour cells coarse / finest)\nours.ndt.kernel=%s:%.2f\n"
              "ours.normal_neighbours=%d\npcl=%s (the tutorial's NDT)\npcl-ndt-tuned=%s\n"
              "pcl.threads=1: PCL 1.13's ICP / NDT / GICP have no thread setting (NormalEstimationOMP runs on 1 too)\n"
              "failed=not converged, or more than %.0f cm / %.0f deg from the reference (left out of the speed-ups)\n",
              data.c_str(), runs, reg::robustKernelName(defaults.icp.kernel.type), defaults.icp.kernel.scale,
              defaults.ndt.coarse_neighbour_cells, defaults.ndt.neighbour_cells,
              reg::robustKernelName(defaults.ndt.kernel.type), defaults.ndt.kernel.scale, defaults.normal_neighbours,
              pcl_defaults.describe().c_str(), tuned_ndt.describe().c_str(), kFailedCm, kFailedDeg);

  {
    PairSetup p;
    p.name = "small_gicp_pair (from identity)";
    p.source = readPoints(lidar / "small_gicp_pair/source.ply");
    p.target = readPoints(lidar / "small_gicp_pair/target.ply");
    p.reference = reg::readTransformFile(lidar / "small_gicp_pair/T_target_source.txt");
    p.ours = outdoorOptions(0.25);
    p.pcl = pcl_defaults;
    benchPair(p, runs, pcl, tuned_ndt);
  }
  {
    // The NDT tutorial's room scans and its initial guess; no reference, so only the fitness.
    PairSetup p;
    p.name = "pcl_registration room_scan2 -> room_scan1 (tutorial guess)";
    p.source = readPoints(lidar / "pcl_registration/room_scan2.pcd");
    p.target = readPoints(lidar / "pcl_registration/room_scan1.pcd");
    p.guess = Pose3(Eigen::Translation3d(1.79387, 0.720047, 0) * Eigen::AngleAxisd(0.6931, Eigen::Vector3d::UnitZ()));
    p.voxel = 0.2;
    p.ours = outdoorOptions(0.2);
    p.pcl = pcl_defaults;
    p.pcl.voxel_size = 0.2;
    benchPair(p, runs, pcl, tuned_ndt);
  }
  if (balm_pairs > 0 && fs::exists(lidar / "balm_realworld_30_59")) {
    benchBalm(lidar / "balm_realworld_30_59", balm_pairs, pcl, pcl_defaults);
  }
  return 0;
}
