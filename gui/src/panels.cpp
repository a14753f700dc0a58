#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/map_editor_ui.hpp"
#include "mapstation/gui/option_widgets.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only (the headless platform uses the same numbers)
#include <algorithm>
#include <cstdio>

#include "mapstation/gui/step_panels.hpp"

namespace mapstation::gui {
namespace {

using session::LoopStatus;

void record(PanelState& state, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  state.hit_boxes[name] = {a.x, a.y, b.x, b.y};
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text);
}

const char* stepTitle(const std::string& step) {
  if (step == "odometry") return "Odometry";
  if (step == "loops") return "Loop closures";
  if (step == "posegraph") return "Pose graph";
  if (step == "refine") return "Refine";
  if (step == "flatten") return "Map";
  if (step == "plan") return "Plan";
  return step.c_str();
}

// The figures of a step's summary: numbers as text, number arrays as a plot (cost per
// iteration and the like), anything else as JSON.
void drawFigures(const nlohmann::json& figures) {
  if (!figures.is_object()) return;
  for (const auto& [key, value] : figures.items()) {
    if (value.is_array() && !value.empty() && value.front().is_number()) {
      std::vector<float> ys;
      for (const auto& v : value) ys.push_back(v.is_number() ? v.get<float>() : 0.f);
      ImGui::PlotLines(key.c_str(), ys.data(), static_cast<int>(ys.size()), 0, nullptr, FLT_MAX, FLT_MAX, ImVec2(0, 60));
    } else {
      ImGui::TextWrapped("%s: %s", key.c_str(), value.dump().c_str());
    }
  }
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

std::string loopStatusLabel(const session::LoopClosure& loop) {
  std::string label = session::loopStatusName(loop.status);
  if (loop.origin == session::LoopOrigin::Manual) return label + " (manual)";
  return loop.status == LoopStatus::Accepted ? label + " (auto)" : label;
}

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
  };
  return all;
}

std::optional<session::LoopClosure> loopFromCurrentEstimate(const session::Session& session, session::ScanId from,
                                                            session::ScanId to) {
  const session::Scan* a = session.findScan(from);
  const session::Scan* b = session.findScan(to);
  if (!a || !b || from == to) return std::nullopt;
  const auto pa = a->bestPose(), pb = b->bestPose();
  if (!pa || !pb) return std::nullopt;
  session::LoopClosure loop;
  loop.from = from;
  loop.to = to;
  loop.measurement = pa->inverse() * (*pb);
  loop.status = LoopStatus::Proposed;
  loop.origin = session::LoopOrigin::Manual;
  loop.method = "manual";
  return loop;
}

void handleShortcuts(const PanelContext& c, PanelState& state, UiCommands& commands) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;  // typing in a field is not a shortcut
  const bool ctrl = io.KeyCtrl;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) (io.KeyShift ? commands.redo : commands.undo) = true;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) commands.redo = true;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) commands.save = true;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) commands.quit = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) state.show_help = !state.show_help;
  if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) commands.capture = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
    state.adding_loop = false;
    state.add_loop_picks.clear();
    state.selected_loop.reset();
    state.selected_scan.reset();
  }
  if (ctrl) return;
  const View views[] = {View::Map, View::Graph, View::Loops, View::Grid, View::Plan};
  for (int i = 0; i < 5; ++i) {
    if (ImGui::IsKeyPressed(GLFW_KEY_1 + i, false)) {
      state.view = views[i];
      state.request_frame = true;
    }
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_T, false)) state.request_top_view = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) state.request_frame = true;
  if (state.selected_loop && c.has_session && c.session.findLoop(*state.selected_loop)) {
    if (ImGui::IsKeyPressed(GLFW_KEY_A, false)) commands.edits.push_back(session::makeSetLoopStatusCommand(*state.selected_loop, LoopStatus::Accepted));
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) commands.edits.push_back(session::makeSetLoopStatusCommand(*state.selected_loop, LoopStatus::Rejected));
  }
}

