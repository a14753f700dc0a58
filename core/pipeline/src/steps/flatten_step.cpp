#include "flatten_step.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/point_deletions.hpp"
#include "sweep_fractions.hpp"

namespace mapstation::pipeline {
namespace {

using mapping::FlattenOptions;
using session::PoseSet;
using session::Session;

// nullopt = best pose.
std::optional<PoseSet> poseChoice(const std::string& name) {
  if (name == "best") return std::nullopt;
  if (const auto set = session::poseSetFromName(name)) return set;
  throw std::invalid_argument("flatten option poses must be best, initial, odometry, optimized or refined, not '" +
                              name + "'");
}

// The first grid/map_<n>.yaml of the session folder whose YAML, image and no-go mask are all new
// and that the session does not name already (its grid may be in memory only, not saved yet).
std::filesystem::path freshGridPath(const Session& session) {
  const std::filesystem::path& folder = session.folder;
  for (int n = 1;; ++n) {
    const std::filesystem::path yaml = folder / "grid" / ("map_" + std::to_string(n) + ".yaml");
    std::error_code ec;
    const bool taken = session.grid_map == session::pathRelativeTo(yaml, folder) || std::filesystem::exists(yaml, ec) ||
                       std::filesystem::exists(folder / "grid" / ("map_" + std::to_string(n) + ".pgm"), ec) ||
                       std::filesystem::exists(folder / "grid" / ("map_" + std::to_string(n) + ".nogo.png"), ec);
    if (!taken) return yaml;
  }
}

class FlattenStep : public Step {
 public:
  FlattenStep(FlattenOptions options, std::string poses, std::string output)
      : options_(options), poses_(std::move(poses)), output_(std::move(output)) {}

  std::string name() const override { return "flatten"; }
  nlohmann::json options() const override { return flattenStepOptionTable().write({options_, poses_, output_}); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    if (snapshot.folder.empty()) throw std::runtime_error("flatten: the session has no folder to write the grid into");
    const std::optional<PoseSet> choice = poseChoice(poses_);
    const auto poseOf = [&](const session::Scan& scan) { return choice ? scan.pose(*choice) : scan.bestPose(); };

    std::vector<std::size_t> used;
    std::vector<geometry::Pose3> poses;
    for (std::size_t i = 0; i < snapshot.scans.size(); ++i) {
      if (const auto pose = poseOf(snapshot.scans[i])) {
        used.push_back(i);
        poses.push_back(*pose);
      }
    }
    if (used.empty()) {
      throw std::runtime_error(snapshot.scans.empty() ? "flatten: the session has no scans"
                                                      : "flatten: no scan has a " + poses_ +
                                                            " pose; run the odometry first");
    }
    const std::filesystem::path output = output_.empty()   ? freshGridPath(snapshot)
                                         : std::filesystem::path(output_).is_absolute() ? std::filesystem::path(output_)
                                                                                        : snapshot.folder / output_;
    if (!snapshot.grid_map.empty() &&
        std::filesystem::weakly_canonical(snapshot.resolve(snapshot.grid_map)) == std::filesystem::weakly_canonical(output)) {
      throw std::runtime_error("flatten: " + output.string() + " is the session's current grid map; choose another output");
    }

    mapping::Flattener flattener(options_, mapping::Flattener::areaFor(poses, options_));
    double read_seconds = 0.0;
    std::size_t dropped = 0, deskewed = 0, deleted = 0;
    for (std::size_t j = 0; j < used.size(); ++j) {
      throwIfCancelled(progress);
      const session::Scan& scan = snapshot.scans[used[j]];
      progress.report(0.9 * j / used.size(), "scan " + std::to_string(j + 1) + " of " + std::to_string(used.size()));
      const auto read_start = Clock::now();
      io::ReadReport report;
      std::size_t deleted_here = 0;  // the operator's crop edits of this scan
      const geometry::PointCloud cloud = session::readScanCloud(snapshot, scan, &report, &deleted_here);
      deleted += deleted_here;
      read_seconds += std::chrono::duration<double>(Clock::now() - read_start).count();
      dropped += report.dropped_non_finite;

      mapping::FlattenScan input;
      input.points = &cloud.points;
      input.pose_end = poses[j];
      // The sweep starts at the previous scan's pose when the scans are consecutive in time.
      const session::Scan* previous = j > 0 ? &snapshot.scans[used[j - 1]] : nullptr;
      input.pose_begin = sweepFollows(scan, previous) ? poses[j - 1] : poses[j];
      input.fraction = sweepFractions(scan, previous, cloud);
      if (!input.fraction.empty()) ++deskewed;
      flattener.addScan(input);
    }
    progress.report(0.9, "classifying cells");
    mapping::FlattenResult result = flattener.finish();
    if (!result.converged) throw std::runtime_error("flatten: " + result.message);

    progress.report(1.0, "flatten done");

    // The grid is the Command's: saving the session writes it (no mask: a fresh map has no zones).
    auto grid = std::make_shared<mapping::GridLayers>();
    grid->grid = result.grid;
    session::SessionPatch patch;
    patch.grid_map = session::pathRelativeTo(output, snapshot.folder);
    patch.grid_data = std::move(grid);
    StepResult out;
    out.command = session::makePatchCommand("flatten", std::move(patch));
    char text[200];
    std::snprintf(text, sizeof text, "%d x %d cells at %.3g m, %.1f m2 free, %zu occupied cells, from %zu scans",
                  result.grid.width, result.grid.height, result.grid.resolution, result.freeArea(), result.occupied,
                  used.size());
    out.summary.text = std::string(text) + " -> " + session::pathRelativeTo(output, snapshot.folder) +
                       (used.size() < snapshot.scans.size()
                            ? "; " + std::to_string(snapshot.scans.size() - used.size()) + " scans without a pose skipped"
                            : "");
    out.summary.figures = {
        {"grid", session::pathRelativeTo(output, snapshot.folder)},
        {"width", result.grid.width},
        {"height", result.grid.height},
        {"resolution", result.grid.resolution},
        {"free_area_m2", result.freeArea()},
        {"occupied_cells", result.occupied},
        {"free_cells", result.free},
        {"unknown_cells", result.unknown},
        {"scans", used.size()},
        {"scans_without_pose", snapshot.scans.size() - used.size()},
        {"deskewed_scans", deskewed},
        {"points", result.points_used},
        {"points_out_of_range", result.points_out_of_range},
        {"dropped_non_finite_points", dropped},
        {"deleted_points", deleted},
        {"voxels", result.voxels},
        {"rays", result.rays},
        {"floor_cells_grown", result.floor_cells_grown},
        {"floor_cells_inherited", result.floor_cells_inherited},
        {"seconds", std::chrono::duration<double>(Clock::now() - start).count()},
    };
    out.summary.timings = {{"read scans", read_seconds},
                           {"accumulate", result.seconds_accumulate},
                           {"classify", result.seconds_classify}};
    return out;
  }

