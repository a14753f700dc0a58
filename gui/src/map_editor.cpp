#include "mapstation/gui/map_editor.hpp"

#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (the headless platform uses the same numbers)

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mapstation/gui/session_scene.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/session_parts.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

using geometry::Occupancy;

// Overlay line layers, apart from the session scene's keys (0-6 and the scan ids' range).
constexpr std::uint64_t kPolygonKey = 0x4d45'0000'0001ull;
constexpr std::uint64_t kBrushKey = 0x4d45'0000'0002ull;
constexpr Rgba kPolygonColor = {255, 80, 80, 255};
constexpr Rgba kBrushColor = {255, 230, 60, 255};

std::string cellsText(std::size_t n) { return std::to_string(n) + (n == 1 ? " cell" : " cells"); }

// A cell as the session scene's grid layer draws it, then the no-go tint over it.
Rgba cellColor(Occupancy value, bool nogo, bool map_view) {
  Rgba c = value == Occupancy::Occupied ? palette::kOccupied : value == Occupancy::Free ? palette::kFree : palette::kUnknown;
  if (map_view && value == Occupancy::Unknown) c[3] = 0;  // the points show through, as in session_scene
  if (nogo) {
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>((2 * kNoGoColor[k] + c[k]) / 3);
    c[3] = 255;
  }
  return c;
}

}  // namespace

const char* gridToolName(GridTool tool) {
  switch (tool) {
    case GridTool::Navigate: return "navigate";
    case GridTool::Obstacle: return "obstacle";
    case GridTool::Free: return "free";
    case GridTool::Unknown: return "unknown";
    case GridTool::Restore: return "restore";
    case GridTool::NoGoBrush: return "nogo_brush";
    case GridTool::NoGoEraser: return "nogo_eraser";
    case GridTool::NoGoPolygon: return "nogo_polygon";
  }
  return "?";
}

bool isBrushTool(GridTool tool) { return tool != GridTool::Navigate && tool != GridTool::NoGoPolygon; }

std::optional<Eigen::Vector2d> cursorOnPlane(const OrbitCamera& camera, int width, int height, float px, float py, double z) {
  if (width <= 0 || height <= 0) return std::nullopt;
  const Eigen::Matrix4d inverse = camera.viewProjection(width, height).cast<double>().inverse();
  const double nx = 2.0 * px / width - 1.0, ny = 1.0 - 2.0 * py / height;
  Eigen::Vector4d a = inverse * Eigen::Vector4d(nx, ny, -1.0, 1.0), b = inverse * Eigen::Vector4d(nx, ny, 1.0, 1.0);
  if (std::abs(a.w()) < 1e-12 || std::abs(b.w()) < 1e-12) return std::nullopt;
  const Eigen::Vector3d near_point = a.head<3>() / a.w(), far_point = b.head<3>() / b.w();
  const Eigen::Vector3d dir = far_point - near_point;
  if (std::abs(dir.z()) < 1e-12) return std::nullopt;  // looking along the plane
  const double t = (z - near_point.z()) / dir.z();
  if (t < 0.0) return std::nullopt;  // the plane is behind the eye
  const Eigen::Vector3d hit = near_point + t * dir;
  return Eigen::Vector2d(hit.x(), hit.y());
}

Eigen::Vector2f worldToPixels(const OrbitCamera& camera, int width, int height, const Eigen::Vector3f& world) {
  const Eigen::Vector4f c = camera.viewProjection(width, height) * world.homogeneous();
  return Eigen::Vector2f((c.x() / c.w() + 1.f) * 0.5f * static_cast<float>(width),
                         (1.f - c.y() / c.w()) * 0.5f * static_cast<float>(height));
}

void MapEditor::reset() {
  cancelStroke();
  ++display_serial_;
  seen_grid_ = nullptr;
  seen_grid_revision_ = ~0ull;
  seen_grid_map_.clear();
  polygon_.clear();
  failed_grid_map_.clear();
  failed_revision_ = ~0ull;
  problem_.clear();
  base_ = geometry::OccupancyGrid();
  base_grid_map_.clear();
}

const mapping::GridLayers* MapEditor::grid() const { return session_ ? session_->grid_data.get() : nullptr; }

