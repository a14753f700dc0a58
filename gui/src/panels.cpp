#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/map_editor_ui.hpp"
#include "mapstation/gui/run_summary_table.hpp"  // the last run as a table (#18)
#include "mapstation/gui/measure_tool_ui.hpp"      // Measure (#18)
#include "mapstation/gui/scan_visibility_ui.hpp"  // per-scan show / hide / isolate (#18)

#include <imgui.h>
#include <imgui_stdlib.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (the headless platform uses the same numbers)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mapstation/gui/step_panels.hpp"
#include "panel_widgets.hpp"
#include "overlay_panel.hpp"
#include "prompt_panels.hpp"
#include "step_parameters.hpp"  // parameters as widgets (#18)

namespace mapstation::gui {
namespace {

const char* stepTitle(const std::string& step) {
  if (step == "odometry") return "Odometry";
  if (step == "loops") return "Loop closures";
  if (step == "posegraph") return "Pose graph";
  if (step == "refine") return "Refine";
  if (step == "flatten") return "Map";
  if (step == "plan") return "Plan";
  return step.c_str();
}

bool stepRunnable(const PanelContext& c, const std::string& step, std::string& why) {
  if (!c.has_session) {
    why = "open a session first";
    return false;
  }
  if (!c.registry.isImplemented(step)) {
    why = "not built yet: step " + step + " is not implemented in this version";
    return false;
  }
  if (c.job.running) {
    why = "a job is running (" + c.job.name + ")";
    return false;
  }
  return true;
}

}  // namespace

void drawJobBar(const PanelContext& c, PanelState& state, UiCommands& commands) {
  // Always two lines high: the widgets below must not move when a job starts (a second click
  // aimed at Run would land on whatever slid under it).
  const float top = ImGui::GetCursorPosY();
  const float height = ImGui::GetFrameHeightWithSpacing() + ImGui::GetTextLineHeightWithSpacing();
  if (c.job.running) {
    char overlay[128];
    std::snprintf(overlay, sizeof overlay, "%s %.0f%%  %.1f s", c.job.name.c_str(), 100.0 * c.job.fraction, c.job.elapsed_seconds);
    ImGui::ProgressBar(static_cast<float>(c.job.fraction), ImVec2(-80, 0), overlay);
    record(state, "job/progress");
    ImGui::SameLine();
    ImGui::BeginDisabled(c.job.cancel_requested);
    if (ImGui::Button("Cancel")) commands.cancel_job = true;
    record(state, "job/cancel");
    ImGui::EndDisabled();
    ImGui::TextUnformatted(c.job.text.c_str());  // one line (the full text in the log)
  } else if (c.loading.running) {
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "loading scans %.0f%%", 100.0 * c.loading.fraction);
    ImGui::ProgressBar(static_cast<float>(c.loading.fraction), ImVec2(-1, 0), overlay);
  } else {
    ImGui::TextDisabled("no job running");
  }
  record(state, "job/bar");
  ImGui::SetCursorPosY(std::max(ImGui::GetCursorPosY(), top + height));
}

void drawSessionPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  ImGui::InputText("folder", &state.open_path);
  record(state, "session/path");
  tooltip("the folder Open... starts in");
  // One Open and one Save as, through the file dialog (export_panel.cpp routes its choice).
  if (ImGui::Button("Open...")) {
    openFileDialog(state.file_dialog, FileDialogMode::PickFolder, "Open a session folder", "open",
                   state.open_path.empty() ? c.session.folder : std::filesystem::path(state.open_path));
  }
  record(state, "session/open_dialog");
  tooltip("choose a session folder");
  ImGui::SameLine();
  ImGui::BeginDisabled(!c.has_session);
  if (ImGui::Button("Save")) commands.save = true;
  record(state, "session/save");
  ImGui::SameLine();
  if (ImGui::Button("Save as...")) {
    openFileDialog(state.file_dialog, FileDialogMode::SaveFolder, "Save the session as", "save_as",
                   c.session.folder.parent_path());
  }
  record(state, "session/save_as_dialog");
  ImGui::EndDisabled();
  tooltip(c.has_session ? "choose a folder, or name a new one" : "open a session first");
  if (!state.recent.empty() && ImGui::BeginCombo("recent", "open a recent session")) {
    for (const auto& r : state.recent) {
      if (ImGui::Selectable(r.c_str())) commands.open = r;
    }
    ImGui::EndCombo();
  }
  if (!c.has_session) {
    ImGui::TextDisabled("no session open");
    return;
  }
  const auto& s = c.session;
  ImGui::Text("%s  %s", s.name.empty() ? "(unnamed)" : s.name.c_str(), c.unsaved || !c.stack.isClean() ? "(unsaved changes)" : "");
  if (c.unsaved || !c.stack.isClean()) record(state, "session/unsaved");  // the header's note (#18 tests)
  ImGui::Checkbox("autosave every", &state.autosave);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90.f);
  ImGui::InputFloat("s##autosave", &state.autosave_seconds, 0.f, 0.f, "%.0f");
  // Typed values clamped (#18): 0 writes at once, more than an hour is no autosave.
  state.autosave_seconds = std::clamp(std::isfinite(state.autosave_seconds) ? state.autosave_seconds : 60.f, 0.f, 3600.f);
  record(state, "session/autosave");
  tooltip("unsaved edits go to session.autosave.json beside session.json (never over it)");
  ImGui::TextWrapped("%s", s.folder.string().c_str());
  ImGui::Text("%zu scans (%zu shown), %zu edges, %zu loops", s.scans.size(), c.clouds_loaded, s.edges.size(), s.loop_closures.size());
  ImGui::BeginDisabled(!c.stack.canUndo() || c.job.running);
  if (ImGui::Button("Undo")) commands.undo = true;
  record(state, "session/undo");
  ImGui::EndDisabled();
  tooltip(c.stack.canUndo() ? ("undo: " + c.stack.undoLabel()).c_str() : "nothing to undo");
  ImGui::SameLine();
  ImGui::BeginDisabled(!c.stack.canRedo() || c.job.running);
  if (ImGui::Button("Redo")) commands.redo = true;
  record(state, "session/redo");
  ImGui::EndDisabled();
  tooltip(c.stack.canRedo() ? ("redo: " + c.stack.redoLabel()).c_str() : "nothing to redo");
  const bool scans_open = ImGui::TreeNode("scans");
  record(state, "session/scans");
  if (scans_open) {
    drawScanVisibilityBar(s, state);  // per-scan show / hide / isolate (#18)
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(s.scans.size()));
    while (clipper.Step()) {
      for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
        const auto& scan = s.scans[static_cast<std::size_t>(i)];
        const bool selected = state.selected_scan && *state.selected_scan == scan.id;
        char label[256];
        std::snprintf(label, sizeof label, "%lld  %s%s", static_cast<long long>(scan.id), scan.file.c_str(),
                      scan.bestPose() ? "" : "  (no pose)");
        drawScanRowVisibility(s, scan.id, state);  // its show / isolate toggles (#18)
        // A row selects its scan (and no loop, whose colours would hide it) and frames it.
        if (ImGui::Selectable(label, selected)) {
          state.selected_scan = scan.id;
          state.selected_loop.reset();
          state.request_frame_scan = scan.id;
        }
        record(state, "session/scan/" + std::to_string(scan.id));
      }
    }
    ImGui::TreePop();
  }
}

void drawViewPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  static const char* views[] = {"map", "graph", "loops", "grid", "plan"};
  int v = static_cast<int>(state.view);
  if (ImGui::Combo("view", &v, views, 5)) {
    state.view = static_cast<View>(v);
    state.request_frame = true;
  }
  static const char* colorings[] = {"height", "intensity", "scan", "correction size"};
  int col = static_cast<int>(state.coloring);
  if (ImGui::Combo("colour", &col, colorings, 4)) state.coloring = static_cast<PointColoring>(col);
  drawOverlayToggles(c, state);  // grid, plan path, trajectory, loop edges (#18)
  // AlwaysClamp: a value typed after Ctrl+click stays in the range too (150000 as a point size
  // froze the GUI for minutes).
  ImGui::SliderFloat("ceiling cut (m)", &state.clip_above_track, 0.0f, 5.0f, "%.1f", ImGuiSliderFlags_AlwaysClamp);
  tooltip("points higher than this above the highest pose are hidden; 0 shows all");
  // A float slider: ImGui 1.86's logarithmic SliderInt gives values below its minimum on a click
  // (41703 for a click at the middle of 50000..20000000, the GUI soak's seed 2).
  float point_budget = static_cast<float>(state.point_budget);
  if (ImGui::SliderFloat("point budget", &point_budget, 50000.f, 20000000.f, "%.0f",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
    state.point_budget = std::clamp(static_cast<int>(std::lround(point_budget)), 50000, 20000000);
  }
  record(state, "view/point_budget");
  ImGui::SliderFloat("point size", &state.point_size, 1.0f, 6.0f, "%.0f", ImGuiSliderFlags_AlwaysClamp);
  record(state, "view/point_size");
  if (ImGui::Button("Top view")) state.request_top_view = true;
  record(state, "view/top");
  ImGui::SameLine();
  if (ImGui::Button("Frame all")) state.request_frame = true;
  record(state, "view/frame");
  ImGui::SameLine();  // on the buttons' line: the panels below keep their place
  ImGui::Checkbox("adaptive", &state.adaptive_budget);
  tooltip("while the camera moves, fewer points so the 3D view stays under the moving target "
          "(PanelState::move_target_ms, 35 ms); at rest the points left out are added over the next frames");
  if (state.adaptive_budget && state.moving_budget > 0) {
    ImGui::Text("%.1f ms/frame, %zu of %zu points (moving: %zu)", c.frame_ms, c.points_drawn, c.points_total, state.moving_budget);
  } else {
    ImGui::Text("%.1f ms/frame, %zu of %zu points", c.frame_ms, c.points_drawn, c.points_total);
  }
  ImGui::TextDisabled("%s", c.gl_description.c_str());
  drawMeasureButton(c.has_session, state);  // Measure (#18)
}

void drawStepPanel(const std::string& step, const PanelContext& c, PanelState& state, UiCommands& commands, bool figures) {
  ImGui::PushID(step.c_str());
  std::string why;
  const bool runnable = stepRunnable(c, step, why);
  if (!c.registry.isImplemented(step)) {
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "not built yet");
    tooltip(why.c_str());
  }
  // Parameters: the option widgets, the JSON under "advanced"; applying is an undoable edit (#18).
  if (c.has_session) drawStepParameters(step, c, state, commands);
  ImGui::BeginDisabled(!runnable);
  const std::string run_label = "Run " + step;
  if (ImGui::Button(run_label.c_str())) commands.run_steps.push_back(step);
  record(state, step + "/run");
  ImGui::EndDisabled();
  if (!runnable) tooltip(why.c_str());
  // The last run's summary line and its figures as a table (#18).
  if (figures && state.last_summary.count(step)) drawRunSummary(step, state.last_summary[step], state.last_figures[step], state);
  ImGui::PopID();
}

void drawLogPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  for (const auto& line : state.log) {
    const ImVec4 colour = line.level == LogLevel::Error ? ImVec4(1, 0.4f, 0.4f, 1)
                          : line.level == LogLevel::Warning ? ImVec4(1, 0.8f, 0.3f, 1)
                                                            : ImVec4(0.85f, 0.85f, 0.85f, 1);
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextUnformatted(line.text.c_str());  // one line each; the window scrolls sideways
    ImGui::PopStyleColor();
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
}

void drawMainPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  const ImGuiIO& io = ImGui::GetIO();
  const float width = 400.f;
  const float log_height = state.show_log ? 150.f : 0.f;
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(width, io.DisplaySize.y - log_height));
  state.map_viewport = {width, 0.f, std::max(width + 1.f, io.DisplaySize.x), std::max(1.f, io.DisplaySize.y - log_height)};
  ImGui::Begin("MapStation", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  drawJobBar(c, state, commands);
  updatePlanAnimation(c, state, io.DeltaTime);  // plays on with the Plan section closed
  ImGui::Separator();
  if (ImGui::CollapsingHeader("Session", ImGuiTreeNodeFlags_DefaultOpen)) drawSessionPanel(c, state, commands);
  if (ImGui::CollapsingHeader("Loop closures", ImGuiTreeNodeFlags_DefaultOpen)) drawLoopPanel(c, state, commands);
  const bool view_open = ImGui::CollapsingHeader("View");
  record(state, "header/view");
  if (view_open) drawViewPanel(c, state, commands);
  // Select and crop.
  const bool crop_open = ImGui::CollapsingHeader("Crop");
  record(state, "header/crop");
  if (crop_open) drawCropPanel(c, state);
  if (ImGui::CollapsingHeader("Odometry")) drawStepPanel("odometry", c, state, commands);
  for (const char* step : {"posegraph", "refine", "flatten", "plan"}) {
    if (std::string(step) == "flatten" && state.editor.open_map_panel) {
      ImGui::SetNextItemOpen(true, ImGuiCond_Always);  // once (tests, screenshots)
      state.editor.open_map_panel = false;
      state.editor.scroll_into_view = true;
    }
    const bool open = ImGui::CollapsingHeader(stepTitle(step));
    record(state, std::string("header/") + step);
    if (!open) continue;
    if (std::string(step) == "posegraph") drawPosegraphPanel(c, state, commands);
    else if (std::string(step) == "refine") drawRefinePanel(c, state, commands);
    else if (std::string(step) == "plan") drawPlanPanel(c, state, commands);
    else drawStepPanel(step, c, state, commands);
    if (std::string(step) == "flatten" && c.has_session) drawGridEditorPanel(state);
  }
  // Export panel (GUI issue #18).
  const bool export_open = ImGui::CollapsingHeader("Export");
  record(state, "export/header");  // not "header/...": the soak test's random picks stay as they were
  if (export_open) drawExportPanel(c, state, commands);
  // Any further step a newer core registers gets a generic panel too.
  for (const auto& step : c.registry.names()) {
    if (step == "odometry" || step == "loops" || step == "posegraph" || step == "refine" || step == "flatten" || step == "plan") continue;
    if (ImGui::CollapsingHeader(step.c_str())) drawStepPanel(step, c, state, commands);
  }
  ImGui::Checkbox("Log", &state.show_log);
  ImGui::SameLine();
  ImGui::Checkbox("Help (F1)", &state.show_help);
  ImGui::End();

  if (state.show_log) {
    ImGui::SetNextWindowPos(ImVec2(0, io.DisplaySize.y - log_height));
    ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, log_height));
    ImGui::Begin("Log", &state.show_log,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_HorizontalScrollbar);
    drawLogPanel(c, state, commands);
    ImGui::End();
  }
  // One modal prompt at a time (#18, found by the soak): ImGui keeps one popup per level, so two
  // prompts opened at the root replaced each other every frame and a click landed on either one.
  // A later prompt waits until the earlier ones are answered (close, then recover, then backup).
  drawClosePrompt(c, state, commands);
  if (!state.close_prompt) drawRecoverPrompt(state, commands);
  drawFileDialogAndRoute(c, state, commands);  // file dialog (Open..., Save as..., Export)
  if (!state.close_prompt && !state.recover_prompt) drawBackupPrompt(state, commands);  // corrupt session.json, readable backup (#18)
  if (state.show_help) {
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 460.f, 20.f), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(440.f, 420.f), ImGuiCond_FirstUseEver);
    ImGui::Begin("Help", &state.show_help);
    const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    state.hit_boxes["help/window"] = {at.x, at.y, at.x + size.x, at.y + size.y};
    drawHelpPanel(c, state, commands);
    ImGui::End();
  }
}

}  // namespace mapstation::gui
