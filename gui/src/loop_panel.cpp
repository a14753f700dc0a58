// The Loop closures panel: the loops step's parameters and Run, the loop table (filter, select),
// Accept / Reject / Delete / Align for the selected loop, and Add loop by two picks in the view.
#include <imgui.h>

#include <cstdio>
#include <string>

#include "mapstation/gui/loop_workbench.hpp"
#include "mapstation/gui/panels.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {

using session::LoopStatus;

std::string loopStatusLabel(const session::LoopClosure& loop) {
  std::string label = session::loopStatusName(loop.status);
  if (loop.origin == session::LoopOrigin::Manual) return label + " (manual)";
  return loop.status == LoopStatus::Accepted ? label + " (auto)" : label;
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
  // ScrollX: every column keeps the width of its widest cell (the status column used to be cut
  // to "proposed (" in the 400 px panel); the table scrolls sideways when they do not all fit.
  if (ImGui::BeginTable("loop_table", 6, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_ScrollX |
                                                     ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit,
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
      record(state, "loops/fitness/" + std::to_string(loop.id));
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
  // Every loop edit would make a running job's result stale: the buttons wait for it to end.
  const bool job = c.job.running;
  ImGui::BeginDisabled(!sel || sel->status == LoopStatus::Accepted || job);
  if (ImGui::Button("Accept")) commands.edits.push_back(session::makeSetLoopStatusCommand(sel->id, LoopStatus::Accepted));
  record(state, "loops/accept");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!sel || sel->status == LoopStatus::Rejected || job);
  if (ImGui::Button("Reject")) commands.edits.push_back(session::makeSetLoopStatusCommand(sel->id, LoopStatus::Rejected));
  record(state, "loops/reject");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!sel || job);
  if (ImGui::Button("Delete")) {
    commands.edits.push_back(session::makeRemoveLoopCommand(sel->id));
    state.selected_loop.reset();
  }
  record(state, "loops/delete");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!sel || !c.can_align || job);
  if (ImGui::Button("Align")) commands.align_loop = sel->id;
  record(state, "loops/align");
  ImGui::EndDisabled();
  tooltip(!c.can_align ? "this build has no align step" : job ? "a job is running" :
          "re-register the two scans with point-to-plane ICP from the current measurement (one undo)");
  if (sel) {
    ImGui::TextColored(ImVec4(1, 0.24f, 0.78f, 1), "scan %lld", static_cast<long long>(sel->from));
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0, 0.9f, 1, 1), "scan %lld", static_cast<long long>(sel->to));
    ImGui::SameLine();
    ImGui::TextDisabled("(%s)", sel->method.c_str());
  }
  // The selected scan's number, in its colour in the view (magenta; cyan beside a first pick).
  if (state.selected_scan) {
    const bool beside_pick = state.adding_loop && !state.add_loop_picks.empty();
    ImGui::TextColored(beside_pick ? ImVec4(0, 0.9f, 1, 1) : ImVec4(1, 0.24f, 0.78f, 1), "selected scan %lld",
                       static_cast<long long>(*state.selected_scan));
    record(state, "loops/selected_scan");
  }
  drawLoopWorkbenchPanel(c, state, commands);
  // Add loop: two picks in the 3D view, then the pair measured at the current estimate.
  if (!state.adding_loop) {
    ImGui::BeginDisabled(job);
    if (ImGui::Button("Add loop")) {
      state.adding_loop = true;
      state.add_loop_picks.clear();
    }
    record(state, "loops/add");
    ImGui::EndDisabled();
    tooltip("then click two scans in the 3D view");
  } else {
    if (state.add_loop_picks.empty()) {
      ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "Add loop: click scan 1 of 2 in the view");
    } else {
      ImGui::TextColored(ImVec4(1, 0.24f, 0.78f, 1), "Add loop: scan %lld picked (magenta), click scan 2 of 2 in the view",
                         static_cast<long long>(state.add_loop_picks.front()));
      record(state, "loops/picked");
    }
    if (ImGui::Button("Cancel add")) {
      state.adding_loop = false;
      state.add_loop_picks.clear();
    }
    record(state, "loops/cancel_add");
  }
  ImGui::PopID();
}

}  // namespace mapstation::gui
