// The soak's Crop section (see gui_soak_actions.hpp): the tool on, a box or polygon around drawn
// points (a point of a shown scan projected as the renderer draws it, so the selection takes
// something), Delete, Clear, the undo and redo of a deletion, and the checks of a crop edit: the
// session's point_deletions grow by one undoable edit, the scene draws fewer points of the scans it
// touched, and an undo gives back the session and the points as they were.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <map>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/map_editor_ui.hpp"
#include "mapstation/gui/pick_id.hpp"

namespace mapstation::test::soak {
namespace {

// The points the last scene draws of each scan (its layer's points: the crop filters them).
std::map<std::uint64_t, std::size_t> drawnPointsByScan(const gui::Scene& scene) {
  std::map<std::uint64_t, std::size_t> n;
  for (const gui::PointLayer& layer : scene.points) {
    if (layer.points && gui::decodePick(layer.pick_id).kind == gui::PickKind::Scan) n[layer.key] += layer.points->size();
  }
  return n;
}

}  // namespace

std::optional<ImVec2> Soak::drawnPointPixel() {
  const gui::Scene& scene = d_.app->sceneCache().last();
  std::vector<const gui::PointLayer*> layers;
  for (const gui::PointLayer& layer : scene.points) {
    if (layer.points && !layer.points->empty() && gui::decodePick(layer.pick_id).kind == gui::PickKind::Scan) layers.push_back(&layer);
  }
  if (layers.empty()) return std::nullopt;
  // The renderer draws the same leading fraction of every layer (the budget's prefix).
  const std::size_t total = scene.totalPoints();
  const double keep = scene.point_budget > 0 && total > scene.point_budget
                          ? static_cast<double>(scene.point_budget) / static_cast<double>(total)
                          : 1.0;
  const auto& v = d_.app->state().map_viewport;
  const float x0 = std::max(v[0], 410.f) + 30.f, x1 = GuiTestDriver::kWidth - 30.f;
  const float y0 = 40.f, y1 = GuiTestDriver::kHeight - GuiTestDriver::kLogHeight - 30.f;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const gui::PointLayer& layer = *layers[static_cast<std::size_t>(pick(static_cast<int>(layers.size())))];
    const std::size_t drawn_n = std::max<std::size_t>(1, std::min(layer.points->size(), static_cast<std::size_t>(std::ceil(keep * static_cast<double>(layer.points->size())))));
    const Eigen::Vector4f& p = (*layer.points)[static_cast<std::size_t>(pick(static_cast<int>(drawn_n)))];
    const Eigen::Vector3f world = (layer.model * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f)).head<3>();
    if (world.z() > scene.clip_above) continue;
    const Eigen::Vector2f px = gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight, world);
    if (std::isfinite(px.x()) && std::isfinite(px.y()) && px.x() >= x0 && px.x() <= x1 && px.y() >= y0 && px.y() <= y1) {
      return ImVec2(px.x(), px.y());
    }
  }
  return std::nullopt;
}

