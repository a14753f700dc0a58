// The keyboard shortcuts: their table (shortcuts(), shown in the Help window) and what each does
// (handleShortcuts, reading the key presses GuiApp queued since the last frame).
#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (the headless platform uses the same numbers)
#include <string>

#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/measure_tool_ui.hpp"  // Measure (#18)
#include "panel_widgets.hpp"

namespace mapstation::gui {

using session::LoopStatus;

const std::vector<Shortcut>& shortcuts() {
  static const std::vector<Shortcut> all = {
      {"Ctrl+Z", "undo the last edit or step"},
      {"Ctrl+Shift+Z / Ctrl+Y", "redo"},
      {"Ctrl+S", "save the session (atomic; the previous file kept as .bak)"},
      {"1 2 3 4 5", "view: map, graph, loops, grid, plan"},
      {"T", "top view"},
      {"F", "frame everything"},
      {"A / R", "accept / reject the selected loop"},
      {"Esc", "leave Add-loop mode, clear the selection"},
      {"M", "measure: click a map point for its coordinates, a second for the distance; Esc or M leaves"},
      {"F1", "this help"},
      {"F12", "save the window as a PNG ($MAPSTATION_CAPTURE, else mapstation-window.png)"},
      {"Ctrl+Q", "quit"},
      {"left drag", "orbit"},
      {"right or middle drag, Shift+left drag", "pan"},
      {"wheel", "zoom"},
      {"click", "pick a scan, vertex, edge or loop"},
      {"left drag (Map panel: a brush tool)", "paint the grid; one stroke is one undo"},
      {"click / double-click (no-go polygon)", "add a vertex / add the last one and close"},
      {"Enter / Esc (no-go polygon)", "close the polygon as no-go / cancel it"},
      {"C", "Crop tool on / off: left drag selects the points drawn in a box"},
      {"Del (Crop tool)", "delete the selected points (one undo; export and flatten leave them out)"},
      {"click / double-click, Enter / Esc (Crop polygon)", "add a vertex / close the polygon and select / cancel it"},
  };
  return all;
}

void handleShortcuts(const PanelContext& c, PanelState& state, UiCommands& commands) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;  // typing in a field is not a shortcut
  // The presses since the last frame (GuiApp::onKey), with the modifiers held at the time.
  for (const KeyPress& k : c.keys) {
    const bool ctrl = (k.mods & GLFW_MOD_CONTROL) != 0, shift = (k.mods & GLFW_MOD_SHIFT) != 0;
    if (ctrl) {
      // Undo and redo would make a running job's result stale: refused while it runs.
      const bool edits = k.key == GLFW_KEY_Z || k.key == GLFW_KEY_Y;
      if (edits && c.job.running) {
        state.addLog(LogLevel::Warning, "a job is running (" + c.job.name + "): undo and redo wait until it ends or is cancelled");
      } else if (k.key == GLFW_KEY_Z) {
        (shift ? commands.redo : commands.undo) = true;
      } else if (k.key == GLFW_KEY_Y) {
        commands.redo = true;
      }
      if (k.key == GLFW_KEY_S) commands.save = true;
      if (k.key == GLFW_KEY_Q) commands.quit = true;
      continue;
    }
    switch (k.key) {
      case GLFW_KEY_F1: state.show_help = !state.show_help; break;
      case GLFW_KEY_F12: commands.capture = true; break;
      case GLFW_KEY_ESCAPE:
        state.adding_loop = false;
        state.add_loop_picks.clear();
        state.selected_loop.reset();
        state.selected_scan.reset();
        setMeasureActive(state.measure, false);  // Measure (#18): leaving clears
        break;
      case GLFW_KEY_M:  // Measure (#18)
        if (c.has_session) toggleMeasureMode(state);
        break;
      case GLFW_KEY_T: state.request_top_view = true; break;
      case GLFW_KEY_C: state.crop.active = !state.crop.active; break;  // select and crop
      case GLFW_KEY_DELETE: state.crop.delete_requested = state.crop.selected_points > 0; break;
      case GLFW_KEY_F: state.request_frame = true; break;
      case GLFW_KEY_A:
      case GLFW_KEY_R:
        if (state.selected_loop && c.has_session && c.session.findLoop(*state.selected_loop) && !c.job.running) {
          const auto status = k.key == GLFW_KEY_A ? LoopStatus::Accepted : LoopStatus::Rejected;
          commands.edits.push_back(session::makeSetLoopStatusCommand(*state.selected_loop, status));
        }
        break;
      default:
        if (k.key >= GLFW_KEY_1 && k.key <= GLFW_KEY_5) {
          const View views[] = {View::Map, View::Graph, View::Loops, View::Grid, View::Plan};
          state.view = views[k.key - GLFW_KEY_1];
          state.request_frame = true;
        }
        break;
    }
  }
}

void drawHelpPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  // Both columns wrap inside the window (the keys at most ~40 % of it), so nothing is clipped at
  // the default width.
  if (ImGui::BeginTable("shortcuts", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthStretch, 0.4f);
    ImGui::TableSetupColumn("action", ImGuiTableColumnFlags_WidthStretch, 0.6f);
    int row = 0;
    for (const auto& s : shortcuts()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", s.keys);
      record(state, "help/keys/" + std::to_string(row));
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", s.action);
      record(state, "help/action/" + std::to_string(row));
      ++row;
    }
    ImGui::EndTable();
  }
  ImGui::Separator();
  ImGui::TextWrapped("Colours: odometry edges blue, accepted loops green, proposed yellow, rejected red, suspect magenta; "
                     "the selected loop's scans magenta and cyan; the plan orange.");
  ImGui::Separator();
  ImGui::TextWrapped("Grid editor (Map panel): obstacle / free / unknown paint those values. The eraser puts cells back to the "
                     "map as it was opened (what the flatten produced, or the last save), so it removes your paint without "
                     "guessing; 'unknown' marks cells as not observed. No-go zones are a separate layer (red), never walls: "
                     "the no-go eraser clears only them. With a tool picked the left button edits (right/middle or Shift+left drag "
                     "pans, the wheel zooms; pick 'navigate' to orbit and pick again). Ctrl+S writes the map (YAML + PGM) and "
                     "<map>.nogo.png with the session.");
  ImGui::TextWrapped("Unsaved edits are autosaved every %.0f s to session.autosave.json (and <map>.autosave.yaml for the "
                     "grid), never over session.json; opening the session offers to recover them.",
                     state.autosave_seconds);
}

}  // namespace mapstation::gui
