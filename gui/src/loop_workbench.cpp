// The loop workbench's panel (in the Loops section) and its Ctrl+drag nudge in the 3D view.
// See loop_workbench.hpp for what it does; loop_workbench_view.cpp draws the pair.
#include "mapstation/gui/loop_workbench.hpp"

#include <imgui.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (Esc leaves the workbench)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mapstation/gui/panels.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

constexpr float kDegrees = static_cast<float>(M_PI / 180.0);

std::array<double, 16> toArray(const session::Pose3& pose) {
  std::array<double, 16> a{};
  const Eigen::Matrix4d m = pose.matrix();
  std::copy_n(m.data(), 16, a.begin());
  return a;
}

// "nudge loop N": the loop's measurement replaced by `measurement` (one patch, one undo).
std::unique_ptr<session::Command> makeNudgeCommand(const session::Session& s, session::LoopId id,
                                                   const session::Pose3& measurement) {
  session::SessionPatch patch;
  patch.loop_closures = s.loop_closures;
  for (auto& l : *patch.loop_closures) {
    if (l.id == id) l.measurement = measurement;
  }
  return session::makePatchCommand("nudge loop " + std::to_string(id), std::move(patch));
}

void close(LoopWorkbenchState& wb) {
  const OrbitCamera saved = wb.saved_camera;
  const bool was_open = wb.was_open;
  wb = LoopWorkbenchState{};
  wb.saved_camera = saved;  // the view uses them to put the camera back
  wb.was_open = was_open;
}

// The Align request, the job and its result, frame by frame.
void followAlign(const PanelContext& c, PanelState& state, UiCommands& commands, const session::LoopClosure& loop) {
  LoopWorkbenchState& wb = state.workbench;
  if (wb.align_queued && !c.job.running) {
    // The nudge edit of the last frame is in: the step starts from the measurement as it is now.
    wb.align_queued = false;
    wb.align_requested = true;
    wb.align_run_before = c.job.run;
    wb.align_wait_frames = 0;
    wb.align_start = toArray(loop.measurement);
    wb.align_result.reset();
    wb.figures = nullptr;
    wb.align_message = "aligning...";
    commands.align_loop = loop.id;
    return;
  }
  if (!wb.align_requested) return;
  if (c.job.run == wb.align_run_before) {
    // Not started: the JobRunner refused it (the log says why).
    if (++wb.align_wait_frames > 3) {
      wb.align_requested = false;
      wb.align_message = "Align did not start (see the log)";
    }
    return;
  }
  if (c.job.running || c.job.name != "align") return;
  wb.align_requested = false;
  const auto it = state.last_figures.find("align");
  if (it != state.last_figures.end() && it->second.is_object() && it->second.value("loop", -1) == loop.id) {
    wb.figures = it->second;
  }
  const auto summary = state.last_summary.find("align");
  wb.align_message = summary != state.last_summary.end() ? summary->second : "";
  if (wb.figures.is_object() && wb.figures.value("usable", false)) {
    wb.align_result = toArray(loop.measurement);  // the step's command is in by now
    wb.show_after = true;
  }
}

void drawFigures(const LoopWorkbenchState& wb) {
  if (!wb.figures.is_object()) {
    ImGui::TextDisabled("no registration yet: Align shows fitness, RMSE and information here");
    return;
  }
  const auto& f = wb.figures;
  ImGui::TextWrapped("%s: fitness %.3f, inlier RMSE %.4f m, %d iterations (%s)",
              f.value("usable", false) ? "usable" : "not usable", f.value("fitness", 0.0), f.value("inlier_rmse", 0.0),
              f.value("iterations", 0), f.value("method", std::string("?")).c_str());
  if (f.contains("inliers")) ImGui::Text("inliers %lld", static_cast<long long>(f.value("inliers", 0ll)));
  if (f.contains("information_diagonal") && f["information_diagonal"].is_array() && f["information_diagonal"].size() == 6) {
    const auto& d = f["information_diagonal"];
    ImGui::TextWrapped("information (diagonal x y z rx ry rz): %.3g %.3g %.3g %.3g %.3g %.3g", d[0].get<double>(),
                       d[1].get<double>(), d[2].get<double>(), d[3].get<double>(), d[4].get<double>(), d[5].get<double>());
  }
}

