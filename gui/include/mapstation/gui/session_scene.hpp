#pragma once
// Turns a Session (plus the display clouds and the grid/plan files it names) into a Scene for one
// of the views. Pure data work, no GL: the same scene feeds the window, --screenshot and tests.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/gui/display_clouds.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

enum class View { Map, Graph, Loops, Grid, Plan };
const char* viewName(View view);  // "map", "graph", "loops", "grid", "plan"
std::optional<View> viewFromName(const std::string& name);

// Colours of the line kinds, shared by the views, the legend and the pixel tests.
namespace palette {
constexpr Rgba kTrajectory = {255, 255, 255, 255};
constexpr Rgba kOdometryEdge = {90, 150, 255, 255};
constexpr Rgba kAcceptedLoop = {40, 220, 60, 255};
constexpr Rgba kProposedLoop = {255, 200, 0, 255};
constexpr Rgba kRejectedLoop = {230, 40, 40, 255};
constexpr Rgba kSuspectEdge = {240, 60, 240, 255};
constexpr Rgba kVertex = {255, 255, 255, 255};
constexpr Rgba kPlan = {255, 120, 0, 255};
constexpr Rgba kSelectionFrom = {255, 60, 200, 255};  // the two scans of the selected loop:
constexpr Rgba kSelectionTo = {0, 230, 255, 255};     // magenta and cyan, apart from any ramp colour
constexpr Rgba kDimmedPoints = {110, 110, 115, 255};
constexpr Rgba kOccupied = {20, 20, 24, 255};
constexpr Rgba kFree = {235, 235, 235, 255};
constexpr Rgba kUnknown = {120, 120, 128, 255};
constexpr Rgba kBeforeTrajectory = {170, 110, 255, 255};  // ghost: the poses before the last optimisation
constexpr Rgba kPlanAhead = {140, 80, 30, 255};           // the plan still to drive (animation)
constexpr Rgba kRobot = {0, 255, 170, 255};               // the animated robot and its footprint
}  // namespace palette

Rgba edgeKindColor(const std::string& kind);  // odometry, suspect, anything else = accepted loop
Rgba loopStatusColor(session::LoopStatus status);

// The session's grid map and plan as the scene draws them. The grid is a copy of the session's
// (Session::grid_data; read from its files when the session holds none), taken when another grid
// comes (a read, a flatten result, undo, the copy a grid edit makes of a grid a snapshot shares),
// not at each edit: the map editor's view layer draws the edits (MapEditor::updateViewLayer).
// `grid_revision` moves with each copy (a number from nextGridLayerRevision()). The plan is
// parsed from the session's plan (in memory or its CSV) when revisions.plan moves.
struct SessionFiles {
  std::optional<geometry::OccupancyGrid> grid;
  std::string grid_error;  // why the grid could not be read ("" when fine or absent)
  std::vector<Eigen::Vector3d> plan;  // waypoints (z 0 when the CSV has none)
  std::string plan_error;
  std::uint64_t grid_revision = ~0ull, plan_revision = ~0ull;
  std::string grid_file, plan_file;  // as last read
  // Which grid was copied: the session's grid object and revision (compared, never dereferenced).
  const void* grid_source = nullptr;
  std::uint64_t grid_source_revision = ~0ull;
  // The plan's report (the .json the plan step writes beside the CSV; null when absent): its
  // options give the kinematic limits and radius the plan was timed with.
  nlohmann::json plan_report;

  void refresh(const session::Session& session);
};

// Reads a plan CSV: a header naming x and y (and optionally z) columns, or bare numbers with x, y
// first. Throws io::IoError naming the file and line.
std::vector<Eigen::Vector3d> readPlanCsv(const std::filesystem::path& file);
// The same from the CSV's text; `file` names it in errors.
std::vector<Eigen::Vector3d> parsePlanCsv(const std::string& text, const std::filesystem::path& file);

// Revisions for grid layers (GridLayer::revision), from one counter for the session scene's
// layers and the map editor's: the renderer keeps one grid texture for both, so no two layers
// may ever carry the same number.
std::uint64_t nextGridLayerRevision();

struct SceneOptions {
  View view = View::Map;
  PointColoring coloring = PointColoring::Height;
  std::optional<session::LoopId> selected_loop;  // its two scans in contrasting colours
  std::vector<session::ScanId> marked_scans;     // e.g. the first pick of "Add loop"
  std::optional<session::ScanId> selected_scan;
  std::size_t point_budget = 0;  // 0: every point
  float point_size = 2.0f;
  bool show_points = true;
  // Cut points higher than this above the highest scan pose (the ceiling); <= 0 keeps them all.
  float clip_above_track = 1.2f;
  // Scan positions before the last pose-graph/refine run: drawn as a ghost trajectory when
  // show_before is set, and used as the reference of PointColoring::Correction.
  std::shared_ptr<const std::map<session::ScanId, Eigen::Vector3d>> before;
  bool show_before = false;
  // The animated plan: the robot marker (disc, heading triangle, footprint), the plan driven so
  // far bright and the rest dim.
  struct Robot {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    double heading = 0.0;   // rad
    double radius = 0.25;   // coverage footprint, m
    std::size_t segment = 0;  // between plan vertices segment and segment + 1
  };
  std::optional<Robot> robot;
  // Per-scan show / hide (#18): these scans' points are left out (the colour ranges and the
  // ceiling cut stay those of the whole map).
  std::set<session::ScanId> hidden_scans;
};

Scene buildScene(const session::Session& session, const DisplayCloudCache& clouds, const SessionFiles& files,
                 const SceneOptions& options);

// buildScene behind a cache: the scene is rebuilt only when a session revision, the display
// clouds, the grid/plan files or the options move (the grid's RGBA cells only when the grid
// does); the animated robot and plan split are replaced every frame without touching the rest.
class SceneCache {
 public:
  const Scene& update(const session::Session& session, const DisplayCloudCache& clouds, const SessionFiles& files,
                      const SceneOptions& options);
  std::uint64_t builds() const { return builds_; }        // full rebuilds so far
  std::uint64_t gridBuilds() const { return grid_builds_; }
  void clear();

 private:
  struct Key;
  std::shared_ptr<Key> key_;
  Scene scene_;
  std::size_t static_lines_ = 0;
  std::optional<GridLayer> grid_;
  std::uint64_t grid_revision_ = ~0ull, overlay_revision_ = 0, last_robot_build_ = 0;
  std::optional<SceneOptions::Robot> last_robot_;
  std::string grid_file_;
  bool grid_map_view_ = false;
  std::uint64_t builds_ = 0, grid_builds_ = 0;
};

// "" when the view has something to draw, else why not ("the session has no grid map yet (run
// the flatten step)").
std::string emptyViewReason(const session::Session& session, const SessionFiles& files, View view);

// Size of each scan's last correction: |translation(best pose) - translation(odometry)|, or
// against `before` (the positions before the last optimisation) when it has the scan.
double correctionSize(const session::Scan& scan,
                      const std::map<session::ScanId, Eigen::Vector3d>* before = nullptr);

}  // namespace mapstation::gui
