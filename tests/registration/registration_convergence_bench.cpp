// Benchmark (not a test): convergence from perturbed guesses on real outdoor pairs (issue 20).
// From reference * perturbation (0.3 m / 3 deg and 1 m / 10 deg, seeded random directions) on the
// KITTI pair of gtsam_points, consecutive and non-consecutive BALM keyframes and hku_mb keyframes
// 3-10 m apart (tests/registration/real_pairs.hpp), runs our NDT and point-to-plane ICP with the
// options `mapstation register` uses, and PCL's NDT, point-to-plane ICP and GICP with the settings
// printed at the top. A run is "ok" when it ends within 3 cm and 0.5 deg of the reference (hku:
// 10 cm, 1 deg, see PairSet).
//   registration_convergence_bench [--data SHARED_DATA_DIR] [--seeds 3] [--threads 1] [--skip-pcl]
//                                  [--pcl-ndt-sweep] [--rows]
// --pcl-ndt-sweep first tries PCL NDT resolutions, step sizes and stopping rules on the 0.3 m / 3 deg
// guesses, prints how many converge with each and runs the table with the best; without it the
// table uses the best of the recorded sweep (BENCHMARK.md). --rows prints every run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mapstation/registration/register_clouds.hpp"
#include "pcl_peers.hpp"
#include "real_pairs.hpp"

namespace fs = std::filesystem;
namespace reg = mapstation::registration;
namespace mt = mapstation::test;
using mapstation::bench::PclMethod;
using mapstation::geometry::Pose3;