void MapEditor::sync(session::Session& session, PanelState& state) {
  session_ = &session;
  const std::uint64_t rev = session.revisions.grid;
  if (session.grid_map.empty()) {
    if (seen_grid_) reset();
    problem_ = "the session has no grid map yet (run Map)";
    return;
  }
  if (!session.grid_data && !(failed_grid_map_ == session.grid_map && failed_revision_ == rev)) {
    try {
      session::loadGrid(session);
      problem_.clear();
      failed_grid_map_.clear();
      const auto& g = session.grid_data->grid;
      state.addLog(LogLevel::Info, "grid map ready for editing: " + session.grid_map + " (" + std::to_string(g.width) + " x " +
                                       std::to_string(g.height) + " cells, " + std::to_string(session.grid_data->nogo.count()) +
                                       " no-go)");
    } catch (const std::exception& e) {
      problem_ = std::string("the grid map cannot be edited: ") + e.what();
      failed_grid_map_ = session.grid_map;
      failed_revision_ = rev;
      state.addLog(LogLevel::Error, problem_);
    }
  }
  const mapping::GridLayers* now = session.grid_data.get();
  if (now == seen_grid_ && rev == seen_grid_revision_ && session.grid_map == seen_grid_map_) return;
  // Anything else moved the grid (a command, undo, a flatten result, a copy before an edit): the
  // stroke in progress was made for the old state.
  const bool replaced = now != seen_grid_ || session.grid_map != seen_grid_map_;
  if (replaced) {
    cancelStroke();
    polygon_.clear();
    if (now) ++loads_;
  }
  if (now && base_grid_map_ != session.grid_map) {
    base_ = now->grid;
    base_grid_map_ = session.grid_map;
  }
  if (now) problem_.clear();
  seen_grid_ = now;
  seen_grid_revision_ = rev;
  seen_grid_map_ = session.grid_map;
  ++display_serial_;
}

void MapEditor::handleInput(session::Session& session, session::CommandStack& stack, OrbitCamera& camera, int width,
                            int height, PanelState& state, bool mouse_captured, bool keyboard_captured) {
  GridEditorUi& ui = state.editor;
  const GridTool tool = ui.tool;
  // Grid lock (#18): a running job reads or replaces the grid. Nothing is edited (a stroke begun
  // before the job is committed), the polygon keeps its vertices for after the job.
  if (grid() && !ui.locked.empty()) {
    if (stroking_) commitStroke(session, stack, state);
    cursor_.reset();
    ui.close_polygon = ui.cancel_polygon = false;
    return;
  }
  if (!grid() || tool == GridTool::Navigate) {
    if (stroking_) commitStroke(session, stack, state);
    polygon_.clear();
    cursor_.reset();
    ui.close_polygon = ui.cancel_polygon = false;
    return;
  }
  const ImGuiIO& io = ImGui::GetIO();
  const float px = io.MousePos.x * io.DisplayFramebufferScale.x, py = io.MousePos.y * io.DisplayFramebufferScale.y;
  cursor_ = mouse_captured ? std::nullopt : cursorOnPlane(camera, width, height, px, py, grid_z_);

  // The camera still pans and zooms; the left button belongs to the tool (Shift+left pans).
  if (!mouse_captured) {
    const ImVec2 d = io.MouseDelta;
    const bool moved = d.x != 0.f || d.y != 0.f;
    const bool pan = ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle) ||
                     (io.KeyShift && ImGui::IsMouseDragging(ImGuiMouseButton_Left) && !stroking_);
    if (pan && moved) camera.pan(d.x, d.y, height);
    if (io.MouseWheel != 0.f) camera.zoom(io.MouseWheel);
  }

  if (isBrushTool(tool)) {
    polygon_.clear();
    if (stroking_ && stroke_tool_ != tool) commitStroke(session, stack, state);
    if (!stroking_ && !mouse_captured && !io.KeyShift && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && cursor_) {
      beginStroke(*cursor_, tool, std::max(0.0f, ui.brush_radius));
    } else if (stroking_ && io.MouseDown[ImGuiMouseButton_Left] && cursor_) {
      const double step = 0.25 * grid()->grid.resolution;
      if ((*cursor_ - last_point_).norm() > step) extendStroke(*cursor_);
    }
    if (stroking_ && !io.MouseDown[ImGuiMouseButton_Left]) commitStroke(session, stack, state);
  } else if (tool == GridTool::NoGoPolygon) {
    if (stroking_) commitStroke(session, stack, state);
    if (!mouse_captured && !io.KeyShift && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
      ui.close_polygon = true;
      skip_release_ = true;
    } else if (!mouse_captured && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
               io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < 16.f) {
      if (skip_release_) {
        skip_release_ = false;
      } else if (cursor_ && !io.KeyShift) {
        polygon_.push_back(*cursor_);
      }
    }
    if (!keyboard_captured && (keyPressedThisFrame(state, GLFW_KEY_ENTER) || keyPressedThisFrame(state, GLFW_KEY_KP_ENTER))) {
      ui.close_polygon = true;
    }
    if (!keyboard_captured && keyPressedThisFrame(state, GLFW_KEY_ESCAPE)) ui.cancel_polygon = true;
  }
  if (ui.cancel_polygon) {
    if (!polygon_.empty()) state.addLog(LogLevel::Info, "no-go polygon cancelled");
    polygon_.clear();
  } else if (ui.close_polygon) {
    closePolygon(session, stack, state);
  }
  ui.close_polygon = ui.cancel_polygon = false;
}

