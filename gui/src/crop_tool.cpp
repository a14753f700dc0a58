// The Crop tool: box selection of the drawn points, the highlight, and the crop Command (see
// crop_tool.hpp). The display points' filtering by the crop edits is here too.
#include "mapstation/gui/crop_tool.hpp"

#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform uses the same)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <utility>

#include "mapstation/gui/panel_state.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "mapstation/session/point_deletions.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

constexpr std::uint64_t kHighlightKey = 0x4352'4f50'0000'0001ull;  // "CROP"
constexpr Rgba kHighlight = {210, 255, 0, 255};  // yellow-green: apart from the ramps and the loop colours

bool sameGeometry(const session::Revisions& a, const session::Revisions& b) {
  return a.scans == b.scans && a.poses == b.poses && a.deletions == b.deletions;
}

// world -> (u, v, depth, w): the clip rows of the view-projection for the screen position, the
// view's depth (metres in front of the eye) for the span.
Eigen::Matrix4d screenAndDepth(const OrbitCamera& camera, int width, int height) {
  const Eigen::Matrix4d vp = camera.viewProjection(width, height).cast<double>();
  const Eigen::Matrix4d view = camera.view().cast<double>();
  Eigen::Matrix4d m = vp;
  m.row(2) = -view.row(2);
  return m;
}

}  // namespace

