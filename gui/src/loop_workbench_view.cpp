// The loop workbench's scene: the two scans of the open loop alone, the target (`from`) at its
// best pose, the source (`to`) placed through the start guess (nudged) or the ICP result; every
// point of both (no budget). Opening saves the camera and frames the pair; closing restores it.
#include <algorithm>

#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/display_clouds.hpp"
#include "mapstation/gui/loop_workbench.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/gui/session_scene.hpp"

namespace mapstation::gui {
namespace {

session::Pose3 fromArray(const std::array<double, 16>& a) {
  session::Pose3 pose = session::Pose3::Identity();
  pose.matrix() = Eigen::Map<const Eigen::Matrix4d>(a.data());
  return pose;
}

// Where the source is drawn relative to the target: the result ("after ICP"), the pose Align
// started from ("before ICP"), or without a result the loop's measurement with the live nudge.
session::Pose3 shownMeasurement(const session::LoopClosure& loop, const LoopWorkbenchState& wb) {
  if (wb.align_result && !hasNudge(wb)) return fromArray(wb.show_after ? *wb.align_result : *wb.align_start);
  return nudgedMeasurement(loop.measurement, wb.nudge, wb.pivot);
}

constexpr std::uint64_t kGizmoKeyBase = 0x6a720000;  // the handle's four line layers

}  // namespace

std::optional<GizmoFrame> workbenchGizmoFrame(const session::Session& session, const LoopWorkbenchState& wb,
                                              const OrbitCamera& camera) {
  const session::LoopClosure* loop = wb.loop ? session.findLoop(*wb.loop) : nullptr;
  const session::Scan* target = loop ? session.findScan(loop->from) : nullptr;
  const auto target_pose = target ? target->bestPose() : std::nullopt;
  if (!target_pose) return std::nullopt;
  const session::Pose3 world_source = *target_pose * shownMeasurement(*loop, wb);
  const Eigen::Vector3d centre = world_source * Eigen::Vector3d(wb.pivot[0], wb.pivot[1], wb.pivot[2]);
  return makeGizmoFrame(centre.cast<float>(), target_pose->linear().cast<float>(), camera);
}

const Scene* LoopWorkbenchView::update(const session::Session& session, const DisplayCloudCache& clouds,
                                       PanelState& state, OrbitCamera& camera) {
  LoopWorkbenchState& wb = state.workbench;
  const session::LoopClosure* loop = wb.loop ? session.findLoop(*wb.loop) : nullptr;
  if (!loop) {
    pivot_of_ = nullptr;  // the next opening takes its source's centre again
    if (wb.was_open) {
      camera = wb.saved_camera;  // leaving puts the view back
      wb.was_open = false;
    }
    return nullptr;
  }
  if (!wb.was_open) {
    wb.saved_camera = camera;
    wb.was_open = true;
    state.request_frame = true;  // framed on this scene (the pair) by the camera requests
  }
  const session::Scan* target = session.findScan(loop->from);
  const session::Scan* source = session.findScan(loop->to);
  const auto target_pose = target ? target->bestPose() : std::nullopt;
  scene_ = Scene();
  scene_.coloring = state.coloring;
  scene_.point_budget = 0;  // both scans whole, whatever the budget
  if (!target_pose) return &scene_;  // nothing to place them by: an empty view
  // The source's centre, once per cloud (the nudge's yaw pivot, the handle's place). Taken while no
  // nudge is pending, so a guess on the screen never jumps when the cloud arrives.
  if (const auto points = source ? clouds.get(source->id) : nullptr; points && points.get() != pivot_of_ && !hasNudge(wb)) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& p : *points) sum += p.head<3>().cast<double>();
    const Eigen::Vector3f mean = (sum / static_cast<double>(std::max<std::size_t>(1, points->size()))).cast<float>();
    wb.pivot = {mean.x(), mean.y(), mean.z()};
    pivot_of_ = points.get();
  }
  const session::Pose3 world_source = *target_pose * shownMeasurement(*loop, wb);
  auto add = [&](const session::Scan* scan, const session::Pose3& pose, const Rgba& color) {
    auto points = scan ? clouds.get(scan->id) : nullptr;
    if (!points) return;
    PointLayer layer;
    layer.key = static_cast<std::uint64_t>(scan->id);
    layer.revision = session.revisions.scans;
    layer.points = withoutDeletedPoints(session, scan->id, std::move(points), layer.revision);  // crop edits, as Align sees them
    layer.model = pose.matrix().cast<float>();
    layer.color = color;
    layer.override_color = true;
    layer.point_size = state.point_size + 1.0f;
    layer.pick_id = encodePick(PickKind::Scan, scan->id);
    scene_.points.push_back(std::move(layer));
  };
  add(target, *target_pose, palette::kSelectionFrom);
  add(source, world_source, palette::kSelectionTo);
  // The two origins joined, so the offset between the scans reads even when they overlap.
  LineLayer link;
  link.key = 30;
  link.on_top = true;
  link.vertices.push_back({target_pose->translation().cast<float>(), palette::kProposedLoop, 0});
  link.vertices.push_back({world_source.translation().cast<float>(), palette::kProposedLoop, 0});
  std::array<float, 6> ends{};
  std::copy_n(link.vertices[0].position.data(), 3, ends.begin());
  std::copy_n(link.vertices[1].position.data(), 3, ends.begin() + 3);
  if (ends != link_ends_) ++link_revision_;  // a new upload only when the line moved
  link_ends_ = ends;
  link.revision = link_revision_;
  scene_.lines.push_back(std::move(link));
  // The move / rotate handle over the source, the part under the cursor (or dragged) lit. Not in
  // a frame that frames the camera: its size follows the camera, so it would widen the framing.
  const auto frame = state.request_frame ? std::nullopt : workbenchGizmoFrame(session, wb, camera);
  if (frame) {
    const GizmoPart lit = wb.gizmo_drag.part != GizmoPart::None ? wb.gizmo_drag.part : wb.gizmo_hover;
    std::array<float, 14> drawn{};
    std::copy_n(frame->centre.data(), 3, drawn.begin());
    std::copy_n(frame->axes.data(), 9, drawn.begin() + 3);
    drawn[12] = frame->arrow_length;
    drawn[13] = static_cast<float>(lit);
    if (drawn != gizmo_drawn_) ++gizmo_revision_;
    gizmo_drawn_ = drawn;
    for (auto& layer : gizmoLayers(*frame, lit, kGizmoKeyBase, gizmo_revision_)) scene_.lines.push_back(std::move(layer));
  }
  return &scene_;
}

}  // namespace mapstation::gui
