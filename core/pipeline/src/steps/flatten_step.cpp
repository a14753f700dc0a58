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
#include "sweep_fractions.hpp"

namespace mapstation::pipeline {
namespace {

using mapping::FlattenOptions;
using session::PoseSet;
using session::Session;

// The user-settable fields: name, and a reader that checks the JSON type.
struct Field {
  const char* name;
  void (*read)(FlattenOptions&, const nlohmann::json&);
  nlohmann::json (*write)(const FlattenOptions&);
};

template <typename T>
T typed(const char* name, const nlohmann::json& v) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) throw std::invalid_argument(std::string("flatten option ") + name + " must be true or false");
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) throw std::invalid_argument(std::string("flatten option ") + name + " must be an integer");
  } else {
    if (!v.is_number()) throw std::invalid_argument(std::string("flatten option ") + name + " must be a number");
  }
  return v.get<T>();
}

#define MAPSTATION_FLATTEN_FIELD(member)                                                                   \
  Field {                                                                                                  \
    #member, [](FlattenOptions& o, const nlohmann::json& v) { o.member = typed<decltype(o.member)>(#member, v); }, \
        [](const FlattenOptions& o) { return nlohmann::json(o.member); }                                   \
  }

const std::vector<Field>& fields() {
  static const std::vector<Field> all = {
      MAPSTATION_FLATTEN_FIELD(resolution),          MAPSTATION_FLATTEN_FIELD(min_height),
      MAPSTATION_FLATTEN_FIELD(max_height),          MAPSTATION_FLATTEN_FIELD(floor_cell),
      MAPSTATION_FLATTEN_FIELD(max_floor_slope_deg), MAPSTATION_FLATTEN_FIELD(floor_step_tolerance),
      MAPSTATION_FLATTEN_FIELD(floor_tolerance),     MAPSTATION_FLATTEN_FIELD(min_floor_points),
      MAPSTATION_FLATTEN_FIELD(min_obstacle_points), MAPSTATION_FLATTEN_FIELD(min_range),
      MAPSTATION_FLATTEN_FIELD(max_range),           MAPSTATION_FLATTEN_FIELD(trace_rays),
      MAPSTATION_FLATTEN_FIELD(ray_max_height),
      MAPSTATION_FLATTEN_FIELD(ray_voxel_cells),     MAPSTATION_FLATTEN_FIELD(deskew),
      MAPSTATION_FLATTEN_FIELD(margin_cells),
  };
  return all;
}
#undef MAPSTATION_FLATTEN_FIELD

std::string stringOption(const nlohmann::json& options, const char* key, const std::string& fallback) {
  if (!options.is_object() || !options.contains(key)) return fallback;
  if (!options[key].is_string()) throw std::invalid_argument(std::string("flatten option ") + key + " must be a string");
  return options[key].get<std::string>();
}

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
  nlohmann::json options() const override {
    nlohmann::json json = nlohmann::json::object();
    for (const Field& f : fields()) json[f.name] = f.write(options_);
    json["poses"] = poses_;
    json["output"] = output_;
    return json;
  }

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
    std::size_t dropped = 0, deskewed = 0;
    for (std::size_t j = 0; j < used.size(); ++j) {
      throwIfCancelled(progress);
      const session::Scan& scan = snapshot.scans[used[j]];
      progress.report(0.9 * j / used.size(), "scan " + std::to_string(j + 1) + " of " + std::to_string(used.size()));
      const auto read_start = Clock::now();
      io::ReadReport report;
      const geometry::PointCloud cloud = io::readPointCloud(snapshot.resolve(scan.file), &report);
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

FlattenOptions flattenOptionsFromJson(const nlohmann::json& options) {
  if (!options.is_null() && !options.is_object()) throw std::invalid_argument("flatten options must be a JSON object");
  FlattenOptions o;
  if (options.is_object()) {
    for (const auto& [key, value] : options.items()) {
      if (key == "poses" || key == "output") continue;
      const auto& all = fields();
      const auto it = std::find_if(all.begin(), all.end(), [&](const Field& f) { return key == f.name; });
      if (it == all.end()) throw std::invalid_argument("unknown flatten option '" + key + "'");
      it->read(o, value);
    }
  }
  if (const std::string problem = o.validate(); !problem.empty()) throw std::invalid_argument("flatten options: " + problem);
  return o;
}

std::unique_ptr<Step> makeFlattenStep(const nlohmann::json& options) {
  const std::string poses = stringOption(options, "poses", "best");
  poseChoice(poses);  // validates
  return std::make_unique<FlattenStep>(flattenOptionsFromJson(options), poses, stringOption(options, "output", ""));
}

}  // namespace mapstation::pipeline
