// planning_bench: the four coverage planners of issue 8 on every map of shared/data/gridmaps.
//   (a) global-greedy   BCD along one global direction, greedy nearest cell
//   (b) one-direction   best single direction per cell, E-GTSP order (Bähnemann's one_dir)
//   (c) full            ours: best decomposition, every sweepable direction per cell, E-GTSP
//   (d) naive-lanes     lanes along the better map axis, greedy nearest lane
// Every planner ends with the same fill-in runs up to the same coverage target, so the times are
// compared at full coverage. Prints the configuration, one row per map and planner, and the means.
// usage: planning_bench [GRIDMAPS_DIR] [--generations N] [--time-limit S] [--radius R] [--only NAME] [--seed N]
//                       [--diagnose]   (instead: where the time goes, full vs naive-lanes, plan_time_breakdown.hpp)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "plan_time_breakdown.hpp"

namespace fs = std::filesystem;
using namespace mapstation;

namespace {

bool isExtraLayer(const std::string& stem) {
  for (const char* suffix : {"_furnitures", "_nogo", "_keepout", "_gt_segmentation"}) {
    const std::string s(suffix);
    if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path root = MAPSTATION_GRIDMAPS_DIR;
  double time_limit = 0.0, radius = 0.25;
  int generations = planning::CoveragePlanOptions{}.tour_generations;
  std::uint64_t seed = 1;
  std::string only;
  bool diagnose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--time-limit" || a == "--budget") && i + 1 < argc) time_limit = std::stod(argv[++i]);
    else if (a == "--generations" && i + 1 < argc) generations = std::stoi(argv[++i]);
    else if (a == "--radius" && i + 1 < argc) radius = std::stod(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--diagnose") diagnose = true;
    else root = a;
  }
  if (!fs::is_directory(root)) {
    std::cerr << "planning_bench: no grid maps at " << root << "\n";
    return 1;
  }
  std::vector<fs::path> yamls;
  for (const auto& dir : fs::directory_iterator(root)) {
    if (!dir.is_directory()) continue;
    if (!only.empty() && dir.path().filename().string().find(only) == std::string::npos) continue;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      if (f.path().extension() == ".yaml" && !isExtraLayer(f.path().stem().string())) yamls.push_back(f.path());
    }
  }
  std::sort(yamls.begin(), yamls.end());

  planning::CoveragePlanOptions base;
  base.radius = radius;
  base.seed = seed;
  base.time_limit_s = time_limit;
  base.tour_generations = generations;
  std::cout << "maps=" << yamls.size() << "\nradius_m=" << base.radius << "\nvmax_mps=" << base.limits.v_max
            << "\namax_mps2=" << base.limits.a_max << "\nsharp_turn_deg=" << base.limits.sharp_turn_deg
            << "\noverlap=" << base.overlap << "\nseed=" << base.seed << "\ntour_generations=" << generations << "\ntime_limit_s=" << time_limit
            << "\ncoverage_target=" << base.coverage_target << "\nstart=none (each planner picks its own)"
            << "\nthreads=1\nnote=timings measured on a shared 2-core machine while other builds ran\n\n";

  if (diagnose) {
    planning::bench::printBreakdownHeader();
    for (const auto& yaml : yamls) {
      const std::string name = yaml.parent_path().filename().string();
      io::GridLoadOptions load;
      load.gray205_as_unknown = io::unknownGrayCountsAsFree(io::readGridMapYaml(yaml));
      const geometry::OccupancyGrid grid = io::readGridMap(yaml, nullptr, load);
      for (auto v : {planning::PlannerVariant::Full, planning::PlannerVariant::NaiveLanes}) {
        planning::CoveragePlanOptions o = base;
        o.variant = v;
        planning::bench::printBreakdown(name, planning::planCoverage(grid, {}, o));
      }
      std::fflush(stdout);
    }
    return 0;
  }
  const std::vector<planning::PlannerVariant> variants = {
      planning::PlannerVariant::GlobalGreedy, planning::PlannerVariant::OneDirection, planning::PlannerVariant::Full,
      planning::PlannerVariant::NaiveLanes};
  const char* tags[] = {"a", "b", "c", "d"};
  std::printf("%-26s %8s %5s | %9s %9s %9s %9s | %6s %6s %6s | %6s %6s | %5s %4s %7s %7s\n", "map", "reach_m2", "cells",
              "a_time_s", "b_time_s", "c_time_s", "d_time_s", "c/b", "c/a", "c/d", "cov_c%", "covmin%", "coll", "fill",
              "c_run_s", "s/1000m2");
  double sum_cb = 0, sum_ca = 0, worst_cd = 0, min_cov = 1.0, sum_rate = 0;
  std::size_t total_coll = 0, n = 0;
  std::map<std::string, double> sum_time;
  for (const auto& yaml : yamls) {
    const std::string name = yaml.parent_path().filename().string();
    geometry::OccupancyGrid grid;
    try {
      io::GridLoadOptions load;
      load.gray205_as_unknown = io::unknownGrayCountsAsFree(io::readGridMapYaml(yaml));
      grid = io::readGridMap(yaml, nullptr, load);
    } catch (const std::exception& e) {
      std::printf("%-26s cannot be read: %s\n", name.c_str(), e.what());
      continue;
    }
    double times[4] = {0, 0, 0, 0};
    double cov_c = 0, cov_min = 1.0, run_c = 0, reach = 0;
    std::size_t coll = 0;
    int cells = 0, fill = 0;
    bool ok = true;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      planning::CoveragePlanOptions o = base;
      o.variant = variants[v];
      try {
        const planning::CoveragePlan plan = planning::planCoverage(grid, {}, o);
        times[v] = plan.coverage_time_s;
        cov_min = std::min(cov_min, plan.covered_fraction);
        coll += plan.collisions;
        if (o.variant == planning::PlannerVariant::Full) {
          cov_c = plan.covered_fraction, run_c = plan.runtime_s, cells = plan.decomposition.cell_count;
          reach = plan.reachable_area_m2, fill = plan.fill_in_runs;
        }
        sum_time[tags[v]] += plan.coverage_time_s;
      } catch (const std::exception& e) {
        std::printf("%-26s planner %s failed: %s\n", name.c_str(), tags[v], e.what());
        ok = false;
      }
    }
    if (!ok) continue;
    const double rate = run_c / (reach / 1000.0);
    std::printf("%-26s %8.1f %5d | %9.0f %9.0f %9.0f %9.0f | %6.3f %6.3f %6.3f | %6.2f %6.2f | %5zu %4d %7.2f %7.2f\n",
                name.c_str(), reach, cells, times[0], times[1], times[2], times[3], times[2] / times[1],
                times[2] / times[0], times[2] / times[3], 100 * cov_c, 100 * cov_min, coll, fill, run_c, rate);
    std::fflush(stdout);
    sum_cb += times[2] / times[1];
    sum_ca += times[2] / times[0];
    worst_cd = std::max(worst_cd, times[2] / times[3]);
    min_cov = std::min(min_cov, cov_min);
    total_coll += coll;
    sum_rate += rate;
    ++n;
  }
  if (n == 0) return 1;
  std::printf("\nmeans over %zu maps: time a %.0f s, b %.0f s, c %.0f s, d %.0f s\n", n, sum_time["a"] / n,
              sum_time["b"] / n, sum_time["c"] / n, sum_time["d"] / n);
  std::printf("c vs b: %.1f %% less time on average (goal >= 6 %%)\n", 100.0 * (1.0 - sum_cb / n));
  std::printf("c vs a: %.1f %% less time on average (goal >= 15 %%)\n", 100.0 * (1.0 - sum_ca / n));
  std::printf("c vs d: worst map %.3f x (goal <= 0.85 on every map)\n", worst_cd);
  std::printf("coverage: lowest %.2f %% (goal >= 99 %%); collisions: %zu (goal 0)\n", 100.0 * min_cov, total_coll);
  std::printf("runtime of c: %.2f s per 1000 m2 on average (goal <= 1 s at 0.05 m, 1 core)\n", sum_rate / n);
  return 0;
}