 private:
  FlattenOptions options_;
  std::string poses_, output_;
};

}  // namespace

const options::OptionTable<FlattenStepOptions>& flattenStepOptionTable() {
  using options::option;
  using options::Range;
  using O = FlattenStepOptions;
  static const options::OptionTable<O> table = [] {
    options::OptionTable<O> t("flatten", O{});
#define MS_AT(member) [](O& o) -> auto& { return o.member; }
    t.add(option("resolution", "cell size", "m", Range::positive()), MS_AT(flatten.resolution));
    t.add(option("min_height", "lowest height above the floor that blocks the robot", "m", Range::positive()),
          MS_AT(flatten.min_height));
    t.add(option("max_height", "highest height above the floor that blocks the robot", "m", Range::positive()),
          MS_AT(flatten.max_height));
    t.add(option("floor_cell", "cell of the floor height field (>= resolution)", "m", Range::positive()),
          MS_AT(flatten.floor_cell));
    t.add(option("max_floor_slope_deg", "steepest floor the growth follows", "deg", Range::between(0, 80)),
          MS_AT(flatten.max_floor_slope_deg))
        .range.max_exclusive = true;
    t.add(option("floor_step_tolerance", "height step allowed between floor cells besides the slope", "m",
                 Range::atLeast(0)),
          MS_AT(flatten.floor_step_tolerance));
    t.add(option("floor_tolerance", "|height above floor| that counts as floor (<= min_height)", "m",
                 Range::positive()),
          MS_AT(flatten.floor_tolerance));
    t.add(option("min_floor_points", "points a height level needs to be a floor candidate", "", Range::atLeast(1)),
          MS_AT(flatten.min_floor_points));
    t.add(option("min_obstacle_points", "points in the band that make a cell occupied", "", Range::atLeast(1)),
          MS_AT(flatten.min_obstacle_points));
    t.add(option("min_range", "closer points are dropped (the robot, its carrier)", "m", Range::atLeast(0)),
          MS_AT(flatten.min_range));
    t.add(option("max_range", "farther points are dropped", "m", Range::positive()), MS_AT(flatten.max_range));
    t.add(option("trace_rays", "mark the cells rays cross as free"), MS_AT(flatten.trace_rays));
    t.add(option("ray_max_height", "only rays this low above the floor prove a cell free", "m", Range::positive()),
          MS_AT(flatten.ray_max_height));
    t.add(option("ray_voxel_cells", "ray end points de-duplicated on voxels of this many cells", "",
                 Range::atLeast(1)),
          MS_AT(flatten.ray_voxel_cells));
    t.add(option("deskew", "place each point by the pose at its own time"), MS_AT(flatten.deskew));
    t.add(option("margin_cells", "unknown cells kept around what was observed", "", Range::atLeast(0)),
          MS_AT(flatten.margin_cells));
    t.add(options::choice("poses", "the pose set that places the scans (best: refined, else optimized, odometry, initial)",
                          {"best", "initial", "odometry", "optimized", "refined"}),
          MS_AT(poses));
    t.add(option("output", "the grid's YAML, absolute or relative to the session folder (empty: a new "
                           "grid/map_<n>.yaml)"),
          MS_AT(output));
#undef MS_AT
    return t;
  }();
  return table;
}

FlattenStepOptions flattenStepOptionsFromJson(const nlohmann::json& options) {
  FlattenStepOptions o = flattenStepOptionTable().read(options);
  if (const std::string problem = o.flatten.validate(); !problem.empty()) {
    throw std::invalid_argument("flatten options: " + problem);
  }
  return o;
}

FlattenOptions flattenOptionsFromJson(const nlohmann::json& options) { return flattenStepOptionsFromJson(options).flatten; }

std::unique_ptr<Step> makeFlattenStep(const nlohmann::json& options) {
  FlattenStepOptions o = flattenStepOptionsFromJson(options);
  return std::make_unique<FlattenStep>(o.flatten, o.poses, o.output);
}

}  // namespace mapstation::pipeline
