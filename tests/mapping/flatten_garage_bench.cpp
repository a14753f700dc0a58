// Flatten on the simulated garage (ground-truth poses), several configurations in one run,
// each scored against the world file; writes a picture of the default grid.
//   flatten_garage_bench [--duration 60] [--png /tmp/flatten_garage.png]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "garage_truth.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/mapping/grid_render.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/session.hpp"

namespace ms = mapstation;

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  double duration = 60.0;
  std::string png = "/tmp/flatten_garage.png";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--duration") duration = std::atof(argv[i + 1]);
    else if (flag == "--png") png = argv[i + 1];
    else {
      std::cerr << "usage: flatten_garage_bench [--duration 60] [--png FILE]\n";
      return 2;
    }
  }
  const auto session_dir = ms::test::garageSessionWithTruePoses(duration);
  const ms::session::Session s = ms::session::loadSession(session_dir);
  const auto world = ms::test::loadGarageWorld();
  const auto out_dir = std::filesystem::temp_directory_path() / "mapstation_flatten_bench";
  std::filesystem::create_directories(out_dir);

  std::printf("scenario=garage\nsensor=avia\nduration_s=%g\nscans=%zu\nposes=ground truth\nsession=%s\n", duration,
              s.scans.size(), session_dir.c_str());
  std::printf("truth=cell centre blocked when a vertical segment floor+0.1..floor+1.8 m meets a world primitive\n");
  std::printf("note=timings on a shared 2-core machine (other builds running)\n\n");

  struct Variant {
    const char* name;
    nlohmann::json options;
  };
  const Variant variants[] = {
      {"grown floor + rays (default)", nlohmann::json::object()},
      {"grown floor, no rays", {{"trace_rays", false}}},
      {"flat floor (no slope), rays", {{"max_floor_slope_deg", 0.0}, {"floor_step_tolerance", 0.03}}},
      {"0.03 m cells (seed), rays", {{"resolution", 0.03}}},
  };
  const Eigen::AlignedBox2d ramp(Eigen::Vector2d(0.0, 25.2), Eigen::Vector2d(13.0, 30.0));
  // Two spaces between columns, so the table reads as columns (scripts/bench_tools/text_tables.py).
  std::printf("%-30s  %8s  %8s  %8s  %9s  %9s  %9s  %9s  %10s  %9s  %11s\n", "method", "total_s", "read_s", "accum_s",
              "classify", "free_m2", "true_m2", "false_fr", "false_occ", "ramp_free", "ramp_true");
  std::string default_score;
  for (const Variant& v : variants) {
    nlohmann::json options = v.options;
    const std::string name = std::string("garage_") + std::to_string(&v - variants) + ".yaml";
    options["output"] = (out_dir / name).string();
    const auto start = std::chrono::steady_clock::now();
    auto step = ms::pipeline::StepRegistry::standard().create("flatten", options);
    ms::pipeline::Progress progress;
    const auto result = step->run(s, progress);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ms::session::Session applied = s;  // the grid is the command's
    result.command->apply(applied);
    const ms::geometry::OccupancyGrid grid = applied.grid_data->grid;
    const auto score = ms::test::scoreGarage(grid, world);
    const auto ramp_score = ms::test::scoreGarage(grid, world, 0.1, 1.8, ramp);
    double read = 0, accumulate = 0, classify = 0;
    for (const auto& t : result.summary.timings) {
      if (t.phase == "read scans") read = t.seconds;
      if (t.phase == "accumulate") accumulate = t.seconds;
      if (t.phase == "classify") classify = t.seconds;
    }
    std::printf("%-30s  %8.2f  %8.2f  %8.2f  %9.2f  %9.1f  %9.1f  %9.2f  %10.2f  %9.1f  %11.1f\n", v.name, total, read,
                accumulate, classify, score.free_area, score.true_free_area, score.false_free, score.false_occupied,
                ramp_score.free_area, ramp_score.true_free_area);
    if (&v == variants) {
      ms::mapping::GridLayers layers;
      layers.grid = grid;
      ms::mapping::GridRenderOptions render;
      render.scale = 2;
      for (const auto& scan : s.scans) {
        if (scan.initial) render.path.push_back(scan.initial->translation().head<2>());
      }
      ms::mapping::writeGridPng(png, layers, render);
      default_score = score.text();
    }
  }
  std::printf("\ndefault (first row): %s\n", default_score.c_str());
  std::printf("picture: %s\n", png.c_str());
  return 0;
}