CropSelection selectInBox(const session::Session& session, const Scene& scene, const OrbitCamera& camera, int width,
                          int height, Eigen::Vector2f corner_a, Eigen::Vector2f corner_b,
                          std::optional<session::ScanId> only_scan, double depth_margin) {
  const Eigen::Vector2f lo = corner_a.cwiseMin(corner_b), hi = corner_a.cwiseMax(corner_b);
  return selectInOutline(session, scene, camera, width, height, {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, only_scan,
                         depth_margin);
}

CropSelection selectInOutline(const session::Session& session, const Scene& scene, const OrbitCamera& camera, int width,
                              int height, const std::vector<Eigen::Vector2f>& outline,
                              std::optional<session::ScanId> only_scan, double depth_margin) {
  CropSelection out;
  if (outline.size() < 3) return out;
  const int w = std::max(1, width), h = std::max(1, height);
  Eigen::Vector2f lo = outline[0], hi = outline[0];
  for (const auto& p : outline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Matrix4f m = screenAndDepth(camera, w, h).cast<float>();
  // The clip depth row: what lies before the near or beyond the far plane is not drawn.
  const Eigen::Vector4f clip_z = camera.viewProjection(w, h).row(2).transpose();
  // The renderer's thinning: every layer draws the same leading fraction of its shuffled points.
  const std::size_t total = scene.totalPoints();
  const double keep = scene.point_budget > 0 && total > scene.point_budget
                          ? static_cast<double>(scene.point_budget) / static_cast<double>(total)
                          : 1.0;
  // Screen position (pixels) and depth of a world point; false when not drawn (behind the eye,
  // outside the near and far planes).
  const auto project = [&](const Eigen::Vector3f& world, Eigen::Vector2f& pixel, float& depth) {
    const Eigen::Vector4f q = m * world.homogeneous();
    if (!(q.w() > 1e-6f)) return false;
    const float z = clip_z.dot(world.homogeneous());
    if (z < -q.w() || z > q.w()) return false;
    pixel = Eigen::Vector2f((q.x() / q.w() + 1.f) * 0.5f * static_cast<float>(w), (1.f - q.y() / q.w()) * 0.5f * static_cast<float>(h));
    depth = q.z();
    return true;
  };
  const auto inBox = [&](const Eigen::Vector2f& p) {
    if (!(p.array() >= lo.array()).all() || !(p.array() <= hi.array()).all()) return false;
    bool inside = false;  // even-odd, as PointDeletion::contains
    for (std::size_t i = 0, j = outline.size() - 1; i < outline.size(); j = i++) {
      const Eigen::Vector2f& a = outline[i];
      const Eigen::Vector2f& b = outline[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
    }
    return inside;
  };
  const auto cropped = [&](const PointLayer& layer) {
    if (!layer.points || decodePick(layer.pick_id).kind != PickKind::Scan) return false;
    return !only_scan || static_cast<session::ScanId>(layer.key) == *only_scan;
  };

  // The drawn points in the box: highlighted, and their depth span.
  float near = std::numeric_limits<float>::max(), far = std::numeric_limits<float>::lowest();
  for (const PointLayer& layer : scene.points) {
    if (!cropped(layer)) continue;
    const std::size_t n = std::min(layer.points->size(), static_cast<std::size_t>(std::ceil(keep * static_cast<double>(layer.points->size()))));
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector4f& p = (*layer.points)[i];
      const Eigen::Vector3f world = (layer.model * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f)).head<3>();
      if (world.z() > scene.clip_above) continue;
      Eigen::Vector2f pixel;
      float depth = 0.f;
      if (!project(world, pixel, depth) || !inBox(pixel)) continue;
      ++out.points;
      near = std::min(near, depth);
      far = std::max(far, depth);
      out.highlighted.push_back(world);
    }
  }
  if (out.points == 0) return out;
  if (out.highlighted.size() > CropTool::kMaxHighlighted) {  // an even sample; the count stays exact
    const double stride = static_cast<double>(out.highlighted.size()) / CropTool::kMaxHighlighted;
    std::vector<Eigen::Vector3f> sample;
    for (std::size_t k = 0; k < CropTool::kMaxHighlighted; ++k) sample.push_back(out.highlighted[static_cast<std::size_t>(k * stride)]);
    out.highlighted = std::move(sample);
  }

  // One prism for the box: the screen rectangle (in normalized device coordinates) between the
  // selected depths. Every scan in scope with a display point inside it (drawn or thinned away by
  // the budget) gets it in its own frame, so the crop takes all of their points, not a sample.
  session::PointDeletion prism;
  prism.projection = screenAndDepth(camera, w, h);
  const auto ndc = [&](float px, float py) {
    return Eigen::Vector2d(2.0 * px / w - 1.0, 1.0 - 2.0 * py / h);
  };
  for (const auto& p : outline) prism.outline.push_back(ndc(p.x(), p.y()));
  prism.depth_min = static_cast<double>(near) - depth_margin;
  prism.depth_max = static_cast<double>(far) + depth_margin;
  // The view's ceiling cut: nothing above it was drawn, so nothing above it is deleted, however
  // far the box and the depth span reach (each scan gets the cut in its own frame below).
  const bool ceiling_cut = scene.clip_above < Scene().clip_above;
  for (const PointLayer& layer : scene.points) {
    if (!cropped(layer)) continue;
    const session::Scan* scan = session.findScan(static_cast<session::ScanId>(layer.key));
    if (!scan) continue;
    // The scan placed where the view drew it: its best pose in the map (in double), but the loop
    // workbench draws its source scan at the loop's (nudged) measurement instead.
    const auto pose = scan->bestPose();
    const Eigen::Matrix4d model =
        pose && pose->matrix().cast<float>() == layer.model ? pose->matrix() : layer.model.cast<double>();
    session::PointDeletion d = prism;
    d.scan = scan->id;
    d.projection = prism.projection * model;
    if (ceiling_cut) {  // world z = row 2 of the model applied to the scan's point
      d.ceiling = model.row(2).transpose();
      d.ceiling->w() -= static_cast<double>(scene.clip_above);
    }
    // PointDeletion::contains for this rectangle, in float and without the division (u0 w <= x <=
    // u1 w for w > 0): a selection tests every display point of every scan in scope (millions in
    // the demo garage).
    const Eigen::Matrix4f f = d.projection.cast<float>();
    // The outline's bounding rectangle first, the exact (polygon) test only for what lies in it.
    const Eigen::Vector2d n0 = ndc(lo.x(), hi.y()), n1 = ndc(hi.x(), lo.y());
    const float u0 = static_cast<float>(n0.x()), u1 = static_cast<float>(n1.x());
    const float v0 = static_cast<float>(n0.y()), v1 = static_cast<float>(n1.y());
    const float z0 = static_cast<float>(d.depth_min), z1 = static_cast<float>(d.depth_max);
    const bool touches = std::any_of(layer.points->begin(), layer.points->end(), [&](const Eigen::Vector4f& p) {
      const Eigen::Vector4f q = f * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f);
      return q.w() > 1e-6f && q.z() >= z0 && q.z() <= z1 && q.x() >= u0 * q.w() && q.x() <= u1 * q.w() &&
             q.y() >= v0 * q.w() && q.y() <= v1 * q.w() && d.contains(p.head<3>().cast<double>());
    });
    if (touches) out.deletions.push_back(std::move(d));
  }
  return out;
}