// The handle: hover, a press on a part, the drag, the release (the nudge stays). True while it
// has the mouse. Pixels as ImGui's (the window the camera's projection spans).
bool handleGizmo(const session::Session& session, LoopWorkbenchState& wb, const OrbitCamera& camera) {
  const ImGuiIO& io = ImGui::GetIO();
  const int w = std::max(1, static_cast<int>(io.DisplaySize.x)), h = std::max(1, static_cast<int>(io.DisplaySize.y));
  const GizmoScreen screen{camera.viewProjection(w, h), w, h};
  const Eigen::Vector2f mouse(io.MousePos.x, io.MousePos.y);
  if (wb.gizmo_drag.part != GizmoPart::None) {
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left) || wb.align_queued || wb.align_requested) {
      wb.gizmo_drag = GizmoDrag{};  // released
    } else {
      wb.nudge = dragGizmo(wb.gizmo_drag, screen, mouse);
    }
    return true;
  }
  wb.gizmo_hover = GizmoPart::None;
  if (io.KeyCtrl || wb.align_queued || wb.align_requested || !ImGui::IsMousePosValid()) return false;
  if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ImGui::IsMouseClicked(ImGuiMouseButton_Left)) return false;  // an orbit
  const auto frame = workbenchGizmoFrame(session, wb, camera);
  if (!frame) return false;
  wb.gizmo_hover = hitGizmo(*frame, screen, mouse);
  if (wb.gizmo_hover == GizmoPart::None || !ImGui::IsMouseClicked(ImGuiMouseButton_Left)) return false;
  wb.gizmo_drag = beginGizmoDrag(wb.gizmo_hover, *frame, screen, mouse, wb.nudge);
  return wb.gizmo_drag.part != GizmoPart::None;
}

}  // namespace

session::Pose3 nudgedMeasurement(const session::Pose3& measurement, const std::array<float, 4>& nudge,
                                 const std::array<float, 3>& pivot) {
  // A source point q = R p + t turns about the pivot's place P = R c + t, then moves:
  // q' = Rz (q - P) + P + d, so R' = Rz R and t' = t + (I - Rz) R c + d.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(static_cast<double>(nudge[3] * kDegrees), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre = measurement.linear() * Eigen::Vector3d(pivot[0], pivot[1], pivot[2]);
  session::Pose3 m = measurement;
  m.translation() += centre - turn * centre + Eigen::Vector3d(nudge[0], nudge[1], nudge[2]);
  m.linear() = turn * m.linear();
  return m;
}

bool hasNudge(const LoopWorkbenchState& wb) {
  return std::any_of(wb.nudge.begin(), wb.nudge.end(), [](float v) { return v != 0.f; });
}

void drawLoopWorkbenchPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  LoopWorkbenchState& wb = state.workbench;
  const auto& s = c.session;
  if (wb.gizmo_drag.part == GizmoPart::None) wb.gizmo_hover = GizmoPart::None;  // set again if the view has the mouse
  const session::LoopClosure* open = wb.loop ? s.findLoop(*wb.loop) : nullptr;
  if (wb.loop && !open) close(wb);  // deleted (or undone away) under it
  const bool job = c.job.running;
  if (!open) {
    const session::LoopClosure* sel = state.selected_loop ? s.findLoop(*state.selected_loop) : nullptr;
    ImGui::BeginDisabled(!sel);
    if (ImGui::Button("Workbench")) {
      wb.loop = sel->id;
      wb.show_after = true;
      wb.nudge = {0.f, 0.f, 0.f, 0.f};
    }
    record(state, "workbench/open");
    ImGui::EndDisabled();
    tooltip("the selected loop's two scans alone: nudge, Align, then Accept or Reject");
    return;
  }
  ImGui::PushID("workbench");
  ImGui::Separator();
  ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "Workbench: loop %lld (%s)", static_cast<long long>(open->id),
                     loopStatusLabel(*open).c_str());
  ImGui::TextColored(ImVec4(1, 0.24f, 0.78f, 1), "target scan %lld", static_cast<long long>(open->from));
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(0, 0.9f, 1, 1), "source scan %lld", static_cast<long long>(open->to));
  followAlign(c, state, commands, *open);
  // An undo (or redo) took the aligned measurement away: the result no longer describes the loop.
  if (wb.align_result && !wb.align_requested && !open->measurement.matrix().isApprox(
                                                     Eigen::Map<const Eigen::Matrix4d>(wb.align_result->data()), 1e-12)) {
    wb.align_result.reset();
    wb.figures = nullptr;
    wb.align_message = "the aligned measurement was undone";
  }

  // Before / after the ICP: the start guess or the result (only once there is one).
  const bool has_result = wb.align_result.has_value();
  ImGui::BeginDisabled(!has_result);
  int shown = has_result && wb.show_after ? 1 : 0;
  if (ImGui::RadioButton("before ICP", &shown, 0)) wb.show_after = false;
  record(state, "workbench/before");
  ImGui::SameLine();
  if (ImGui::RadioButton("after ICP", &shown, 1)) wb.show_after = true;
  record(state, "workbench/after");
  ImGui::EndDisabled();

  // The nudge: applied to the source only in the view until Align or Accept.
  ImGui::BeginDisabled(job || wb.align_queued || wb.align_requested);
  const char* names[4] = {"x (m)", "y (m)", "z (m)", "yaw (deg)"};
  const float steps[4] = {0.05f, 0.05f, 0.05f, 1.0f};
  for (int i = 0; i < 4; ++i) {
    ImGui::SetNextItemWidth(120.f);
    const std::string id = std::string("##nudge") + std::to_string(i);
    ImGui::InputFloat(id.c_str(), &wb.nudge[i], steps[i], steps[i] * 10.f, i == 3 ? "%.1f" : "%.3f");
    record(state, std::string("workbench/nudge_") + "xyzw"[i]);  // the field and its - + buttons
    wb.nudge[i] = std::clamp(wb.nudge[i], i == 3 ? -180.f : -20.f, i == 3 ? 180.f : 20.f);
    ImGui::SameLine();
    ImGui::TextUnformatted(names[i]);
  }
  if (ImGui::Button("Reset nudge")) wb.nudge = {0.f, 0.f, 0.f, 0.f};
  record(state, "workbench/reset_nudge");
  tooltip("drag an arrow of the handle to move the source along it, the ring to turn it; "
          "Ctrl+drag in the view moves it, Ctrl+Shift+drag turns it");
  ImGui::SameLine();
  ImGui::BeginDisabled(!c.can_align);
  if (ImGui::Button("Align")) {
    if (hasNudge(wb)) {
      // The nudged guess becomes the loop's measurement (its own undo), then Align next frame.
      commands.edits.push_back(makeNudgeCommand(s, open->id, nudgedMeasurement(open->measurement, wb.nudge, wb.pivot)));
      wb.nudge = {0.f, 0.f, 0.f, 0.f};
    }
    wb.align_queued = true;
  }
  record(state, "workbench/align");
  ImGui::EndDisabled();
  tooltip(!c.can_align ? "this build has no align step" : "point-to-plane ICP from the nudged guess (undoable)");
  ImGui::EndDisabled();
  if (!wb.align_message.empty()) ImGui::TextWrapped("%s", wb.align_message.c_str());
  drawFigures(wb);
  record(state, "workbench/figures");

  // Accept / Reject (with a pending nudge: it goes in first), then the workbench closes.
  ImGui::BeginDisabled(job || wb.align_queued || wb.align_requested);
  auto decide = [&](session::LoopStatus status) {
    if (hasNudge(wb)) commands.edits.push_back(makeNudgeCommand(s, open->id, nudgedMeasurement(open->measurement, wb.nudge, wb.pivot)));
    commands.edits.push_back(session::makeSetLoopStatusCommand(open->id, status));
    close(wb);
  };
  if (ImGui::Button("Accept")) decide(session::LoopStatus::Accepted);
  record(state, "workbench/accept");
  ImGui::SameLine();
  if (ImGui::Button("Reject")) decide(session::LoopStatus::Rejected);
  record(state, "workbench/reject");
  ImGui::EndDisabled();
  ImGui::SameLine();
  const bool escape = std::any_of(c.keys.begin(), c.keys.end(), [](const KeyPress& k) { return k.key == GLFW_KEY_ESCAPE; });
  if (ImGui::Button("Leave") || escape) close(wb);  // the nudge not applied is dropped
  record(state, "workbench/leave");
  tooltip("back to the map, the view as it was (Esc); a nudge not applied is dropped");
  ImGui::Separator();
  ImGui::PopID();
}

bool handleLoopWorkbenchDrag(const session::Session& session, PanelState& state, const OrbitCamera& camera,
                             int viewport_height) {
  LoopWorkbenchState& wb = state.workbench;
  const ImGuiIO& io = ImGui::GetIO();
  if (wb.loop && handleGizmo(session, wb, camera)) return true;
  if (!wb.loop || !io.KeyCtrl || wb.align_queued || wb.align_requested) return false;
  const session::LoopClosure* loop = session.findLoop(*wb.loop);
  const session::Scan* target = loop ? session.findScan(loop->from) : nullptr;
  const auto pose = target ? target->bestPose() : std::nullopt;
  if (!pose) return false;
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ImGui::IsMouseReleased(ImGuiMouseButton_Left)) return false;
  const ImVec2 d = io.MouseDelta;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.f) && (d.x != 0.f || d.y != 0.f)) {
    if (io.KeyShift) {
      wb.nudge[3] = std::clamp(wb.nudge[3] + 0.5f * d.x, -180.f, 180.f);  // half a degree a pixel
    } else {
      // Screen right and screen up (away from the camera, in the ground plane), in the world.
      const float m = camera.metresPerPixel(std::max(1, viewport_height));
      const Eigen::Vector3d right(-std::sin(camera.yaw), std::cos(camera.yaw), 0.0);
      const Eigen::Vector3d away(-std::cos(camera.yaw), -std::sin(camera.yaw), 0.0);
      const Eigen::Vector3d world = m * (d.x * right - d.y * away);
      const Eigen::Vector3d local = pose->linear().transpose() * world;  // in the target's frame
      for (int i = 0; i < 3; ++i) wb.nudge[i] = std::clamp(wb.nudge[i] + static_cast<float>(local[i]), -20.f, 20.f);
    }
  }
  return true;
}

}  // namespace mapstation::gui
