// The soak's Export section (see gui_soak_actions.hpp): a part's Export button, the file dialog
// into the soak's temp folder, Save or Cancel, and the checks that the file is written and the
// session unchanged.
#include <gtest/gtest.h>
#include <imgui.h>

#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "test_data.hpp"

namespace mapstation::test::soak {

namespace fs = std::filesystem;

void Soak::exportPart() {
  if (export_dir_.empty()) export_dir_ = freshTempDir(folder_.filename().string() + "_export");
  gui::PanelState& st = d_.app->state();
  if (!drawn("export/map") && d_.has("export/header")) press("export/header");
  if (pick(3) == 0) st.export_ui.pose_format = pick(3);  // the format combos' choice
  if (pick(3) == 0) st.export_ui.plan_format = pick(5);
  if (pick(4) == 0) st.export_ui.map_format = pick(3);
  if (pick(2) == 0) st.export_ui.pose_set = pick(4);  // initial, odometry, optimized, refined
  // One of the parts the panel offers now (a part the session lacks is disabled, with its reason).
  if (!drawn("export/map")) return;
  std::vector<std::string> enabled;
  for (const char* part : {"map", "poses", "grid", "plan"}) {
    const auto why = st.export_ui.disabled.find(part);
    if (d_.has(std::string("export/") + part) && (why == st.export_ui.disabled.end() || why->second.empty())) enabled.push_back(part);
  }
  if (enabled.empty()) return;
  const std::string part = enabled[static_cast<std::size_t>(pick(static_cast<int>(enabled.size())))];
  const std::string widget = "export/" + part;
  last_action += " " + part;
  // An export running already: the button waits for it (one export at a time).
  for (int i = 0; i < 6000 && d_.app->exporter().running(); ++i) timePasses(1);
  const bool idle = noJobs();
  const std::string before = fingerprint(d_.app->session());
  const bool unsaved = d_.app->hasUnsavedChanges();
  // A popup left open (a combo's list) takes the wheel and the next click: Esc closes it first.
  const auto popupOpen = [] { return ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel); };
  if (popupOpen()) d_.key(GLFW_KEY_ESCAPE);
  const bool popup = popupOpen();
  if (!press(widget)) return;
  const ImVec2 clicked = ImGui::GetIO().MousePos;  // where the driver pressed: the box's centre as last drawn
  d_.frame();
  // The click reached the button when the panel showed it (its box inside the panel's visible
  // part; a very long panel can keep it below, under the log), no prompt lay over it, and the
  // button was still under the cursor: a job that starts or ends can move the panel's lower part
  // by a row between the frame that placed the cursor and the frame of the click.
  const auto b = d_.box(widget);
  const bool prompted = st.close_prompt || st.recover_prompt || st.backup_prompt;
  const bool under = clicked.x >= b[0] && clicked.x <= b[2] && clicked.y >= b[1] && clicked.y <= b[3];
  const bool reached = b[1] > 30.f && b[3] < st.map_viewport[3] - 10.f && !prompted && !popup && under;
  if (reached) {
    EXPECT_TRUE(st.file_dialog.open) << last_action << ": an enabled Export button opens the file dialog (button at " << b[1]
                                     << ".." << b[3] << ", log: " << (st.log.empty() ? std::string() : st.log.back().text) << ")";
  }
  if (!st.file_dialog.open) return;
  typeInto("filedialog/path", export_dir_.string());
  const std::string name = "soak-" + std::to_string(counts.actions) + "-" + part;  // new at every export
  typeInto("filedialog/name", name);
  if (pick(5) == 0) {  // changed their mind
    press("filedialog/cancel");
    EXPECT_FALSE(st.file_dialog.open) << last_action << ": Cancel closes the file dialog";
    ++counts.exports_cancelled;
    return;
  }
  EXPECT_EQ(st.file_dialog.folder, export_dir_) << last_action << ": the folder typed into the file dialog";
  press("filedialog/ok");
  d_.frames(2);
  for (int i = 0; i < 6000 && d_.app->exporter().running(); ++i) timePasses(1);
  d_.frames(3);
  EXPECT_FALSE(st.file_dialog.open) << last_action << ": Save closes the file dialog";
  if (st.file_dialog.open) {
    press("filedialog/cancel");
    return;
  }
  std::uintmax_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(export_dir_)) {
    if (entry.path().filename().string().rfind(name, 0) == 0 && entry.is_regular_file()) bytes += entry.file_size();
  }
  EXPECT_GT(bytes, 0u) << last_action << ": no " << name << "* written in " << export_dir_ << " ("
                       << (st.log.empty() ? std::string() : st.log.back().text) << ")";
  if (bytes > 0) {
    ++(part == "map" ? counts.exports_map : part == "poses" ? counts.exports_poses : part == "grid" ? counts.exports_grid : counts.exports_plan);
  }
  if (idle && !d_.app->jobs().running()) {
    EXPECT_EQ(fingerprint(d_.app->session()), before) << last_action << ": an export changes nothing";
    EXPECT_EQ(d_.app->hasUnsavedChanges(), unsaved) << last_action << ": an export does not mark the session changed";
  }
}

}  // namespace mapstation::test::soak
