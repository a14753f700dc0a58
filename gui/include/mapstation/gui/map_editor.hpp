#pragma once
// The grid map editor of the 3D view: mouse input turned into core/mapping edits of the session's
// grid (Session::grid_data, which the session owns and saves), and the overlays (no-go tint,
// polygon in progress, brush ring). The editor keeps only the stroke in progress: it shows live
// while the button is held, without touching the grid, and becomes ONE session Command on mouse
// up (session::makeGridEditCommand), so Ctrl+Z undoes a stroke, a polygon or a loop edit through
// the same history.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "mapstation/gui/camera.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

// Where the ray through pixel (px, py) (top-left origin, framebuffer pixels) meets the plane
// z = `z`, in world x, y (the grid's map frame); nullopt when the ray misses it.
std::optional<Eigen::Vector2d> cursorOnPlane(const OrbitCamera& camera, int width, int height, float px, float py, double z);
// The pixel (top-left origin) a world point is drawn at.
Eigen::Vector2f worldToPixels(const OrbitCamera& camera, int width, int height, const Eigen::Vector3f& world);

// The no-go tint drawn over the grid.
constexpr Rgba kNoGoColor = {215, 45, 45, 255};

class MapEditor {
 public:
  // Follows the session's grid: reads the map the session names into it when it is not in memory
  // yet (session::loadGrid; a failure is logged once per map and revision), and notices a grid
  // replaced or changed by anything (a flatten run, undo, another session). Log lines into `state`.
  void sync(session::Session& session, PanelState& state);
  void reset();  // a new session: forget the stroke, the polygon and what was seen
  // (grid() keeps naming the grid of the session last synced: GuiApp keeps one Session object.)
  // The grid being edited: the session's, as of the last sync (null without one).
  const mapping::GridLayers* grid() const;
  // The grid content version: moves with every change of the cells or the no-go mask (a read,
  // a command, undo, redo, live painting, a stroke reverted) and never repeats for one editor.
  std::uint64_t displayRevision() const { return display_serial_; }
  std::uint64_t loads() const { return loads_; }  // grids taken up so far (read or replaced)

  // The mouse and keys of this frame. Brush strokes and polygons become commands pushed onto
  // `stack` (their apply bumps session.revisions.grid). Right/middle drag pans, the wheel zooms.
  void handleInput(session::Session& session, session::CommandStack& stack, OrbitCamera& camera, int width, int height,
                   PanelState& state, bool mouse_captured, bool keyboard_captured);
  bool stroking() const { return stroking_; }
  // Reverts the cells of the stroke in progress (undo/redo or a reload mid-stroke).
  void cancelStroke();
  // Fills the polygon in progress as no-go (>= 3 vertices), one command; false when too few.
  bool closePolygon(session::Session& session, session::CommandStack& stack, PanelState& state);
  const mapping::Polygon2& polygon() const { return polygon_; }

  // The grid quad's height in the scene drawn (the plane the cursor is unprojected onto).
  void observe(const Scene& scene) {
    if (scene.grid) grid_z_ = scene.grid->z;
  }
  double gridZ() const { return grid_z_; }
  // Whether decorate() adds anything: a polygon in progress, a brush under the mouse.
  bool decorates(const PanelState& state) const;
  // The polygon in progress and the brush ring, as line layers on top.
  void decorate(Scene& scene, const PanelState& state);
  std::size_t nogoCells() const;  // counted once per read or command, kept up to date while painting

  // The grid as the 3D view draws it, in `layer`, which the caller keeps between frames (GuiApp:
  // in the scene it renders): the session grid's cells, the stroke in progress over them, in the session scene's colours (unknown cells
  // see-through in the Map view) with the no-go tint. Recoloured whole after a read, a command
  // (stroke committed, undo, redo) or a change of `map_view`; while a stroke paints, only its
  // cells. The placement (origin, resolution, z) is `placed`'s, the session scene's layer.
  // layer.revision moves exactly when its cells change, so the renderer uploads on it alone.
  // False, `layer` untouched, without a grid or when `placed` has another size.
  bool updateViewLayer(GridLayer& layer, const GridLayer& placed, bool map_view);
  std::uint64_t viewLayerRecolours() const { return view_recolours_; }  // whole recolours so far
  // The panel's read-only view of the editor.
  void report(GridEditorUi& ui) const;

 private:
  void beginStroke(const Eigen::Vector2d& p, GridTool tool, double radius);
  void extendStroke(const Eigen::Vector2d& p);
  void paintLive(const mapping::Polygon2& path);
  void merge(const mapping::GridDiff& diff);
  void touched(const mapping::GridDiff& diff);  // cells the view layer must recolour
  void commitStroke(session::Session& session, session::CommandStack& stack, PanelState& state);
  void push(session::Session& session, session::CommandStack& stack, PanelState& state, mapping::GridDiff diff);
  // A cell and a mask cell as shown: the stroke in progress over the session's grid.
  geometry::Occupancy shownCell(std::uint32_t i) const;
  bool shownNoGo(std::uint32_t i) const;

  const session::Session* session_ = nullptr;  // the session of the last sync (GuiApp's, stable)
  std::uint64_t loads_ = 0;
  std::uint64_t display_serial_ = 0;           // displayRevision()
  // What the last sync saw: the grid object and its revision, to notice any change.
  const mapping::GridLayers* seen_grid_ = nullptr;
  std::uint64_t seen_grid_revision_ = ~0ull;
  std::string seen_grid_map_;
  std::string failed_grid_map_;             // the map that could not be read, and at which revision
  std::uint64_t failed_revision_ = ~0ull;
  std::string problem_;
  // The restore eraser's reference: the grid as first seen for this grid_map (as opened).
  geometry::OccupancyGrid base_;
  std::string base_grid_map_;

  bool stroking_ = false;
  GridTool stroke_tool_ = GridTool::Navigate;
  double stroke_radius_ = 0.25;
  Eigen::Vector2d last_point_ = Eigen::Vector2d::Zero();
  mapping::GridDiff live_;                  // what the stroke changed so far, merged per cell
  std::unordered_map<std::uint32_t, std::size_t> live_cells_, live_mask_;

  mapping::Polygon2 polygon_;
  bool skip_release_ = false;               // the release of a closing double-click adds no vertex
  std::optional<Eigen::Vector2d> cursor_;
  double grid_z_ = 0.0;                     // height of the grid quad in the last scene
  std::uint64_t overlay_revision_ = 0;
  mutable std::uint64_t nogo_counted_at_ = ~0ull;  // the session grid's no-go count, at this revision
  mutable std::size_t nogo_count_ = 0;

  // What updateViewLayer last wrote, and the cells changed since (grid or mask indices).
  const GridLayer* view_layer_ = nullptr;
  std::uint64_t view_revision_ = 0, view_loads_ = 0, view_grid_revision_ = ~0ull, view_serial_ = 0, view_recolours_ = 0;
  bool view_map_ = false;
  std::vector<std::uint32_t> dirty_;
  bool dirty_all_ = false;  // more cells touched than the grid has: recolour it whole
};

}  // namespace mapstation::gui
