// The soak's Session panel (see gui_soak_actions.hpp): the session reopened, recovered from its
// autosave, offered from its backup, and the per-scan show / hide / isolate of its scan list.
#include <gtest/gtest.h>

#include <fstream>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "run_mapstation.hpp"

namespace mapstation::test::soak {

namespace fs = std::filesystem;
using gui::GridTool;

void Soak::expectOpenedDisplay() {
  EXPECT_EQ(d_.app->state().scan_visibility.hiddenCount(d_.app->session()), 0u) << last_action << ": hidden scans come back on open";
}

void Soak::reopen() {
  if (d_.app->jobs().running() && pick(2)) cancelJob();
  // The Session panel's Open... (the file dialog starts at the folder typed, its Open takes it):
  // with unsaved edits it asks first (Discard, or Cancel and stay).
  d_.app->state().open_path = folder_.string();
  if (!drawn("session/open_dialog")) return;
  d_.scrollTo("session/open_dialog");
  // The dialog may not open (the click can land under an open popup): then nothing to confirm.
  if (!d_.click("session/open_dialog") || !drawn("filedialog/ok")) return;
  d_.click("filedialog/ok");
  d_.frames(2);
  if (d_.app->state().close_prompt) {
    const bool discard = pick(3) != 0;
    d_.click(discard ? "close/discard" : "close/cancel");
    d_.frames(2);
    if (!discard) return;
  }
  ++counts.reopened;
  d_.waitForClouds();
  expectOpenedDisplay();
  opened_ = fingerprint(d_.app->session());
}

void Soak::recoverAutosave() {
  gui::GuiApp& app = *d_.app;
  if (!app.hasUnsavedChanges()) paintStroke(GridTool::Obstacle);
  if (!app.hasUnsavedChanges()) return;
  // The autosave written (at once), then the session opened anew as after a crash.
  app.state().autosave = true;
  const float seconds = app.state().autosave_seconds;
  app.state().autosave_seconds = 0.f;
  d_.frames(2);
  app.autosaver().wait();
  d_.frames(1);
  app.state().autosave_seconds = seconds;
  if (app.jobs().running() && pick(2)) cancelJob();
  if (!app.openSession(folder_)) return;
  d_.waitForClouds();
  ++counts.reopened;
  expectOpenedDisplay();
  opened_ = fingerprint(app.session());
  if (!app.state().recover_prompt) return;
  static const char* answers[] = {"recover/recover", "recover/recover", "recover/discard", "recover/later"};
  const std::string answer = answers[pick(4)];
  last_action += " " + answer;
  d_.click(answer);
  d_.frames(2);
  if (answer == "recover/recover") {
    d_.waitForClouds();
    // What undoing everything must give back: the session as saved when the recovered state is
    // an undoable change on top of it, else the recovered state itself.
    if (!app.stack().canUndo()) opened_ = fingerprint(app.session());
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
  // An autosave's recover prompt of the session still open comes first (one modal at a time):
  // the backup prompt waits for its answer. Later keeps the autosave and changes nothing.
  if (prompted && app.state().recover_prompt) {
    EXPECT_FALSE(drawn("backup/open")) << last_action << ": two modal prompts at once";
    last_action += " recover/later";
    EXPECT_TRUE(press("recover/later")) << last_action;
    d_.frames(2);
  }
  std::string answer;
  if (prompted) {
    answer = pick(3) ? "backup/open" : "backup/cancel";
    last_action += " " + answer;
    const bool pressed = press(answer);
    d_.frames(2);
    // The prompt's buttons are drawn over everything: the press lands and the prompt closes.
    EXPECT_TRUE(pressed) << last_action << ": the prompt's button was not drawn";
    EXPECT_FALSE(app.state().backup_prompt) << last_action << ": the prompt stayed open after " << answer;
  }
  // session.json as it was (what a save of the backup would write).
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << saved;
  }
  ++counts.backups;
  if (answer == "backup/open") {
    d_.waitForClouds();
    EXPECT_TRUE(app.hasUnsavedChanges()) << last_action << ": the backup opens as unsaved changes (the session has "
                                         << app.session().scans.size() << " scans, recover prompt " << app.state().recover_prompt
                                         << ", close prompt " << app.state().close_prompt << ")";
    expectOpenedDisplay();
    if (!app.stack().canUndo()) opened_ = fingerprint(app.session());
  } else if (!app.hasSession()) {
    // No session now (the failed open closed it): open it again.
    open();
  }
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

}  // namespace mapstation::test::soak
