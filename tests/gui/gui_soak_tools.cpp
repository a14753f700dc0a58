// The soak actions for the tools of #18 (see gui_soak_actions.hpp): the loop workbench, Measure,
// per-scan visibility, Crop, Export through the file dialog, overlays and legend, the backup
// prompt. Each goes through the GUI test driver by the hit boxes the panels record, and checks
// what the tool promises (a display setting is no session edit, an export writes its file and
// changes nothing, a reopen shows every scan again).
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <fstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::test::soak {

namespace fs = std::filesystem;

bool Soak::noJobs() { return !d_.app->jobs().running() && !d_.app->exporter().running(); }

void Soak::expectOpenedDisplay() {
  EXPECT_EQ(d_.app->state().scan_visibility.hiddenCount(d_.app->session()), 0u) << last_action << ": hidden scans come back on open";
}

void Soak::ctrlDrag(bool ctrl) {
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = inView();
  // Half the drags start beside a scan's origin (where its points are), the others anywhere.
  const auto& scans = d_.app->session().scans;
  const auto pose = scans.empty() ? std::nullopt : scans[static_cast<std::size_t>(pick(static_cast<int>(scans.size())))].bestPose();
  if (pose && pick(2)) {
    const Eigen::Vector2f px = gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight,
                                                  Eigen::Vector3f(pose->translation().cast<float>()));
    io.MousePos = ImVec2(px.x() - 40.f, px.y() - 40.f);
  }
  io.KeyCtrl = ctrl;
  d_.frame();
  io.MouseDown[0] = true;
  d_.frame();
  const float dx = static_cast<float>(pick(61) - 30), dy = static_cast<float>(pick(61) - 30);
  for (int i = 0, n = 2 + pick(4); i < n; ++i) {
    io.MousePos.x += dx;
    io.MousePos.y += dy;
    d_.frame();
  }
  io.MouseDown[0] = false;
  d_.frame();
  io.KeyCtrl = false;
  d_.frame();
}

void Soak::loopWorkbench() {
  gui::PanelState& st = d_.app->state();
  if (!st.workbench.loop) {
    if (!selectLoop(pick(16)) || !press("workbench/open")) return;
    ++counts.workbench;
  }
  static const char* fields[] = {"workbench/nudge_x", "workbench/nudge_y", "workbench/nudge_z", "workbench/nudge_w"};
  const std::string field = fields[pick(4)];
  switch (pick(10)) {
    case 0:
    case 1:
      if (drawn(field)) {  // the field's - or + button (the right end of its hit box)
        d_.scrollTo(field);
        const auto b = d_.box(field);
        const float h = b[3] - b[1];
        const float x = b[2] - (pick(2) ? 0.5f : 1.5f) * h;
        for (int i = 0, n = 1 + pick(3); i < n; ++i) d_.clickAt(ImVec2(x, 0.5f * (b[1] + b[3])));
      }
      break;
    case 2: {
      static const char* values[] = {"0.3", "-2", "1e30", "nan", "-1e30", "45", "720", "inf"};
      typeInto(field, values[pick(static_cast<int>(std::size(values)))]);
      break;
    }
    case 3: ctrlDrag(true); break;  // the nudge by hand
    case 4: press("workbench/align"); break;
    case 5: press(pick(2) ? "workbench/before" : "workbench/after"); break;
    case 6: press("workbench/reset_nudge"); break;
    case 7: press("workbench/accept"); break;
    case 8: press("workbench/reject"); break;
    default: press("workbench/leave"); break;
  }
  timePasses(1 + pick(4));
}

void Soak::measure() {
  gui::PanelState& st = d_.app->state();
  if (!st.measure.active || pick(4) == 0) {
    if (pick(2)) {
      d_.tap(GLFW_KEY_M);
    } else {
      if (!drawn("view/measure") && d_.has("header/view")) press("header/view");
      press("view/measure");
    }
  }
  // Clicks on a scan's origin (its points are near) or anywhere in the view.
  const auto& scans = d_.app->session().scans;
  for (int i = 0, n = 1 + pick(3); i < n; ++i) {
    const std::size_t s = static_cast<std::size_t>(pick(static_cast<int>(std::max<std::size_t>(scans.size(), 1))));
    const auto pose = s < scans.size() ? scans[s].bestPose() : std::nullopt;
    if (pose && pick(2)) {
      const Eigen::Vector2f px = gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight,
                                                    Eigen::Vector3f(pose->translation().cast<float>()));
      d_.clickAt(ImVec2(px.x() + static_cast<float>(pick(21) - 10), px.y() + static_cast<float>(pick(21) - 10)));
    } else {
      d_.clickAt(inView());
    }
  }
  if (pick(4) == 0) press("measure/clear");
  if (pick(4) == 0) press("measure/done");
  ++counts.measured;
}

