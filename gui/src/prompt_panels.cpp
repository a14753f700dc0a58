// The modal prompts: "Save changes?", "Flattening replaces the edited map" / "The plan reads the
// saved map", "Recover unsaved changes?".
#include "prompt_panels.hpp"

#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (the headless platform uses the same numbers)
#include <string>

#include "panel_widgets.hpp"

namespace mapstation::gui {

// "Save changes?" when closing, or opening another session (state.open_after_prompt), with
// unsaved edits. Hit boxes close/save, close/discard, close/cancel.
void drawClosePrompt(const PanelContext& c, PanelState& state, UiCommands& commands) {
  const char* title = "Unsaved changes";
  if (state.close_prompt && !ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  const char* name = c.session.name.empty() ? "the session" : c.session.name.c_str();
  if (state.open_after_prompt.empty()) {
    ImGui::Text("Save the changes to %s before closing?", name);
  } else {
    ImGui::Text("Save the changes to %s before opening %s?", name, state.open_after_prompt.c_str());
  }
  if (c.stack.canUndo()) ImGui::TextDisabled("last edit: %s", c.stack.undoLabel().c_str());
  auto choose = [&](PromptChoice choice) {
    commands.close_choice = choice;
    state.close_prompt = false;
    ImGui::CloseCurrentPopup();
  };
  if (ImGui::Button("Save")) choose(PromptChoice::Save);
  record(state, "close/save");
  ImGui::SameLine();
  if (ImGui::Button("Discard")) choose(PromptChoice::Discard);
  record(state, "close/discard");
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) choose(PromptChoice::Cancel);
  record(state, "close/cancel");
  if (state.close_prompt && keyPressedThisFrame(state, GLFW_KEY_ESCAPE)) choose(PromptChoice::Cancel);
  ImGui::EndPopup();
}


// "Recover unsaved changes?" when the opened session has an autosave. Hit boxes recover/recover,
// recover/discard, recover/later.
void drawRecoverPrompt(PanelState& state, UiCommands& commands) {
  const char* title = "Recover unsaved changes";
  if (state.recover_prompt && !ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::TextUnformatted(state.recover_text.c_str());
  auto choose = [&](PromptChoice choice) {
    commands.recover_choice = choice;
    state.recover_prompt = false;
    ImGui::CloseCurrentPopup();
  };
  ImGui::BeginDisabled(!state.recover_possible);
  if (ImGui::Button("Recover")) choose(PromptChoice::Recover);
  record(state, "recover/recover");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Discard")) choose(PromptChoice::Discard);
  record(state, "recover/discard");
  tooltip("deletes the autosave");
  ImGui::SameLine();
  if (ImGui::Button("Later")) choose(PromptChoice::Later);
  record(state, "recover/later");
  tooltip("keeps the autosave and asks again the next time the session is opened");
  ImGui::EndPopup();
}

// "Open the backup?" (GuiApp::offerBackup): nothing is written by opening it; the operator's save
// replaces the unreadable session.json.
void drawBackupPrompt(PanelState& state, UiCommands& commands) {
  const char* title = "Session file unreadable";
  if (state.backup_prompt && !ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.f);
  ImGui::TextUnformatted(state.backup_text.c_str());
  ImGui::PopTextWrapPos();
  auto choose = [&](PromptChoice choice) {
    commands.backup_choice = choice;
    state.backup_prompt = false;
    ImGui::CloseCurrentPopup();
  };
  if (ImGui::Button("Open the backup")) choose(PromptChoice::Recover);
  record(state, "backup/open");
  tooltip("opens session.json.bak as unsaved changes; nothing is written until you save");
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) choose(PromptChoice::Cancel);
  record(state, "backup/cancel");
  if (state.backup_prompt && keyPressedThisFrame(state, GLFW_KEY_ESCAPE)) choose(PromptChoice::Cancel);
  ImGui::EndPopup();
}

}  // namespace mapstation::gui