namespace {


double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Guess {
  double metres, degrees;
};
const Guess kGuesses[] = {{0.3, 3.0}, {1.0, 10.0}};

struct Outcome {
  mt::PoseError error;
  double ms = 0.0;
  std::string status;  // "converged", "max-iterations", or the failure with its message
  bool usable = false;
  bool within(double cm, double deg) const { return usable && error.cm <= cm && error.deg <= deg; }
};

using Runner = std::function<Outcome(const mt::RealPair&, const Pose3& guess)>;

struct Method {
  std::string name;
  Runner run;
};

Outcome runOurs(const mt::RealPair& p, const Pose3& guess, reg::RegistrationOptions o) {
  const reg::RegistrationResult r = reg::registerClouds(p.source, p.target, guess, o);
  Outcome out;
  out.usable = r.usable();
  out.error = mt::poseError(r.T_target_source, p.reference);
  out.ms = r.preprocessing_ms + r.registration_ms;
  out.status = reg::registrationStatusName(r.status);
  if (!r.usable()) out.status += ": " + r.message;
  return out;
}

Outcome runPeer(const mt::RealPair& p, const Pose3& guess, PclMethod m, const mapstation::bench::PclSettings& s) {
  const mapstation::bench::PclRun r = mapstation::bench::runPcl(m, p.source, p.target, guess, s);
  Outcome out;
  out.usable = true;  // PCL always returns a pose; hasConverged() is shown, the error decides
  out.error = mt::poseError(r.T_target_source, p.reference);
  out.ms = r.total_ms;
  out.status = r.converged ? "converged" : "not converged";
  return out;
}

struct PairSet {
  std::string name;
  std::vector<mt::RealPair> pairs;
  // "ok": within these of the reference (hku's SC-PGO poses are looser: the ICPs that converge
  // there disagree with them by 1-8 cm and up to 0.8 deg).
  double ok_cm = 3.0, ok_deg = 0.5;
};

// Over one pair set and one guess size: runs ok, median and worst error, median time; the first
// failure message (which stage failed) for our rows.
void summarize(const PairSet& set, const Guess& g, const std::string& method, const std::vector<Outcome>& runs) {
  std::vector<double> cm, deg, ms;
  int ok = 0;
  std::string first_failure;
  for (const Outcome& o : runs) {
    ok += o.within(set.ok_cm, set.ok_deg);
    cm.push_back(o.usable ? o.error.cm : INFINITY);
    deg.push_back(o.usable ? o.error.deg : INFINITY);
    ms.push_back(o.ms);
    if (!o.usable && first_failure.empty()) first_failure = o.status;
  }
  std::printf("%-17s %4.1f m/%4.1f deg  %-16s %3d/%-3zu %8.2f %8.2f %8.3f %8.1f  %s\n", set.name.c_str(), g.metres,
              g.degrees, method.c_str(), ok, runs.size(), median(cm), *std::max_element(cm.begin(), cm.end()),
              *std::max_element(deg.begin(), deg.end()), median(ms), first_failure.substr(0, 150).c_str());
}

void runAll(const std::vector<PairSet>& sets, const std::vector<Method>& methods, int seeds, bool rows) {
  std::printf("\n%-17s %-16s  %-16s %7s %8s %8s %8s %8s  %s\n", "pairs", "guess", "method", "ok", "med cm", "max cm",
              "max deg", "med ms", "first failure");
  for (const PairSet& set : sets) {
    for (const Guess& g : kGuesses) {
      for (const Method& m : methods) {
        std::vector<Outcome> runs;
        for (const mt::RealPair& p : set.pairs) {
          for (int seed = 1; seed <= seeds; ++seed) {
            const Pose3 guess = p.reference * mt::perturbation(g.metres, g.degrees, static_cast<std::uint32_t>(seed));
            runs.push_back(m.run(p, guess));
            if (rows) {
              const Outcome& o = runs.back();
              std::printf("  row %-16s %-18s seed %d %4.1f m/%4.1f deg: %8.2f cm %7.3f deg %7.1f ms  %s\n",
                          m.name.c_str(), p.name.c_str(), seed, g.metres, g.degrees, o.error.cm, o.error.deg, o.ms,
                          o.status.substr(0, 160).c_str());
            }
          }
        }
        summarize(set, g, m.name, runs);
      }
    }
  }
}

// How many 0.3 m / 3 deg runs (first seed) PCL NDT brings within the thresholds with each
// resolution schedule, step size and stopping rule; returns the settings with the most (the
// fastest among equals), which the table then uses: PCL's NDT at its best on these pairs.
mapstation::bench::PclSettings sweepPclNdt(const std::vector<PairSet>& sets, const mapstation::bench::PclSettings& base) {
  const std::vector<std::vector<double>> schedules = {{1.0}, {2.0}, {3.0}, {2.0, 1.0}, {3.0, 1.5}};
  struct Stop {
    double epsilon;
    int iterations;
  };
  // The tutorial's 0.01 / 35, and a tighter stop (PCL compares epsilon with the step length).
  const Stop stops[] = {{0.01, 35}, {1e-4, 100}};
  std::printf("\n== PCL NDT sweep: 0.3 m / 3 deg guesses (seed 1), runs within the thresholds, median ms ==\n");
  mapstation::bench::PclSettings best = base;
  int best_ok = -1;
  double best_ms = INFINITY;
  for (const auto& schedule : schedules) {
    for (double step : {0.1, 0.5}) {
      for (const Stop& stop : stops) {
        mapstation::bench::PclSettings s = base;
        s.ndt_resolutions = schedule;
        s.ndt_step_size = step;
        s.ndt_transformation_epsilon = stop.epsilon;
        s.ndt_max_iterations = stop.iterations;
        std::string line;
        int total_ok = 0;
        std::vector<double> all_ms;
        for (const PairSet& set : sets) {
          int ok = 0, n = 0;
          for (const mt::RealPair& p : set.pairs) {
            const Pose3 guess = p.reference * mt::perturbation(0.3, 3.0, 1);
            const Outcome o = runPeer(p, guess, PclMethod::Ndt, s);
            ok += o.within(set.ok_cm, set.ok_deg);
            all_ms.push_back(o.ms);
            ++n;
          }
          total_ok += ok;
          char cell[96];
          std::snprintf(cell, sizeof cell, "  %s %d/%d", set.name.c_str(), ok, n);
          line += cell;
        }
        std::string res;
        for (double r : schedule) res += (res.empty() ? "" : ",") + std::to_string(r).substr(0, 3);
        const double ms = median(all_ms);
        std::printf("res %-8s step %.1f eps %-6g it %3d:%s  (median %.0f ms)\n", res.c_str(), step, stop.epsilon,
                    stop.iterations, line.c_str(), ms);
        if (total_ok > best_ok || (total_ok == best_ok && ms < best_ms)) {
          best = s;
          best_ok = total_ok;
          best_ms = ms;
        }
      }
    }
  }
  std::printf("best: %s\n", best.describe().c_str());
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = MAPSTATION_SHARED_DATA_DIR;
  if (const char* env = std::getenv("MAPSTATION_SHARED_DATA")) data = env;
  int seeds = 3, threads = 1;
  bool pcl = true, sweep = false, rows = false;
  std::vector<double> ndt_resolutions;  // empty: the defaults
  int ndt_neighbours = 0;
  double ndt_coverage = -1.0;
  const auto parseList = [](const char* text) {
    std::vector<double> v;
    for (const char* c = text; *c;) {
      char* end = nullptr;
      v.push_back(std::strtod(c, &end));
      c = *end == ',' ? end + 1 : end;
      if (end == c && *c) break;
    }
    return v;
  };
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) {
      data = argv[++i];
    } else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      seeds = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--skip-pcl")) {
      pcl = false;
    } else if (!std::strcmp(argv[i], "--pcl-ndt-sweep")) {
      sweep = true;
    } else if (!std::strcmp(argv[i], "--ndt-resolutions") && i + 1 < argc) {
      ndt_resolutions = parseList(argv[++i]);
    } else if (!std::strcmp(argv[i], "--ndt-coarse-neighbours") && i + 1 < argc) {
      ndt_neighbours = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--ndt-coverage") && i + 1 < argc) {
      ndt_coverage = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--rows")) {
      rows = true;
    } else {
      std::fprintf(stderr,
                   "usage: registration_convergence_bench [--data DIR] [--seeds 3] [--threads 1] [--skip-pcl] "
                   "[--pcl-ndt-sweep] [--rows] [--ndt-resolutions 4,2,1,0.5] [--ndt-coarse-neighbours 1|7] "
                   "[--ndt-coverage C]\n");
      return 2;
    }
  }
  const fs::path lidar = data / "lidar";
  std::vector<PairSet> sets;
  try {
    sets.push_back({"kitti", {mt::kittiPair(lidar)}});
    sets.push_back({"balm consecutive", mt::balmPairs(lidar, {30, 36, 42, 48, 54}, 1)});
    sets.push_back({"balm gap 8", mt::balmPairs(lidar, {30, 36, 42, 48}, 8)});
    // From each start the first scan 3 m and the first 6 m away (turned by at most 45 deg).
    std::vector<mt::RealPair> hku = mt::hkuPairs(lidar, {40, 100, 160, 220, 280, 340, 400}, 3.0, 10.0, 45.0);
    for (auto& p : mt::hkuPairs(lidar, {40, 100, 160, 220, 280, 340, 400}, 6.0, 10.0, 45.0)) hku.push_back(std::move(p));
    sets.push_back({"hku 3-10 m", std::move(hku), 10.0, 1.0});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "registration_convergence_bench: %s\n", e.what());
    return 1;
  }
  // What `mapstation register --method ndt|plane-icp` runs (its defaults), on `threads`.
  reg::RegistrationOptions ndt;
  ndt.method = reg::RegistrationMethod::Ndt;
  ndt.threads = threads;
  ndt.ndt.inlier_distance = ndt.icp.correspondence_distances.back();
  // Overrides for trying other NDT settings than the defaults (the table header shows them).
  if (!ndt_resolutions.empty()) ndt.ndt.resolutions = ndt_resolutions;
  if (ndt_neighbours) ndt.ndt.coarse_neighbour_cells = ndt_neighbours;
  if (ndt_coverage >= 0.0) ndt.ndt.min_cell_coverage = ndt_coverage;
  reg::RegistrationOptions plane = ndt;
  plane.method = reg::RegistrationMethod::PlaneIcp;

  // The best of the recorded sweep (BENCHMARK.md, 2026-12-24): 2 -> 1 m cells, step 0.5, epsilon
  // 1e-4, 100 iterations (the tutorial's 1 m / 0.1 / 0.01 / 35 brings none of the runs within 3 cm).
  mapstation::bench::PclSettings pcl_ndt;
  pcl_ndt.ndt_resolutions = {2.0, 1.0};
  pcl_ndt.ndt_step_size = 0.5;
  pcl_ndt.ndt_max_iterations = 100;
  pcl_ndt.ndt_transformation_epsilon = 1e-4;
  mapstation::bench::PclSettings pcl_icp;
  pcl_icp.correspondence_distances = plane.icp.correspondence_distances;

  std::printf("data=%s\nseeds=%d (perturbation directions per pair and guess)\nok=within 3 cm and 0.5 deg of the reference (hku: 10 cm, 1 deg)\n",
              data.c_str(), seeds);
  auto list = [](const std::vector<double>& v) {
    std::string s;
    for (double d : v) s += (s.empty() ? "" : ",") + std::to_string(d).substr(0, 4);
    return s;
  };
  std::printf("ours=voxel %.2f, ndt resolutions %s (target voxel %.2f, %d / %d neighbour cells coarse / finest, cells coarsened until they hold %.0f%% of "
              "the target), plane-icp distances %s, %d thread(s)\n",
              ndt.voxel_size, list(ndt.ndt.resolutions).c_str(), ndt.ndt.target_voxel_size, ndt.ndt.coarse_neighbour_cells, ndt.ndt.neighbour_cells,
              100.0 * ndt.ndt.min_cell_coverage,
              list(plane.icp.correspondence_distances).c_str(), threads);
  std::printf("pcl-ndt=%s\npcl-icp-normals,pcl-gicp=%s\n", pcl_ndt.describe().c_str(), pcl_icp.describe().c_str());
  for (const PairSet& s : sets) {
    for (const mt::RealPair& p : s.pairs) {
      std::printf("pair %-18s %-17s %6zu / %6zu points, %5.2f m, %5.1f deg apart\n", p.name.c_str(), s.name.c_str(),
                  p.source.size(), p.target.size(), p.distance_m, p.rotation_deg);
    }
  }
  if (pcl) {
    const mt::RealPair& k = sets[0].pairs[0];
    const mt::PoseError gt = mt::poseError(mt::kittiGroundTruth(), k.reference);
    std::printf("kitti reference (consensus) vs the KITTI GT: %.2f cm, %.3f deg\n", gt.cm, gt.deg);
    // The consensus: every method from identity, error against the recorded consensus pose.
    for (PclMethod m : {PclMethod::Gicp, PclMethod::IcpWithNormals}) {
      const mapstation::bench::PclRun r = mapstation::bench::runPcl(m, k.source, k.target, Pose3::Identity(), pcl_icp);
      const mt::PoseError e = mt::poseError(r.T_target_source, k.reference);
      const auto& M = r.T_target_source.matrix();
      std::printf("kitti from identity: %-16s %.2f cm %.3f deg from the consensus; T = [%.6f %.6f %.6f %.6f; %.6f %.6f "
                  "%.6f %.6f; %.6f %.6f %.6f %.6f]\n",
                  mapstation::bench::pclMethodName(m), e.cm, e.deg, M(0, 0), M(0, 1), M(0, 2), M(0, 3), M(1, 0), M(1, 1),
                  M(1, 2), M(1, 3), M(2, 0), M(2, 1), M(2, 2), M(2, 3));
    }
    const Outcome o = runOurs(k, Pose3::Identity(), plane);
    std::printf("kitti from identity: %-16s %.2f cm %.3f deg from the consensus\n", "ours-plane-icp", o.error.cm, o.error.deg);
  }
  if (pcl && sweep) pcl_ndt = sweepPclNdt(sets, pcl_ndt);

  std::vector<Method> methods;
  methods.push_back({"ours-ndt", [&](const mt::RealPair& p, const Pose3& g) { return runOurs(p, g, ndt); }});
  methods.push_back({"ours-plane-icp", [&](const mt::RealPair& p, const Pose3& g) { return runOurs(p, g, plane); }});
  if (pcl) {
    methods.push_back({"pcl-ndt", [&](const mt::RealPair& p, const Pose3& g) { return runPeer(p, g, PclMethod::Ndt, pcl_ndt); }});
    methods.push_back({"pcl-icp-normals", [&](const mt::RealPair& p, const Pose3& g) {
                         return runPeer(p, g, PclMethod::IcpWithNormals, pcl_icp);
                       }});
    methods.push_back({"pcl-gicp", [&](const mt::RealPair& p, const Pose3& g) { return runPeer(p, g, PclMethod::Gicp, pcl_icp); }});
  }
  runAll(sets, methods, seeds, rows);
  return 0;
}
