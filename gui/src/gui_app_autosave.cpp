// GuiApp's autosave and recovery, on top of the session document (core/session
// session_document.hpp, which does the work and is tested without the GUI). After
// state().autosave_seconds of unsaved edits a worker writes the copies: the session to
// session.autosave.json and an edited grid beside it (session.autosave.grid.yaml); session.json,
// the map and the plan stay as saved. Opening a session with an autosave asks Recover / Discard /
// Later (offerRecovery); Recover takes the autosave (grid and plan included) as one undoable change,
// unsaved until the operator saves.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include "mapstation/gui/gui_app.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/session/autosave.hpp"
#include "mapstation/session/session_backup.hpp"

namespace mapstation::gui {

void GuiApp::discardAutosaves(const std::filesystem::path& folder) {
  autosaver_.wait();  // one being written would come back after the removal
  if (autosaver_.takeFinished()) autosave_result_.reset();
  try {
    session::discardAutosave(folder);
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Warning, std::string("cannot remove the autosave: ") + e.what());
  }
}

void GuiApp::autosaveTick() {
  if (autosaver_.takeFinished()) {
    autosaver_.wait();
    if (!autosaver_.error().empty()) {
      state_.addLog(LogLevel::Error, "autosave failed: " + autosaver_.error());
    } else if (autosave_result_) {
      state_.addLog(LogLevel::Info, "autosaved the unsaved changes to " + *autosave_result_ + " (session.json untouched)");
    }
  }
  if (!has_session_ || !state_.autosave || session_.folder.empty() || !hasUnsavedChanges() || editor_->stroking()) {
    if (!hasUnsavedChanges()) dirty_timing_ = false;
    return;
  }
  if (!document_.autosaveNeeded()) return;  // nothing new since the last autosave
  const auto now = clock_();
  if (!dirty_timing_) {
    dirty_timing_ = true;
    dirty_since_ = now;
  }
  const auto due = std::chrono::duration<double>(std::max(0.f, state_.autosave_seconds));
  if (now - dirty_since_ < due || autosaver_.running()) return;
  // The worker writes from a snapshot (the grid shared, not copied): the operator goes on editing.
  const auto snapshot = document_.autosaveSnapshot();
  auto result = std::make_shared<std::string>();
  autosave_result_ = result;
  autosaver_.start("autosave", [snapshot, result](pipeline::Progress&) {
    session::writeAutosave(*snapshot);
    *result = (snapshot->folder / session::kAutosaveFileName).string();
  });
  document_.autosaved(document_.changeSerial());
  dirty_timing_ = false;
}

void GuiApp::offerRecovery() {
  const session::AutosaveInfo info = document_.inspectAutosave();
  recover_possible_ = info.state == session::AutosaveState::Recoverable || info.state == session::AutosaveState::Stale;
  std::string text;
  if (recover_possible_) {
    text = "Unsaved changes of this session were autosaved at " + session::localTimeText(info.written_unix_ms) + " (" +
           std::to_string(info.scan_count) + " scans, " + std::to_string(info.loop_count) + " loops" +
           (info.has_grid ? ", grid edits" : "") + (info.has_plan ? ", a plan" : "") + ").";
    if (info.state == session::AutosaveState::Stale) text += "\nsession.json was saved again after them.";
  } else if (info.state == session::AutosaveState::Unreadable) {
    text = "The autosave cannot be read: " + info.problem;
    state_.addLog(LogLevel::Warning, text);
  }
  if (text.empty()) return;
  state_.recover_possible = recover_possible_;
  state_.recover_text = text + (recover_possible_ ? "\nRecover them?" : "");
  state_.recover_prompt = true;
  state_.addLog(LogLevel::Info, std::string(recover_possible_ ? "autosave of the session found" : "autosave found") +
                                    (info.has_grid ? " with grid edits" : "") +
                                    (recover_possible_ ? ": Recover, Discard or Later" : ": Discard or Later"));
}

void GuiApp::recover() {
  if (!recover_possible_) return;
  recover_possible_ = false;
  try {
    // The recovered state is a change of its own on the undo stack (the header says "unsaved
    // changes", Undo returns to the session as saved); a bad autosave changes nothing.
    editor_->cancelStroke();
    document_.recover();
    const bool with_grid = session_.grid_data && session_.on_disk.grid_revision != session_.revisions.grid;
    state_.selected_loop.reset();
    state_.options_text.clear();  // show the recovered settings
    if (!loader_.running()) startLoadingClouds();  // scans the autosave has and the saved session had not
    state_.addLog(LogLevel::Info, std::string("recovered the session's edits") + (with_grid ? " and its grid edits" : "") +
                                      " from the autosave: save (Ctrl+S) to keep them, undo to go back to the saved session");
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("recovery failed: ") + e.what());
  }
}

}  // namespace mapstation::gui
