// GuiApp's questions before unsaved work would be lost, and what each answer does: "Save
// changes?" (Save / Discard / Cancel) before quitting or before opening another session, and
// "the grid has unsaved edits" (save first / run without them / Cancel) before flatten or plan,
// which read the map from disk. The panels draw the prompts from PanelState; apply() asks the
// grid-step question and hands both answers here. (Recover / Discard / Later: gui_app_autosave.cpp.)
#include <string>
#include <utility>

#include "mapstation/gui/gui_app.hpp"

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


}  // namespace mapstation::gui