void Soak::scanVisibility() {
  const bool idle = noJobs();
  const std::string before = fingerprint(d_.app->session());
  const bool unsaved = d_.app->hasUnsavedChanges();
  const auto& scans = d_.app->session().scans;
  if (scans.empty()) return;
  if (!drawn("session/scans/show_all") && !drawn("session/scan/0/shown")) press("session/scans");
  const std::string scan = "session/scan/" + std::to_string(scans[static_cast<std::size_t>(pick(static_cast<int>(scans.size())))].id);
  switch (pick(5)) {
    case 0:
    case 1: press(scan + "/shown"); break;
    case 2:
    case 3: press(scan + "/isolate"); break;
    default: press("session/scans/show_all"); break;
  }
  d_.frame();
  ++counts.visibility;
  if (idle && noJobs()) {
    EXPECT_EQ(fingerprint(d_.app->session()), before) << last_action << ": showing or hiding a scan is no session edit";
    EXPECT_EQ(d_.app->hasUnsavedChanges(), unsaved) << last_action;
  }
}

void Soak::crop() {
  gui::PanelState& st = d_.app->state();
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
  if (pick(6) == 0) press("crop/selected_only");
  if (!st.crop.polygon) {
    ctrlDrag(false);  // the box
  } else {
    for (int i = 0, n = 1 + pick(6); i < n; ++i) d_.clickAt(inView());
    switch (pick(3)) {
      case 0: d_.key(GLFW_KEY_ENTER); break;
      case 1: d_.key(GLFW_KEY_ESCAPE); break;
      default: press("crop/close_polygon"); break;
    }
  }
  d_.frames(2);
  const std::size_t deletions = d_.app->session().point_deletions.size();
  const bool selected = st.crop.selected_points > 0 && d_.app->cropTool().selection();
  switch (pick(4)) {
    case 0: press("crop/delete"); break;
    case 1: d_.tap(GLFW_KEY_DELETE); break;
    case 2: press("crop/clear"); break;
    default: break;  // the selection kept
  }
  d_.frames(3);
  ++counts.crops;
  if (d_.app->session().point_deletions.size() > deletions) {
    ++counts.crops_deleted;
    EXPECT_TRUE(selected) << last_action << ": points deleted without a selection";
    EXPECT_TRUE(d_.app->stack().canUndo()) << last_action << ": a crop is an undoable edit";
    EXPECT_TRUE(d_.app->hasUnsavedChanges()) << last_action;
  }
  for (const auto& deletion : d_.app->session().point_deletions) {
    EXPECT_NE(d_.app->session().findScan(deletion.scan), nullptr) << last_action << ": a deletion of scan " << deletion.scan;
    EXPECT_GE(deletion.outline.size(), 3u) << last_action;
  }
  if (pick(2)) d_.tap(GLFW_KEY_C);  // the tool left (or not)
}

