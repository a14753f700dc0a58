#include "mapstation/gui/map_view.hpp"

#include <imgui.h>

#include <algorithm>

#include "mapstation/gui/loop_workbench_pick.hpp"  // pick display (#18)
#include "mapstation/gui/panels.hpp"

namespace mapstation::gui {
namespace {

// A click on an edge of the pose graph means the scan at its nearer end on the screen, so a pick
// on the trajectory chooses a scan in every view (the graph view draws its edges over the vertices).
Pick nearerEndOfEdge(const session::Session& session, const OrbitCamera& camera, int width, int height, const Pick& pick,
                     float px, float py) {
  const auto i = static_cast<std::size_t>(pick.id);
  if (pick.kind != PickKind::Edge || i >= session.edges.size()) return pick;
  const auto& e = session.edges[i];
  const session::Scan* a = session.findScan(e.from);
  const session::Scan* b = session.findScan(e.to);
  const auto pa = a ? a->bestPose() : std::nullopt, pb = b ? b->bestPose() : std::nullopt;
  if (!pa || !pb) return pick;
  const Eigen::Matrix4f vp = camera.viewProjection(std::max(1, width), std::max(1, height));
  auto squaredPixelsTo = [&](const session::Pose3& pose) {
    const Eigen::Vector4f clip = vp * pose.translation().cast<float>().homogeneous();
    const float x = (clip.x() / clip.w() + 1.f) * 0.5f * static_cast<float>(width);
    const float y = (1.f - clip.y() / clip.w()) * 0.5f * static_cast<float>(height);
    return (x - px) * (x - px) + (y - py) * (y - py);
  };
  Pick scan;
  scan.kind = PickKind::Vertex;
  scan.id = squaredPixelsTo(*pa) <= squaredPixelsTo(*pb) ? e.from : e.to;
  return scan;
}

}  // namespace

void applyPick(const session::Session& session, const Pick& pick, PanelState& state, UiCommands& commands) {
  switch (pick.kind) {
    case PickKind::Scan:
    case PickKind::Vertex: {
      if (state.adding_loop) {
        if (state.add_loop_picks.empty() || state.add_loop_picks.back() != pick.id) state.add_loop_picks.push_back(pick.id);
        if (state.add_loop_picks.size() == 2) {
          const auto loop = loopFromCurrentEstimate(session, state.add_loop_picks[0], state.add_loop_picks[1]);
          if (loop) {
            commands.edits.push_back(session::makeAddLoopCommand(*loop));
          } else {
            state.addLog(LogLevel::Warning, "cannot add a loop between those scans (same scan, or one has no pose)");
          }
          state.adding_loop = false;
          state.add_loop_picks.clear();
        }
        return;
      }
      state.selected_scan = pick.id;
      state.selected_loop.reset();
      state.addLog(LogLevel::Info, "scan " + std::to_string(pick.id) + " selected");
      return;
    }
    case PickKind::Loop:
      state.selected_loop = pick.id;
      state.selected_scan.reset();
      return;
    case PickKind::Edge: {
      const auto i = static_cast<std::size_t>(pick.id);
      if (i < session.edges.size()) {
        const auto& e = session.edges[i];
        state.addLog(LogLevel::Info, "edge " + std::to_string(i) + ": " + e.kind + " " + std::to_string(e.from) + " - " +
                                         std::to_string(e.to));
      }
      return;
    }
    case PickKind::Grid:
    case PickKind::Plan:
      return;
    case PickKind::None:
      if (!state.adding_loop) {
        state.selected_loop.reset();
        state.selected_scan.reset();
      }
      return;
  }
}

void handleMapViewInput(const session::Session& session, const Renderer& renderer, OrbitCamera& camera,
                        PanelState& state, UiCommands& commands) {
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 d = io.MouseDelta;
  const bool moved = d.x != 0.f || d.y != 0.f;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) && moved) {
    if (io.KeyShift) {
      camera.pan(d.x, d.y, renderer.height());
    } else {
      camera.orbit(d.x, d.y);
      camera.orthographic = false;  // orbiting leaves the top view
    }
  }
  if ((ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) && moved) {
    camera.pan(d.x, d.y, renderer.height());
  }
  // The wheel zooms about the cursor, so the point under it stays put (pixels of the framebuffer).
  if (io.MouseWheel != 0.f) {
    const float sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
    camera.zoomAt(io.MouseWheel, io.MousePos.x * sx, io.MousePos.y * sy, renderer.width(), renderer.height());
  }
  // A click is a release close to where the button went down.
  if (state.measure.active) return;  // Measure (#18) takes the clicks (drawMeasureTool)
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < 16.f) {
    const float sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
    const float px = io.MousePos.x * sx, py = io.MousePos.y * sy;
    Pick pick = renderer.pickNear(static_cast<int>(px), static_cast<int>(py), 5);
    if (pick.kind == PickKind::Edge && state.adding_loop) {
      pick = nearerEndOfEdge(session, camera, renderer.width(), renderer.height(), pick, px, py);
    }
    // Pick display (#18): a click on the trajectory means the nearest scan along it.
    pick = nearestScanOnTrajectory(session, camera, renderer.width(), renderer.height(), pick, px, py);
    applyPick(session, pick, state, commands);
  }
}

}  // namespace mapstation::gui