bool MapEditor::closePolygon(session::Session& session, session::CommandStack& stack, PanelState& state) {
  if (!grid() || polygon_.size() < 3) {
    if (!polygon_.empty()) state.addLog(LogLevel::Warning, "a no-go polygon needs at least 3 vertices (it has " + std::to_string(polygon_.size()) + ")");
    return false;
  }
  mapping::GridDiff diff = mapping::fillNoGoPolygon(*grid(), polygon_, true);
  diff.label = "no-go polygon, " + std::to_string(polygon_.size()) + " vertices, " + cellsText(diff.mask.size());
  polygon_.clear();
  if (diff.empty()) {
    state.addLog(LogLevel::Info, "the no-go polygon covers no new cell");
    return true;
  }
  push(session, stack, state, std::move(diff));
  return true;
}

void MapEditor::beginStroke(const Eigen::Vector2d& p, GridTool tool, double radius) {
  stroking_ = true;
  stroke_tool_ = tool;
  stroke_radius_ = radius;
  live_ = mapping::GridDiff();
  live_cells_.clear();
  live_mask_.clear();
  last_point_ = p;
  paintLive({p});
}

void MapEditor::extendStroke(const Eigen::Vector2d& p) {
  paintLive({last_point_, p});
  last_point_ = p;
}

void MapEditor::paintLive(const mapping::Polygon2& path) {
  // The edits are computed on the session's grid, which the stroke does not touch; merge() keeps
  // each cell's first `before`, so the stroke's diff takes the grid to what is shown.
  const mapping::GridLayers& layers = *grid();
  const double r = stroke_radius_;
  auto run = [&](mapping::GridDiff d) {
    if (d.empty()) return;
    merge(d);
    touched(d);
    ++display_serial_;
  };
  switch (stroke_tool_) {
    case GridTool::Obstacle: run(mapping::paintStroke(layers, path, r, Occupancy::Occupied)); break;
    case GridTool::Free: run(mapping::paintStroke(layers, path, r, Occupancy::Free)); break;
    case GridTool::Unknown: run(mapping::paintStroke(layers, path, r, Occupancy::Unknown)); break;
    case GridTool::Restore: run(mapping::restoreStroke(layers, base_, path, r)); break;
    case GridTool::NoGoBrush:
    case GridTool::NoGoEraser: {
      // Discs every half cell along the segment, as paintStroke does for the grid.
      const bool nogo = stroke_tool_ == GridTool::NoGoBrush;
      const Eigen::Vector2d a = path.front(), b = path.back();
      const double res = layers.grid.resolution > 0 ? layers.grid.resolution : 0.05;
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * res))));
      for (int k = 0; k <= steps; ++k) run(mapping::paintNoGoDisc(layers, a + (b - a) * (static_cast<double>(k) / steps), r, nogo));
      break;
    }
    case GridTool::Navigate:
    case GridTool::NoGoPolygon: break;
  }
}

