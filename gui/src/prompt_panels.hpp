#pragma once
// The modal prompts drawn from PanelState; each answer goes into UiCommands for GuiApp (see
// gui_app_prompts.cpp and gui_app_autosave.cpp for what the answers do).
#include "mapstation/gui/panels.hpp"

namespace mapstation::gui {

// "Save changes?" when closing, or opening another session (state.open_after_prompt), with
// unsaved edits. Hit boxes close/save, close/discard, close/cancel.
void drawClosePrompt(const PanelContext& context, PanelState& state, UiCommands& commands);
// "Recover unsaved changes?" when the opened session has an autosave. Hit boxes recover/recover,
// recover/discard, recover/later.
void drawRecoverPrompt(PanelState& state, UiCommands& commands);
// "Open the backup?" when session.json of the folder asked for cannot be read and its
// session.json.bak can. Hit boxes backup/open, backup/cancel.
void drawBackupPrompt(PanelState& state, UiCommands& commands);

}  // namespace mapstation::gui