std::shared_ptr<const DisplayPoints> withoutDeletedPoints(const session::Session& session, session::ScanId scan,
                                                          std::shared_ptr<const DisplayPoints> points,
                                                          std::uint64_t& revision) {
  if (!points || session.point_deletions.empty()) return points;
  const auto deletions = session::deletionsOf(session, scan);
  if (deletions.empty()) return points;
  auto kept = std::make_shared<DisplayPoints>();
  kept->reserve(points->size());
  for (const Eigen::Vector4f& p : *points) {
    const Eigen::Vector3d q = p.head<3>().cast<double>();
    if (std::none_of(deletions.begin(), deletions.end(), [&](const session::PointDeletion* d) { return d->contains(q); })) {
      kept->push_back(p);
    }
  }
  // Above any revision of the unfiltered points (revisions.scans stays far below 2^32), and new
  // with every crop edit, undo and redo.
  revision += (session.revisions.deletions + 1) << 32;
  return kept;
}

void CropTool::reset() {
  polygon_.clear();
  skip_release_ = false;
  drag_start_.reset();
  drag_end_.reset();
  pending_ = false;
  selection_.reset();
  decorated_ = Scene();
}

void CropTool::clear(PanelState& state) {
  selection_.reset();
  pending_ = false;
  state.crop.selected_points = 0;
  state.crop.selected_scans = 0;
}

void CropTool::handleInput(OrbitCamera& camera, int framebuffer_width, int framebuffer_height, PanelState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  const float sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
  const Eigen::Vector2f mouse(io.MousePos.x * sx, io.MousePos.y * sy);
  const ImVec2 d = io.MouseDelta;
  const bool moved = d.x != 0.f || d.y != 0.f;
  const bool pan = ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle) ||
                   (io.KeyShift && ImGui::IsMouseDragging(ImGuiMouseButton_Left));
  if (pan && moved) camera.pan(d.x, d.y, framebuffer_height);
  if (io.MouseWheel != 0.f) camera.zoomAt(io.MouseWheel, mouse.x(), mouse.y(), framebuffer_width, framebuffer_height);
  if (state.crop.polygon) {
    drag_start_.reset();
    if (!io.KeyShift && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
      state.crop.close_polygon = true;
      skip_release_ = true;
    } else if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < 16.f) {
      if (skip_release_) {
        skip_release_ = false;
      } else if (!io.KeyShift) {
        polygon_.push_back(mouse);
      }
    }
    if (keyPressedThisFrame(state, GLFW_KEY_ENTER) || keyPressedThisFrame(state, GLFW_KEY_KP_ENTER)) state.crop.close_polygon = true;
    if (keyPressedThisFrame(state, GLFW_KEY_ESCAPE)) polygon_.clear();
    // The polygon so far and the edge that follows the mouse.
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    for (std::size_t i = 0; i < polygon_.size(); ++i) {
      const Eigen::Vector2f& a = polygon_[i];
      const Eigen::Vector2f& b = i + 1 < polygon_.size() ? polygon_[i + 1] : mouse;
      draw->AddLine(ImVec2(a.x() / sx, a.y() / sy), ImVec2(b.x() / sx, b.y() / sy), IM_COL32(210, 255, 0, 255), 1.5f);
    }
    state.crop.polygon_vertices = polygon_.size();
    return;
  }
  polygon_.clear();
  if (io.KeyShift) return;
  if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    drag_start_ = mouse;
    drag_end_ = mouse;
  }
  if (!drag_start_) return;
  if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) drag_end_ = mouse;
  // The box as the operator drags it (window coordinates for ImGui).
  const ImVec2 a(drag_start_->x() / sx, drag_start_->y() / sy), b(drag_end_->x() / sx, drag_end_->y() / sy);
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  draw->AddRectFilled(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)), ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)),
                      IM_COL32(210, 255, 0, 40));
  draw->AddRect(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)), ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)),
                IM_COL32(210, 255, 0, 255), 0.f, 0, 1.5f);
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    const Eigen::Vector2f size = (*drag_end_ - *drag_start_).cwiseAbs();
    if (size.x() >= 3.f && size.y() >= 3.f) {
      pending_ = true;  // selected against this frame's scene (decorate)
    } else {
      state.crop.status = "drag a box over the points to select them";
    }
    const Eigen::Vector2f lo = drag_start_->cwiseMin(*drag_end_), hi = drag_start_->cwiseMax(*drag_end_);
    pending_outline_ = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
    drag_start_.reset();
  }
}