void MapEditor::merge(const mapping::GridDiff& diff) {
  for (const auto& c : diff.cells) {
    const auto [it, fresh] = live_cells_.emplace(c.index, live_.cells.size());
    if (fresh) {
      live_.cells.push_back(c);
    } else {
      live_.cells[it->second].after = c.after;  // the first `before` is the one to restore
    }
  }
  for (const auto& m : diff.mask) {
    const auto [it, fresh] = live_mask_.emplace(m.index, live_.mask.size());
    if (fresh) {
      live_.mask.push_back(m);
    } else {
      live_.mask[it->second].after = m.after;
    }
  }
}

void MapEditor::cancelStroke() {
  if (!stroking_) return;
  stroking_ = false;
  if (!live_.empty()) {
    touched(live_);  // shown as the grid again
    ++display_serial_;
  }
  live_ = mapping::GridDiff();
  live_cells_.clear();
  live_mask_.clear();
}

Occupancy MapEditor::shownCell(std::uint32_t i) const {
  if (stroking_) {
    const auto it = live_cells_.find(i);
    if (it != live_cells_.end()) return live_.cells[it->second].after;
  }
  return grid()->grid.cells[i];
}

bool MapEditor::shownNoGo(std::uint32_t i) const {
  if (stroking_) {
    const auto it = live_mask_.find(i);
    if (it != live_mask_.end()) return live_.mask[it->second].after != 0;
  }
  const auto& nogo = grid()->nogo.nogo;
  return i < nogo.size() && nogo[i] != 0;
}

void MapEditor::touched(const mapping::GridDiff& diff) {
  if (dirty_all_) return;
  const std::size_t cells = grid() ? grid()->grid.cells.size() : 0;
  if (dirty_.size() + diff.size() > cells) {
    dirty_all_ = true;
    dirty_.clear();
    return;
  }
  for (const auto& c : diff.cells) dirty_.push_back(c.index);
  for (const auto& m : diff.mask) dirty_.push_back(m.index);
}

bool MapEditor::updateViewLayer(GridLayer& layer, const GridLayer& placed, bool map_view) {
  if (!grid()) return false;
  const geometry::OccupancyGrid& g = grid()->grid;
  if (placed.width != g.width || placed.height != g.height) return false;
  const std::size_t n = g.cells.size();
  auto color = [&](std::size_t i) {
    const auto k = static_cast<std::uint32_t>(i);
    return cellColor(shownCell(k), shownNoGo(k), map_view);
  };
  // The layer holds what this editor wrote last unless another layer, another grid, a command or
  // the colouring came in between: then every cell is coloured again.
  const std::uint64_t grid_revision = session_->revisions.grid;
  const bool whole = dirty_all_ || &layer != view_layer_ || layer.revision != view_revision_ || layer.cells.size() != n ||
                     view_loads_ != loads_ || view_grid_revision_ != grid_revision || view_map_ != map_view;
  bool changed = whole || !dirty_.empty();
  if (whole) {
    layer.cells.resize(n);
    for (std::size_t i = 0; i < n; ++i) layer.cells[i] = color(i);
    ++view_recolours_;
  } else {
    for (const std::uint32_t i : dirty_) {
      if (i < n) layer.cells[i] = color(i);
    }
  }
  dirty_.clear();
  dirty_all_ = false;
  if (layer.width != placed.width || layer.height != placed.height || layer.resolution != placed.resolution ||
      layer.origin_x != placed.origin_x || layer.origin_y != placed.origin_y || layer.origin_yaw != placed.origin_yaw) {
    changed = true;
  }
  layer.width = placed.width;
  layer.height = placed.height;
  layer.resolution = placed.resolution;
  layer.origin_x = placed.origin_x;
  layer.origin_y = placed.origin_y;
  layer.origin_yaw = placed.origin_yaw;
  layer.z = placed.z;  // the renderer compares the placement itself
  layer.pick_id = placed.pick_id;
  if (changed) layer.revision = nextGridLayerRevision();  // one numbering with the scene's grid layers
  ++view_serial_;
  view_layer_ = &layer;
  view_revision_ = layer.revision;
  view_loads_ = loads_;
  view_grid_revision_ = grid_revision;
  view_map_ = map_view;
  return true;
}