void drawJobBar(const PanelContext& c, PanelState& state, UiCommands& commands) {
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
    ImGui::TextWrapped("%s", c.job.text.c_str());
  } else if (c.loading.running) {
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "loading scans %.0f%%", 100.0 * c.loading.fraction);
    ImGui::ProgressBar(static_cast<float>(c.loading.fraction), ImVec2(-1, 0), overlay);
  } else {
    ImGui::TextDisabled("no job running");
  }
}

void drawSessionPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  ImGui::InputText("folder", &state.open_path);
  record(state, "session/path");
  if (ImGui::Button("Open")) {
    if (!state.open_path.empty()) commands.open = state.open_path;
  }
  record(state, "session/open");
  ImGui::SameLine();
  ImGui::BeginDisabled(!c.has_session);
  if (ImGui::Button("Save")) commands.save = true;
  record(state, "session/save");
  ImGui::SameLine();
  if (ImGui::Button("Save as") && !state.open_path.empty()) commands.save_as = state.open_path;
  tooltip("writes the session into the folder typed above");
  ImGui::EndDisabled();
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
  ImGui::Text("%s  %s", s.name.empty() ? "(unnamed)" : s.name.c_str(), c.stack.isClean() ? "" : "(unsaved changes)");
  ImGui::Checkbox("autosave every", &state.autosave);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90.f);
  ImGui::InputFloat("s##autosave", &state.autosave_seconds, 0.f, 0.f, "%.0f");
  state.autosave_seconds = std::max(0.f, state.autosave_seconds);
  tooltip("unsaved edits go to session.autosave.json beside session.json (never over it)");
  ImGui::TextWrapped("%s", s.folder.string().c_str());
  ImGui::Text("%zu scans (%zu shown), %zu edges, %zu loops", s.scans.size(), c.clouds_loaded, s.edges.size(), s.loop_closures.size());
  ImGui::BeginDisabled(!c.stack.canUndo());
  if (ImGui::Button("Undo")) commands.undo = true;
  record(state, "session/undo");
  ImGui::EndDisabled();
  tooltip(c.stack.canUndo() ? ("undo: " + c.stack.undoLabel()).c_str() : "nothing to undo");
  ImGui::SameLine();
  ImGui::BeginDisabled(!c.stack.canRedo());
  if (ImGui::Button("Redo")) commands.redo = true;
  record(state, "session/redo");
  ImGui::EndDisabled();
  tooltip(c.stack.canRedo() ? ("redo: " + c.stack.redoLabel()).c_str() : "nothing to redo");
  if (ImGui::TreeNode("scans")) {
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(s.scans.size()));
    while (clipper.Step()) {
      for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
        const auto& scan = s.scans[static_cast<std::size_t>(i)];
        const bool selected = state.selected_scan && *state.selected_scan == scan.id;
        char label[256];
        std::snprintf(label, sizeof label, "%lld  %s%s", static_cast<long long>(scan.id), scan.file.c_str(),
                      scan.bestPose() ? "" : "  (no pose)");
        if (ImGui::Selectable(label, selected)) state.selected_scan = scan.id;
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
  ImGui::SliderFloat("ceiling cut (m)", &state.clip_above_track, 0.0f, 5.0f, "%.1f");
  tooltip("points higher than this above the highest pose are hidden; 0 shows all");
  ImGui::SliderInt("point budget", &state.point_budget, 50000, 20000000, "%d", ImGuiSliderFlags_Logarithmic);
  ImGui::SliderFloat("point size", &state.point_size, 1.0f, 6.0f, "%.0f");
  if (ImGui::Button("Top view")) state.request_top_view = true;
  ImGui::SameLine();
  if (ImGui::Button("Frame all")) state.request_frame = true;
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
}