void Soak::exportPart() {
  if (export_dir_.empty()) export_dir_ = freshTempDir(folder_.filename().string() + "_export");
  gui::PanelState& st = d_.app->state();
  if (!drawn("export/map") && d_.has("export/header")) press("export/header");
  static const char* parts[] = {"map", "poses", "poses", "grid", "plan"};
  const std::string part = parts[pick(static_cast<int>(std::size(parts)))];
  if (pick(3) == 0) st.export_ui.pose_format = pick(3);  // the format combos' choice
  if (pick(3) == 0) st.export_ui.plan_format = pick(5);
  const std::string widget = "export/" + part;
  const auto why = st.export_ui.disabled.find(part);
  if (!drawn(widget) || (why != st.export_ui.disabled.end() && !why->second.empty())) return;
  const bool idle = noJobs();
  const std::string before = fingerprint(d_.app->session());
  const bool unsaved = d_.app->hasUnsavedChanges();
  d_.scrollTo(widget);
  d_.click(widget);
  if (!st.file_dialog.open) return;
  typeInto("filedialog/path", export_dir_.string());
  const std::string name = "soak-" + std::to_string(counts.exports) + "-" + part;
  typeInto("filedialog/name", name);
  if (pick(5) == 0) {  // changed their mind
    press("filedialog/cancel");
    EXPECT_FALSE(st.file_dialog.open) << last_action << ": Cancel closes the file dialog";
    return;
  }
  const bool in_folder = st.file_dialog.folder == export_dir_;
  press("filedialog/ok");
  d_.frames(2);
  for (int i = 0; i < 6000 && d_.app->exporter().running(); ++i) timePasses(1);
  d_.frames(3);
  ++counts.exports;
  if (!in_folder || st.file_dialog.open) {
    // Something in the dialog did not take (a stale box): its state says why; close it.
    if (st.file_dialog.open) press("filedialog/cancel");
    return;
  }
  bool written = false;
  for (const auto& entry : fs::directory_iterator(export_dir_)) written |= entry.path().filename().string().rfind(name, 0) == 0;
  EXPECT_TRUE(written) << last_action << ": no " << name << "* in " << export_dir_ << " (" << (st.log.empty() ? std::string() : st.log.back().text) << ")";
  if (idle && !d_.app->jobs().running()) {
    EXPECT_EQ(fingerprint(d_.app->session()), before) << last_action << ": an export changes nothing";
    EXPECT_EQ(d_.app->hasUnsavedChanges(), unsaved) << last_action << ": an export does not mark the session changed";
  }
}

void Soak::overlayToggle() {
  const bool idle = noJobs();
  const std::string before = fingerprint(d_.app->session());
  const bool unsaved = d_.app->hasUnsavedChanges();
  if (!drawn("view/overlay/grid") && d_.has("header/view")) press("header/view");
  static const char* widgets[] = {"view/overlay/grid", "view/overlay/plan", "view/overlay/trajectory", "view/overlay/loops", "view/legend"};
  const std::string widget = widgets[pick(static_cast<int>(std::size(widgets)))];
  if (drawn(widget)) d_.clickAt(d_.centre(widget));
  d_.frame();
  ++counts.overlays;
  if (idle && noJobs()) {
    EXPECT_EQ(fingerprint(d_.app->session()), before) << last_action << ": an overlay is no session edit";
    EXPECT_EQ(d_.app->hasUnsavedChanges(), unsaved) << last_action;
  }
}

void Soak::backupPrompt() {
  gui::GuiApp& app = *d_.app;
  if (!noJobs() && pick(2)) cancelJob();
  d_.waitForJob();
  // The session as saved, as its backup; session.json cut short as by a crash mid-write.
  const fs::path file = folder_ / session::kSessionFileName, backup = folder_ / session::kSessionBackupFileName;
  const std::string saved = readFileText(file);
  fs::copy_file(file, backup, fs::copy_options::overwrite_existing);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << saved.substr(0, saved.size() / 2);
  }
  app.openSession(folder_);
  d_.frames(2);
  const bool prompted = app.state().backup_prompt;
  EXPECT_TRUE(prompted) << last_action << ": an unreadable session.json beside a readable .bak offers the backup";
  std::string answer;
  if (prompted) {
    answer = pick(3) ? "backup/open" : "backup/cancel";
    last_action += " " + answer;
    press(answer);
    d_.frames(2);
  }
  // session.json as it was (what a save of the backup would write).
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << saved;
  }
  ++counts.backups;
  if (answer == "backup/open") {
    d_.waitForClouds();
    EXPECT_TRUE(app.hasUnsavedChanges()) << last_action << ": the backup opens as unsaved changes";
    expectOpenedDisplay();
    if (!app.stack().canUndo()) opened_ = fingerprint(app.session());
  } else if (!app.hasSession()) {
    // No session now (the failed open closed it): open it again.
    open();
  }
}

}  // namespace mapstation::test::soak
