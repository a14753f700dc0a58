// The Pose graph panel: the solver's cost per iteration, its summary, and before/after.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "mapstation/gui/run_summary_table.hpp"
#include "mapstation/gui/step_panels.hpp"

namespace mapstation::gui {
namespace {

void record(PanelState& state, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  state.hit_boxes[name] = {a.x, a.y, b.x, b.y};
}

double number(const nlohmann::json& j, const char* key, double fallback = 0.0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string text(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

void collectIterationCosts(const JobRunner& jobs, PanelState& state) {
  const TaskProgress p = jobs.progress();
  if (p.name != "posegraph") return;
  if (p.run != state.cost_run) {  // a new run: a new plot
    state.cost_run = p.run;
    state.cost_history.clear();
    state.cost_iterations_seen = 0;
  }
  // Every iteration of the solver, the last one too, as the numbers it computed (no text).
  const std::vector<common::Iteration> iterations = jobs.iterationsSince(state.cost_iterations_seen);
  state.cost_iterations_seen += iterations.size();
  for (const common::Iteration& it : iterations) {
    if (it.solver == "posegraph") state.cost_history.emplace_back(it.iteration, it.cost);
  }
}

std::shared_ptr<const std::map<session::ScanId, Eigen::Vector3d>> trajectoryPositions(const session::Session& session) {
  auto out = std::make_shared<std::map<session::ScanId, Eigen::Vector3d>>();
  for (const auto& scan : session.scans) {
    if (const auto pose = scan.bestPose()) (*out)[scan.id] = pose->translation();
  }
  return out;
}

CostPlot costPlot(const std::vector<std::pair<int, double>>& history, bool log_scale) {
  CostPlot plot;
  if (history.empty()) return plot;
  // In double until the end: the excess is what float could not hold next to the cost.
  const double final_cost = history.back().second;
  double largest = 0.0;
  for (const auto& [iteration, cost] : history) largest = std::max(largest, std::abs(cost));
  // Relative to the final cost unless that is (numerically) zero, as for a graph solved exactly.
  const bool relative = std::isfinite(final_cost) && std::abs(final_cost) > 1e-9 * largest;
  const double reference = relative ? std::abs(final_cost) : 1.0;
  std::vector<double> excess;
  excess.reserve(history.size());
  for (const auto& [iteration, cost] : history) excess.push_back((cost - final_cost) / reference);
  const std::string above = relative ? "(cost - final) / final" : "cost - final";
  if (log_scale) {
    double smallest = DBL_MAX;
    for (double e : excess) {
      if (e > 0.0 && std::isfinite(e)) smallest = std::min(smallest, e);
    }
    const double floor = smallest < DBL_MAX ? smallest / 10.0 : 1.0;
    for (double e : excess) plot.values.push_back(static_cast<float>(std::log10(e > floor && std::isfinite(e) ? e : floor)));
    plot.axis = "log10(" + above + ")";
  } else {
    for (double e : excess) plot.values.push_back(static_cast<float>(e));
    plot.axis = above;
  }
  const auto [low, high] = std::minmax_element(plot.values.begin(), plot.values.end());
  plot.scale_min = *low;
  plot.scale_max = *high;
  if (!(plot.scale_max > plot.scale_min)) {  // one value or all equal: a flat line in the middle
    plot.scale_min -= 1.f;
    plot.scale_max += 1.f;
  }
  char line[160];
  std::snprintf(line, sizeof line, "final %.6g, iteration %d %+.3g%s", final_cost, history.front().first, excess.front(),
                relative ? " relative" : "");
  plot.range = line;
  return plot;
}

namespace {

// The ghost toggle and the size of the last correction (posegraph and refine panels).
void drawBeforeAfter(const PanelContext& c, PanelState& state, const std::string& step) {
  const bool have = state.before_positions && !state.before_positions->empty();
  ImGui::BeginDisabled(!have);
  ImGui::Checkbox("show the trajectory before (ghost)", &state.show_before);
  record(state, step + "/ghost");
  ImGui::EndDisabled();
  if (!have) {
    ImGui::TextDisabled("before/after appears once a posegraph or refine result is applied");
    return;
  }
  ImGui::SameLine();
  const Rgba g = palette::kBeforeTrajectory;
  ImGui::TextColored(ImVec4(g[0] / 255.f, g[1] / 255.f, g[2] / 255.f, 1), "violet");
  double sum = 0, worst = 0;
  std::size_t n = 0;
  for (const auto& scan : c.session.scans) {
    const auto pose = scan.bestPose();
    const auto it = state.before_positions->find(scan.id);
    if (!pose || it == state.before_positions->end()) continue;
    const double d = (pose->translation() - it->second).norm();
    sum += d;
    worst = std::max(worst, d);
    ++n;
  }
  ImGui::Text("before %s: %zu scans moved %.3f m on average, %.3f m at most", state.before_step.c_str(), n, n ? sum / n : 0.0, worst);
  if (ImGui::Button("Colour scans by correction")) state.coloring = PointColoring::Correction;
  record(state, step + "/colour_correction");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("View panel 'correction size': how far each scan moved in that run");
}

}  // namespace

void drawPosegraphPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  drawStepPanel("posegraph", c, state, commands, /*figures=*/false);
  ImGui::PushID("posegraph_view");
  const bool running = c.job.running && c.job.name == "posegraph";
  const bool ours = state.cost_run != 0 && !state.cost_history.empty();
  if (running) {
    if (!state.cost_history.empty()) {
      ImGui::Text("running: iteration %d, chi2 %.6g", state.cost_history.back().first, state.cost_history.back().second);
    } else {
      ImGui::TextUnformatted("running: initializing");
    }
  }
  if (ours) {
    const CostPlot plot = costPlot(state.cost_history, state.cost_log_scale);
    state.cost_axis_label = "robust chi2 per iteration, y = " + plot.axis;
    ImGui::TextWrapped("%s", state.cost_axis_label.c_str());
    record(state, "posegraph/axis");
    ImGui::PlotLines("##cost", plot.values.data(), static_cast<int>(plot.values.size()), 0, plot.range.c_str(),
                     plot.scale_min, plot.scale_max, ImVec2(ImGui::GetContentRegionAvail().x, 90));
    record(state, "posegraph/plot");
    ImGui::TextWrapped("y from %.3g (top) to %.3g (bottom%s), iterations 1 to %d", plot.scale_max, plot.scale_min,
                       state.cost_log_scale ? ": the final cost" : "", state.cost_history.back().first);
    ImGui::Checkbox("log scale", &state.cost_log_scale);
  }
  const auto figures = state.last_figures.find("posegraph");
  if (!running && figures != state.last_figures.end() && figures->second.is_object()) {
    const nlohmann::json& f = figures->second;
    if (state.last_summary.count("posegraph")) ImGui::TextWrapped("last run: %s", state.last_summary["posegraph"].c_str());
    ImGui::Text("chi2 %.6g -> %.6g in %d iterations", number(f, "initial_chi2"), number(f, "final_chi2"),
                static_cast<int>(number(f, "iterations")));
    ImGui::Text("termination: %s%s", text(f, "termination").c_str(), f.value("converged", false) ? " (converged)" : "");
    if (const std::string m = text(f, "message"); !m.empty()) ImGui::TextWrapped("%s", m.c_str());
    ImGui::Text("%d vertices, %d edges, %d suspect edges", static_cast<int>(number(f, "vertices")),
                static_cast<int>(number(f, "edges")), static_cast<int>(number(f, "suspect_count")));
    const auto seconds = f.find("seconds");
    if (seconds != f.end() && seconds->is_object()) ImGui::Text("%.3f s in the solver", number(*seconds, "total"));
    // Every figure of the run, as the other steps show theirs (#18).
    drawSummaryTable("posegraph", f, state);
  } else if (!running && state.last_summary.count("posegraph")) {
    ImGui::TextWrapped("last run: %s", state.last_summary["posegraph"].c_str());
  }
  ImGui::Separator();
  drawBeforeAfter(c, state, "posegraph");
  ImGui::PopID();
}

void drawRefinePanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  drawStepPanel("refine", c, state, commands);
  ImGui::PushID("refine_view");
  ImGui::Separator();
  drawBeforeAfter(c, state, "refine");
  ImGui::PopID();
}

void applyStepViewOptions(const PanelState& state, SceneOptions& options) {
  options.before = state.before_positions;
  options.show_before = state.show_before;
  options.robot = animatedRobot(state);
}

}  // namespace mapstation::gui