void drawStepPanel(const std::string& step, const PanelContext& c, PanelState& state, UiCommands& commands, bool figures) {
  ImGui::PushID(step.c_str());
  std::string why;
  const bool runnable = stepRunnable(c, step, why);
  if (!c.registry.isImplemented(step)) {
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "not built yet");
    tooltip(why.c_str());
  }
  // Parameters: the session's settings for the step as JSON; applying them is an undoable edit.
  if (c.has_session) {
    auto& text = state.options_text[step];
    // The settings as text, dumped once per settings revision (not every frame).
    auto& dumped = state.settings_dump[step];
    const std::string revision = c.session.folder.string() + "#" + std::to_string(c.session.revisions.settings);
    if (dumped.first != revision || dumped.second.empty()) {
      const auto it = c.session.settings.find(step);
      dumped = {revision, it == c.session.settings.end() ? "{}" : it->dump(2)};
    }
    const std::string& current = dumped.second;
    if (text.empty()) text = current;
    ImGui::InputTextMultiline("parameters", &text, ImVec2(-1, ImGui::GetTextLineHeight() * 5));
    // The same parameters as widgets from the step's option table; an edit lands in the text.
    if (nlohmann::json edited = nlohmann::json::parse(text.empty() ? "{}" : text, nullptr, false);
        edited.is_object() && ImGui::TreeNode("options")) {
      if (drawOptionWidgets(c.registry.optionSpecs(step), edited)) text = edited.dump(2);
      ImGui::TreePop();
    }
    if (ImGui::Button("Apply parameters")) {
      try {
        nlohmann::json parsed = text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
        if (!parsed.is_object()) throw std::invalid_argument("parameters must be a JSON object");
        // Validate by building the step, so a typo is refused here rather than at Run.
        if (c.registry.isImplemented(step)) c.registry.create(step, parsed);
        session::SessionPatch patch;
        patch.settings[step] = parsed;
        commands.edits.push_back(session::makePatchCommand("parameters of " + step, std::move(patch)));
        state.options_error.erase(step);
      } catch (const std::exception& e) {
        state.options_error[step] = e.what();
      }
    }
    record(state, step + "/apply");
    ImGui::SameLine();
    if (ImGui::Button("Revert text")) text = current;
    if (state.options_error.count(step)) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", state.options_error[step].c_str());
  }
  ImGui::BeginDisabled(!runnable);
  const std::string run_label = "Run " + step;
  if (ImGui::Button(run_label.c_str())) commands.run_steps.push_back(step);
  record(state, step + "/run");
  ImGui::EndDisabled();
  if (!runnable) tooltip(why.c_str());
  if (figures && state.last_summary.count(step)) {
    ImGui::TextWrapped("last run: %s", state.last_summary[step].c_str());
    drawFigures(state.last_figures[step]);
  }
  ImGui::PopID();
}

void drawLoopPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  ImGui::PushID("loops");
  drawStepPanel("loops", c, state, commands);  // "Propose loops" = run the loops step
  if (!c.has_session) {
    ImGui::PopID();
    return;
  }
  const auto& s = c.session;
  ImGui::Text("%zu proposed, %zu accepted, %zu rejected", s.countLoops(LoopStatus::Proposed),
              s.countLoops(LoopStatus::Accepted), s.countLoops(LoopStatus::Rejected));
  ImGui::RadioButton("all", &state.loop_filter, 0);
  ImGui::SameLine();
  ImGui::RadioButton("proposed", &state.loop_filter, 1);
  ImGui::SameLine();
  ImGui::RadioButton("accepted", &state.loop_filter, 2);
  ImGui::SameLine();
  ImGui::RadioButton("rejected", &state.loop_filter, 3);
  if (ImGui::BeginTable("loop_table", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV |
                                                     ImGuiTableFlags_SizingFixedFit,
                        ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 8))) {
    ImGui::TableSetupColumn("id");
    ImGui::TableSetupColumn("scans");
    ImGui::TableSetupColumn("status");
    ImGui::TableSetupColumn("fitness");
    ImGui::TableSetupColumn("rmse");
    ImGui::TableSetupColumn("score");
    ImGui::TableHeadersRow();
    for (const auto& loop : s.loop_closures) {
      if (state.loop_filter != 0 && static_cast<int>(loop.status) != state.loop_filter - 1) continue;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      char label[64];
      std::snprintf(label, sizeof label, "%lld", static_cast<long long>(loop.id));
      const bool selected = state.selected_loop && *state.selected_loop == loop.id;
      if (ImGui::Selectable(label, selected, ImGuiSelectableFlags_SpanAllColumns)) {
        state.selected_loop = loop.id;
        state.selected_scan.reset();
      }
      record(state, "loops/row/" + std::to_string(loop.id));
      ImGui::TableNextColumn();
      ImGui::Text("%lld - %lld", static_cast<long long>(loop.from), static_cast<long long>(loop.to));
      ImGui::TableNextColumn();
      const Rgba col = loopStatusColor(loop.status);
      ImGui::TextColored(ImVec4(col[0] / 255.f, col[1] / 255.f, col[2] / 255.f, 1), "%s", loopStatusLabel(loop).c_str());
      record(state, "loops/status/" + std::to_string(loop.id));
      if (!loop.reason.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", loop.reason.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", loop.fitness);
      ImGui::TableNextColumn();
      ImGui::Text("%.3f", loop.inlier_rmse);
      ImGui::TableNextColumn();
      // The score alone fits the 400 px panel; whether it was verified, and why, on hover and in
      // the selected loop's line below.
      ImGui::Text("%.2f", loop.score);
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s%s%s", loop.verified ? "verified" : "not verified", loop.reason.empty() ? "" : ": ",
                          loop.reason.c_str());
      }
    }
    ImGui::EndTable();
  }
  const session::LoopClosure* sel = state.selected_loop ? s.findLoop(*state.selected_loop) : nullptr;
  if (sel) {
    ImGui::TextWrapped("loop %lld: %s, score %.2f, %s%s%s", static_cast<long long>(sel->id), loopStatusLabel(*sel).c_str(),
                       sel->score, sel->verified ? "verified" : "not verified", sel->reason.empty() ? "" : ": ",
                       sel->reason.c_str());
  }
  ImGui::BeginDisabled(!sel || sel->status == LoopStatus::Accepted);
  if (ImGui::Button("Accept")) commands.edits.push_back(session::makeSetLoopStatusCommand(sel->id, LoopStatus::Accepted));
  record(state, "loops/accept");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!sel || sel->status == LoopStatus::Rejected);
  if (ImGui::Button("Reject")) commands.edits.push_back(session::makeSetLoopStatusCommand(sel->id, LoopStatus::Rejected));
  record(state, "loops/reject");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!sel);
  if (ImGui::Button("Delete")) {
    commands.edits.push_back(session::makeRemoveLoopCommand(sel->id));
    state.selected_loop.reset();
  }
  record(state, "loops/delete");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!sel || !c.can_align || c.align.running);
  if (ImGui::Button("Align")) commands.align_loop = sel->id;
  record(state, "loops/align");
  ImGui::EndDisabled();
  tooltip(!c.can_align ? "this build has no core/registration" : c.align.running ? "aligning..." :
          "re-register the two scans with point-to-plane ICP from the current measurement (one undo)");
  if (sel) {
    ImGui::TextColored(ImVec4(1, 0.24f, 0.78f, 1), "scan %lld", static_cast<long long>(sel->from));
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0, 0.9f, 1, 1), "scan %lld", static_cast<long long>(sel->to));
    ImGui::SameLine();
    ImGui::TextDisabled("(%s)", sel->method.c_str());
  }
  // Add loop: two picks in the 3D view, then the pair measured at the current estimate.
  if (!state.adding_loop) {
    if (ImGui::Button("Add loop")) {
      state.adding_loop = true;
      state.add_loop_picks.clear();
    }
    record(state, "loops/add");
    tooltip("then click two scans in the 3D view");
  } else {
    ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "Add loop: click scan %zu of 2 in the view", state.add_loop_picks.size() + 1);
    if (ImGui::Button("Cancel add")) {
      state.adding_loop = false;
      state.add_loop_picks.clear();
    }
  }
  ImGui::PopID();
}

void drawLogPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  for (const auto& line : state.log) {
    const ImVec4 colour = line.level == LogLevel::Error ? ImVec4(1, 0.4f, 0.4f, 1)
                          : line.level == LogLevel::Warning ? ImVec4(1, 0.8f, 0.3f, 1)
                                                            : ImVec4(0.85f, 0.85f, 0.85f, 1);
    ImGui::TextColored(colour, "%s", line.text.c_str());
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
}

void drawHelpPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  if (ImGui::BeginTable("shortcuts", 2, ImGuiTableFlags_RowBg)) {
    for (const auto& s : shortcuts()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(s.keys);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(s.action);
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

namespace {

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
  if (state.close_prompt && ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) choose(PromptChoice::Cancel);
  ImGui::EndPopup();
}

// Run flatten or plan while the grid has unsaved edits. Both read the map from disk: flatten's
// result is a new map file, read in place of the edited one; the plan would ignore the unsaved
// obstacles and no-go zones. Hit boxes <step>/save, <step>/discard, <step>/cancel.
void drawGridStepPrompt(PanelState& state, UiCommands& commands) {
  for (const char* step : {"flatten", "plan"}) {
    const bool flatten = std::string(step) == "flatten";
    const char* title = flatten ? "Flattening replaces the edited map" : "The plan reads the saved map";
    const bool wanted = state.grid_step_prompt == step;
    if (wanted && !ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) continue;
    ImGui::TextUnformatted(flatten ? "The grid map has unsaved edits. Flatten writes a new map and the session then shows it,\n"
                                     "so edits not saved are lost (saved ones stay in the old map file)."
                                   : "The grid map has unsaved edits (obstacles, free space, no-go zones). The plan is made\n"
                                     "from the map on disk, so without saving it would not see them.");
    auto choose = [&](PromptChoice choice) {
      commands.grid_step_choice = choice;
      ImGui::CloseCurrentPopup();
    };
    const std::string id(step);
    if (ImGui::Button(flatten ? "Save edits first and run" : "Save edits first and plan")) choose(PromptChoice::Save);
    record(state, id + "/save");
    ImGui::SameLine();
    if (ImGui::Button(flatten ? "Run and discard edits" : "Plan the saved map")) choose(PromptChoice::Discard);
    record(state, id + "/discard");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) choose(PromptChoice::Cancel);
    record(state, id + "/cancel");
    if (wanted && ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) choose(PromptChoice::Cancel);
    ImGui::EndPopup();
  }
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

}  // namespace

void drawMainPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  const ImGuiIO& io = ImGui::GetIO();
  const float width = 400.f;
  const float log_height = state.show_log ? 150.f : 0.f;
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(width, io.DisplaySize.y - log_height));
  ImGui::Begin("MapStation", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  drawJobBar(c, state, commands);
  updatePlanAnimation(c, state, io.DeltaTime);  // plays on with the Plan section closed
  ImGui::Separator();
  if (ImGui::CollapsingHeader("Session", ImGuiTreeNodeFlags_DefaultOpen)) drawSessionPanel(c, state, commands);
  if (ImGui::CollapsingHeader("Loop closures", ImGuiTreeNodeFlags_DefaultOpen)) drawLoopPanel(c, state, commands);
  if (ImGui::CollapsingHeader("View")) drawViewPanel(c, state, commands);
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
    ImGui::Begin("Log", &state.show_log, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    drawLogPanel(c, state, commands);
    ImGui::End();
  }
  drawClosePrompt(c, state, commands);
  drawRecoverPrompt(state, commands);
  drawGridStepPrompt(state, commands);
  if (state.show_help) {
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 460.f, 20.f), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(440.f, 420.f), ImGuiCond_FirstUseEver);
    ImGui::Begin("Help", &state.show_help);
    drawHelpPanel(c, state, commands);
    ImGui::End();
  }
}

}  // namespace mapstation::gui