void CropTool::takeRequests(bool job_running, PanelState& state, UiCommands& commands) {
  if (std::exchange(state.crop.clear_requested, false)) clear(state);
  if (std::exchange(state.crop.close_polygon, false)) {
    if (polygon_.size() >= 3) {
      pending_outline_ = polygon_;
      pending_ = true;  // selected against this frame's scene (decorate)
    } else {
      state.crop.status = "a polygon needs at least 3 vertices";
    }
    polygon_.clear();
    state.crop.polygon_vertices = 0;
  }
  if (!std::exchange(state.crop.delete_requested, false)) return;
  if (job_running) {
    state.addLog(LogLevel::Warning, "a job is running: the crop waits until it ends or is cancelled");
    return;
  }
  if (!selection_ || selection_->deletions.empty()) {
    state.addLog(LogLevel::Warning, "crop: nothing selected (drag a box with the Crop tool first)");
    return;
  }
  const std::size_t scans = selection_->deletions.size();
  const std::string label = "crop: delete the box's points in " + std::to_string(scans) + (scans == 1 ? " scan" : " scans") +
                            " (" + std::to_string(selection_->points) + " drawn)";
  commands.edits.push_back(session::makeDeletePointsCommand(std::move(selection_->deletions), label));
  clear(state);
}

const Scene& CropTool::decorate(const session::Session& session, const Scene& scene, const OrbitCamera& camera, int width,
                                int height, PanelState& state) {
  if (selection_ && !sameGeometry(selected_at_, session.revisions)) {
    clear(state);
    state.crop.status = "selection dropped: the session changed";
  }
  if (std::exchange(pending_, false)) {
    const std::optional<session::ScanId> only = state.crop.selected_scan_only ? state.selected_scan : std::nullopt;
    if (state.crop.selected_scan_only && !only) {
      clear(state);
      state.crop.status = "no scan selected: pick one, or select in every scan";
    } else {
      const auto start = std::chrono::steady_clock::now();
      CropSelection s = selectInOutline(session, scene, camera, width, height, pending_outline_, only);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      state.crop.selected_points = s.points;
      state.crop.selected_scans = s.deletions.size();
      state.crop.status = s.points == 0 ? "no drawn point in the box"
                                        : std::to_string(s.points) + " points selected in " +
                                              std::to_string(s.deletions.size()) + (s.deletions.size() == 1 ? " scan" : " scans");
      char took[32];
      std::snprintf(took, sizeof took, " (%.0f ms)", ms);
      state.addLog(LogLevel::Info, "crop: " + state.crop.status + took);
      if (s.points > 0) {
        selection_ = std::move(s);
        selected_at_ = session.revisions;
        ++highlight_revision_;
      } else {
        selection_.reset();
      }
    }
  }
  if (!selection_ || selection_->highlighted.empty()) return scene;
  decorated_ = scene;
  LineLayer layer;
  layer.key = kHighlightKey;
  layer.revision = highlight_revision_;
  layer.primitive = Primitive::Points;
  layer.width = state.point_size + 1.f;  // over the points, a little larger: what is selected stays readable
  layer.on_top = true;
  layer.vertices.reserve(selection_->highlighted.size());
  for (const auto& p : selection_->highlighted) layer.vertices.push_back({p, kHighlight, 0});
  decorated_.lines.push_back(std::move(layer));
  return decorated_;
}

}  // namespace mapstation::gui