void MapEditor::commitStroke(session::Session& session, session::CommandStack& stack, PanelState& state) {
  if (!stroking_) return;
  mapping::GridDiff diff = live_;
  cancelStroke();  // back to the state before the stroke; the command applies it again
  diff.cells.erase(std::remove_if(diff.cells.begin(), diff.cells.end(), [](const auto& c) { return c.before == c.after; }), diff.cells.end());
  diff.mask.erase(std::remove_if(diff.mask.begin(), diff.mask.end(), [](const auto& m) { return m.before == m.after; }), diff.mask.end());
  if (diff.empty()) return;
  const char* what = stroke_tool_ == GridTool::Obstacle   ? "brush obstacle"
                     : stroke_tool_ == GridTool::Free     ? "brush free"
                     : stroke_tool_ == GridTool::Unknown  ? "brush unknown"
                     : stroke_tool_ == GridTool::Restore  ? "restore eraser"
                     : stroke_tool_ == GridTool::NoGoBrush ? "no-go brush"
                                                          : "no-go eraser";
  diff.label = std::string(what) + ", " + cellsText(diff.size());
  push(session, stack, state, std::move(diff));
}

void MapEditor::push(session::Session& session, session::CommandStack& stack, PanelState& state, mapping::GridDiff diff) {
  const std::string label = diff.label;
  try {
    stack.push(session, session::makeGridEditCommand(session, std::move(diff)));
    state.addLog(LogLevel::Info, label);
  } catch (const std::exception& e) {
    state.addLog(LogLevel::Error, label + ": " + e.what());
  }
}

bool MapEditor::decorates(const PanelState& state) const {
  return grid() && (!polygon_.empty() || (cursor_ && isBrushTool(state.editor.tool)));
}

std::size_t MapEditor::nogoCells() const {
  if (!grid()) return 0;
  if (nogo_counted_at_ != session_->revisions.grid) {  // counted once per command, not per frame
    nogo_count_ = grid()->nogo.count();
    nogo_counted_at_ = session_->revisions.grid;
  }
  std::size_t n = nogo_count_;
  if (stroking_) {  // the stroke in progress, without a pass over the mask
    for (const auto& m : live_.mask) n = n + (m.after ? 1 : 0) - (m.before ? 1 : 0);
  }
  return n;
}

void MapEditor::decorate(Scene& scene, const PanelState& state) {
  if (scene.grid) grid_z_ = scene.grid->z;
  if (!grid()) return;
  const mapping::GridLayers& layers = *grid();
  const float z = static_cast<float>(grid_z_) + 0.03f;
  ++overlay_revision_;
  if (!polygon_.empty()) {
    LineLayer poly;
    poly.key = kPolygonKey;
    poly.revision = overlay_revision_;
    poly.primitive = Primitive::LineStrip;
    poly.width = 2.0f;
    poly.on_top = true;
    for (const auto& p : polygon_) poly.vertices.push_back({Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), z), kPolygonColor, 0});
    if (cursor_) poly.vertices.push_back({Eigen::Vector3f(static_cast<float>(cursor_->x()), static_cast<float>(cursor_->y()), z), kPolygonColor, 0});
    if (poly.vertices.size() == 1) poly.primitive = Primitive::Points, poly.width = 6.0f;
    scene.lines.push_back(std::move(poly));
  }
  if (cursor_ && isBrushTool(state.editor.tool)) {
    LineLayer ring;
    ring.key = kBrushKey;
    ring.revision = overlay_revision_;
    ring.primitive = Primitive::LineStrip;
    ring.width = 1.5f;
    ring.on_top = true;
    const double r = std::max(0.5 * layers.grid.resolution, static_cast<double>(state.editor.brush_radius));
    for (int k = 0; k <= 48; ++k) {
      const double a = 2.0 * M_PI * k / 48.0;
      ring.vertices.push_back({Eigen::Vector3f(static_cast<float>(cursor_->x() + r * std::cos(a)),
                                               static_cast<float>(cursor_->y() + r * std::sin(a)), z),
                               kBrushColor, 0});
    }
    scene.lines.push_back(std::move(ring));
  }
}

void MapEditor::report(GridEditorUi& ui) const {
  ui.has_grid = grid() != nullptr;
  ui.problem = problem_;
  ui.width = grid() ? grid()->grid.width : 0;
  ui.height = grid() ? grid()->grid.height : 0;
  ui.resolution = grid() ? grid()->grid.resolution : 0.0;
  ui.nogo_cells = nogoCells();
  ui.polygon_vertices = polygon_.size();
  ui.stroking = stroking_;
  ui.cursor = cursor_;
}

}  // namespace mapstation::gui
