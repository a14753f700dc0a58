#pragma once
// Whether the session's plan still fits its grid. The plan step records which grid it planned on
// (gridFingerprint, kept in the plan's JSON report as "grid_fingerprint", so it survives save and
// reopen); a grid edited since (an obstacle painted, a no-go zone) makes the plan stale, and its
// collisions are counted again against the grid as it is now (planning::checkPath, the same test
// the planner reports), instead of trusting the "collisions" the report was written with.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {

// The report key the plan step writes the fingerprint under.
constexpr const char* kPlanGridFingerprintKey = "grid_fingerprint";

// "fnv1a64:<16 hex digits>" over the grid's size, resolution and origin (rounded to what the
// map_server YAML keeps: 1e-6 m/cell, 1e-4 m, 1e-6 rad), its cells and the positions of its no-go
// cells (an empty mask and an all-allowed one are the same grid). Equal for a grid saved and read
// back.
std::string gridFingerprint(const mapping::GridLayers& layers);

struct PlanStaleness {
  bool has_plan = false;  // the session names a plan and a grid (else nothing below is set)
  std::string error;      // why the check could not be made ("" when it was)
  // The grid the plan was made from, as recorded ("" for a plan made before the fingerprint was
  // recorded: its staleness is unknown, its collisions are still recounted).
  std::string made_from;
  std::string current;     // gridFingerprint of the session's grid now
  bool stale = false;      // made_from known and != current
  std::optional<std::size_t> reported_collisions;  // what the report says
  std::size_t collisions = 0;   // path segments in collision with the current grid
  double min_clearance_m = 0.0;
  // "stale: made from another grid (fnv1a64:...), 3 collisions with the current grid (its report
  // said 0)", "up to date: 0 collisions with the current grid", ...
  std::string summary() const;
};

// The plan's collisions against `layers`: the path (map frame metres), the disc radius from the
// report's options (else the planner's default), the fingerprint recorded in the report.
PlanStaleness checkPlanAgainstGrid(const std::vector<Eigen::Vector2d>& path_world, const nlohmann::json& report,
                                   const mapping::GridLayers& layers);
// The same for the session's plan and grid (in memory, else read from their files). Never throws:
// a part that cannot be read is named in `error`.
PlanStaleness checkSessionPlan(const Session& session);

// The x, y columns of a plan CSV (a header naming x and y, or bare numbers with x, y first).
// IoError naming `file` and the line.
std::vector<Eigen::Vector2d> planPathFromCsv(const std::string& csv, const std::filesystem::path& file);

}  // namespace mapstation::session