void Soak::crop() {
  gui::PanelState& st = d_.app->state();
  // The crop selects in the map's scene: not while the workbench replaces it, and mostly in a view
  // that draws the scans' points.
  if (st.workbench.loop && pick(4) != 0) press("workbench/leave");
  if (pick(2) && st.view != gui::View::Map) d_.tap(GLFW_KEY_1);
  // With a grid tool the left button paints: the Map section's Navigate first (most of the time).
  if (st.editor.tool != gui::GridTool::Navigate && pick(4) != 0) st.editor.tool = gui::GridTool::Navigate;
  if (!drawn("crop/tool") && d_.has("header/crop")) press("header/crop");
  if (!st.crop.active) {
    if (pick(2)) {
      d_.tap(GLFW_KEY_C);
    } else {
      press("crop/tool");
    }
  }
  if (!st.crop.active) return;
  if (pick(3) == 0) press(pick(2) ? "crop/box" : "crop/polygon");
  // "Selected scan only" on now and then, and mostly off again the next time.
  if (st.crop.selected_scan_only ? pick(3) != 0 : pick(6) == 0) press("crop/selected_only");
  // Around a drawn point (most shapes), or anywhere in the view.
  const std::optional<ImVec2> at = pick(5) != 0 ? drawnPointPixel() : std::nullopt;
  const float r = 4.f + static_cast<float>(pick(40));
  ImGuiIO& io = ImGui::GetIO();
  if (!st.crop.polygon) {
    if (at) {  // a box drag from one corner around the point to the other
      const bool flip = pick(2);
      io.MousePos = ImVec2(at->x + (flip ? r : -r), at->y - r);
      d_.frame();
      io.MouseDown[0] = true;
      d_.frame();
      for (int k = 1; k <= 3; ++k) {
        io.MousePos = ImVec2(at->x + (flip ? r : -r) * (1.f - 2.f * k / 3.f), at->y - r + 2.f * r * k / 3.f);
        d_.frame();
      }
      io.MouseDown[0] = false;
      d_.frame();
    } else {
      ctrlDrag(false);
    }
  } else {
    const int n = 1 + pick(6);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      d_.clickAt(at ? ImVec2(at->x + r * static_cast<float>(std::cos(a)), at->y + r * static_cast<float>(std::sin(a))) : inView());
    }
    switch (pick(3)) {
      case 0: d_.key(GLFW_KEY_ENTER); break;
      case 1: d_.key(GLFW_KEY_ESCAPE); break;
      default: press("crop/close_polygon"); break;
    }
  }
  d_.frames(2);
  // A deletion waits for no job: most of the time the job ends (or is cancelled) first.
  if (d_.app->jobs().running() && pick(4) != 0) {
    if (pick(3) == 0) cancelJob();
    d_.waitForJob();
    d_.frames(2);
  }
  const session::Session& s = d_.app->session();
  const std::size_t deletions = s.point_deletions.size();
  const bool selected = st.crop.selected_points > 0 && d_.app->cropTool().selection();
  if (selected) ++counts.crop_selections;
  const std::size_t selected_scans = st.crop.selected_scans;
  const std::string before = fingerprint(s);
  const bool unsaved = d_.app->hasUnsavedChanges();
  const auto points_before = drawnPointsByScan(d_.app->sceneCache().last());
  switch (pick(5)) {
    case 0:
    case 1: press("crop/delete"); break;
    case 2: d_.tap(GLFW_KEY_DELETE); break;
    case 3: press("crop/clear"); break;
    default: break;  // the selection kept
  }
  d_.frames(3);
  ++counts.crops;
  if (s.point_deletions.size() > deletions) {
    ++counts.crops_deleted;
    EXPECT_EQ(s.point_deletions.size(), deletions + selected_scans) << last_action << ": one removal volume per scan selected";
    EXPECT_TRUE(selected) << last_action << ": points deleted without a selection";
    ASSERT_TRUE(d_.app->stack().canUndo()) << last_action << ": a crop is an undoable edit";
    EXPECT_NE(d_.app->stack().undoLabel().find("crop"), std::string::npos) << last_action << ": " << d_.app->stack().undoLabel();
    EXPECT_TRUE(d_.app->hasUnsavedChanges()) << last_action;
    // What the view shows: fewer points of every scan the edit touched, the others as they were.
    const auto points_after = drawnPointsByScan(d_.app->sceneCache().last());
    for (std::size_t i = deletions; i < s.point_deletions.size(); ++i) {
      const auto scan = static_cast<std::uint64_t>(s.point_deletions[i].scan);
      if (!points_before.count(scan)) continue;  // hidden meanwhile
      EXPECT_LT(points_after.count(scan) ? points_after.at(scan) : 0u, points_before.at(scan))
          << last_action << ": scan " << scan << " draws as many points after the crop";
    }
    // The undo (Ctrl+Z) of half the deletions gives back the session and the points; a redo in
    // half of those deletes them again.
    if (pick(2)) {
      const std::string after = fingerprint(s);
      undoOrRedo(true);
      d_.frames(2);
      ++counts.crops_undone;
      EXPECT_EQ(s.point_deletions.size(), deletions) << last_action << ": the undo of a crop";
      EXPECT_EQ(fingerprint(s), before) << last_action << ": the undo of a crop gives back the session";
      EXPECT_EQ(d_.app->hasUnsavedChanges(), unsaved) << last_action;
      EXPECT_EQ(drawnPointsByScan(d_.app->sceneCache().last()), points_before) << last_action << ": the undo of a crop draws every point again";
      if (pick(2)) {
        undoOrRedo(false);
        d_.frames(2);
        EXPECT_EQ(fingerprint(s), after) << last_action << ": the redo of a crop";
        EXPECT_EQ(drawnPointsByScan(d_.app->sceneCache().last()), points_after) << last_action << ": the redo of a crop";
      }
    }
  }
  for (const auto& deletion : s.point_deletions) {
    EXPECT_NE(s.findScan(deletion.scan), nullptr) << last_action << ": a deletion of scan " << deletion.scan;
    EXPECT_GE(deletion.outline.size(), 3u) << last_action;
  }
  if (pick(2)) d_.tap(GLFW_KEY_C);  // the tool left (or not)
}

}  // namespace mapstation::test::soak
