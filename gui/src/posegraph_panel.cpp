// The Pose graph panel: the solver's cost per iteration, its summary, and before/after.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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

std::optional<std::pair<int, double>> parseIterationCost(const std::string& line) {
  // The posegraph step reports "iteration N, chi2 X" once per solver iteration.
  static const std::string kIteration = "iteration ", kChi2 = ", chi2 ";
  if (line.compare(0, kIteration.size(), kIteration) != 0) return std::nullopt;
  const char* p = line.c_str() + kIteration.size();
  char* end = nullptr;
  const long iteration = std::strtol(p, &end, 10);
  if (end == p || line.compare(static_cast<std::size_t>(end - line.c_str()), kChi2.size(), kChi2) != 0) return std::nullopt;
  p = end + kChi2.size();
  const double cost = std::strtod(p, &end);
  if (end == p || !std::isfinite(cost)) return std::nullopt;
  return std::make_pair(static_cast<int>(iteration), cost);
}

void collectIterationCosts(const JobRunner& jobs, PanelState& state) {
  const TaskProgress p = jobs.progress();
  if (p.name != "posegraph") return;
  if (p.run != state.cost_run) {  // a new run: a new plot
    state.cost_run = p.run;
    state.cost_history.clear();
    state.cost_reports_seen = 0;
  }
  const std::vector<std::string> texts = jobs.reportsSince(state.cost_reports_seen);
  state.cost_reports_seen += texts.size();
  for (const auto& t : texts) {
    if (const auto cost = parseIterationCost(t)) state.cost_history.push_back(*cost);
  }
  // The solver reports every iteration but the last (the one that stops it): that one is the
  // final cost of the run's summary, taken once the result is in.
  const auto figures = state.last_figures.find("posegraph");
  if (!p.running && figures != state.last_figures.end() && figures->second.is_object()) {
    const nlohmann::json& f = figures->second;
    // A summary with its iteration log (posegraph::summaryJson with_iterations) is exact: the
    // progress text rounds the cost to 6 decimals.
    const auto log = f.find("iteration_log");
    if (log != f.end() && log->is_array() && !log->empty() && state.cost_reports_seen != ~std::size_t{0}) {
      state.cost_history.clear();
      for (const auto& it : *log) {
        if (it.contains("iteration") && it.contains("cost")) state.cost_history.emplace_back(it["iteration"].get<int>(), it["cost"].get<double>());
      }
      state.cost_reports_seen = ~std::size_t{0};  // taken; later reports of this run are none
      return;
    }
    const int last = state.cost_history.empty() ? 0 : state.cost_history.back().first;
    if (f.contains("iterations") && f["iterations"].is_number_integer() && f.contains("final_cost") &&
        f["final_cost"].is_number() && f["iterations"].get<int>() == last + 1) {
      state.cost_history.emplace_back(last + 1, f["final_cost"].get<double>());
    }
  }
}

std::shared_ptr<const std::map<session::ScanId, Eigen::Vector3d>> trajectoryPositions(const session::Session& session) {
  auto out = std::make_shared<std::map<session::ScanId, Eigen::Vector3d>>();
  for (const auto& scan : session.scans) {
    if (const auto pose = scan.bestPose()) (*out)[scan.id] = pose->translation();
  }
  return out;
}

std::vector<float> costPlotValues(const std::vector<std::pair<int, double>>& history, bool log_scale) {
  std::vector<float> ys;
  ys.reserve(history.size());
  double smallest = DBL_MAX;
  for (const auto& [it, cost] : history) {
    if (cost > 0) smallest = std::min(smallest, cost);
  }
  for (const auto& [it, cost] : history) {
    if (!log_scale) ys.push_back(static_cast<float>(cost));
    else ys.push_back(static_cast<float>(std::log10(cost > 0 ? cost : (smallest < DBL_MAX ? smallest : 1.0))));
  }
  return ys;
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
    const std::vector<float> ys = costPlotValues(state.cost_history, state.cost_log_scale);
    // The overlay: start -> end of the run (the start is the initial chi2 once the summary is in).
    char overlay[96];
    const auto f = state.last_figures.find("posegraph");
    const bool done = !running && f != state.last_figures.end() && f->second.is_object() && f->second.contains("initial_chi2");
    if (done) {
      std::snprintf(overlay, sizeof overlay, "chi2 %.4g at the start -> %.4g", number(f->second, "initial_chi2"),
                    number(f->second, "final_chi2"));
    } else {
      std::snprintf(overlay, sizeof overlay, "%.4g -> %.4g", state.cost_history.front().second, state.cost_history.back().second);
    }
    const char* label = state.cost_log_scale ? "log10 cost (robust chi2) per iteration" : "cost (robust chi2) per iteration";
    ImGui::TextUnformatted(label);
    ImGui::PlotLines("##cost", ys.data(), static_cast<int>(ys.size()), 0, overlay, FLT_MAX, FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 90));
    record(state, "posegraph/plot");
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
