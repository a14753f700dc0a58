// GuiApp's questions before unsaved work would be lost, and what each answer does: "Save
// changes?" (Save / Discard / Cancel) before quitting or before opening another session, and
// "the grid has unsaved edits" (save first / run without them / Cancel) before flatten or plan,
// which read the map from disk. The panels draw the prompts from PanelState; apply() asks the
// grid-step question and hands both answers here. (Recover / Discard / Later: gui_app_autosave.cpp.)
// And "Open the backup?" when a session.json cannot be read but its session.json.bak can.
#include <string>
#include <utility>

#include "mapstation/gui/gui_app.hpp"
#include "mapstation/session/session_backup.hpp"

namespace mapstation::gui {

void GuiApp::requestOpen(const std::filesystem::path& folder) {
  if (!hasUnsavedChanges()) {
    openSession(folder);
    return;
  }
  state_.open_after_prompt = folder.string();
  state_.addLog(LogLevel::Warning, "unsaved changes: save, discard or cancel before opening " + folder.string());
  state_.close_prompt = true;
}

void GuiApp::requestClose() {
  if (!hasUnsavedChanges()) {
    quit_ = true;
    return;
  }
  if (!state_.close_prompt || !state_.open_after_prompt.empty()) {
    state_.addLog(LogLevel::Warning, "unsaved changes: save, discard or cancel closing");
  }
  state_.open_after_prompt.clear();  // closing wins over an open still asked about
  state_.close_prompt = true;
}

void GuiApp::answerClosePrompt(PromptChoice choice) {
  if (choice == PromptChoice::None) return;
  const std::string next = std::exchange(state_.open_after_prompt, std::string());
  switch (choice) {
    case PromptChoice::Save:
      if (!saveTo(std::nullopt)) break;  // the error is logged; nothing is closed
      if (next.empty()) {
        quit_ = true;
      } else {
        openSession(next);
      }
      break;
    case PromptChoice::Discard: {
      if (next.empty()) {
        state_.addLog(LogLevel::Info, "closing without saving: the unsaved changes are dropped");
        discardAutosaves(session_.folder);
        quit_ = true;
        break;
      }
      // Read the other session first: when it cannot be opened the current one stays, edits and all.
      session::Session loaded;
      try {
        loaded = session::loadSession(next);
      } catch (const std::exception& e) {
        state_.addLog(LogLevel::Error, std::string("cannot open the session: ") + e.what() + " (the current one stays open, unsaved)");
        offerBackup(next, e.what());  // its session.json.bak, when that one reads (#18)
        break;
      }
      state_.addLog(LogLevel::Info, "opening " + next + " without saving: the unsaved changes are dropped");
      discardAutosaves(session_.folder);
      adoptOpened(std::move(loaded));
      break;
    }
    case PromptChoice::Cancel:
      state_.addLog(LogLevel::Info, next.empty() ? "close cancelled" : "open cancelled: " + session_.folder.string() + " stays open");
      break;
    default: break;
  }
}

void GuiApp::offerBackup(const std::filesystem::path& folder, const std::string& error) {
  const session::BackupInfo backup = session::inspectBackup(folder);
  if (!backup.readable) return;
  state_.backup_folder = folder.string();
  state_.backup_text = error + "\n\nIts backup " + backup.file.string() + " (the session as saved before, " +
                       std::to_string(backup.scan_count) + " scans, " + std::to_string(backup.loop_count) +
                       " loops) can be read.\nOpen the backup? Nothing is written until you save; saving replaces " +
                       session::kSessionFileName + ".";
  state_.backup_prompt = true;
  state_.addLog(LogLevel::Warning, "a readable backup " + backup.file.string() + " is offered: Open the backup or Cancel");
}

void GuiApp::answerBackupPrompt(PromptChoice choice) {
  if (choice == PromptChoice::None) return;
  const std::string folder = std::exchange(state_.backup_folder, std::string());
  if (choice != PromptChoice::Recover || folder.empty()) {
    state_.addLog(LogLevel::Info, "backup not opened");
    return;
  }
  session::Session loaded;
  try {
    loaded = session::loadBackup(folder);
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("cannot open the backup: ") + e.what());
    return;
  }
  adoptOpened(std::move(loaded));
  document_.markRecovered();  // session.json on disk is still the unreadable one until a save
  state_.addLog(LogLevel::Info, "opened the backup " + (std::filesystem::path(folder) / session::kSessionBackupFileName).string() +
                                    " as unsaved changes: save (Ctrl+S) to replace the unreadable session.json");
}

}  // namespace mapstation::gui
