// The Plan panel: robot parameters, the plan's figures, and the animated robot.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mapstation/gui/run_summary_table.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "mapstation/planning/coverage_planner.hpp"
#include "mapstation/session/plan_staleness.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

// The animation's speed-up: slower than a tenth is a still picture, faster than 100x a jump.
constexpr float kMinSpeed = 0.1f, kMaxSpeed = 100.0f;

double number(const nlohmann::json& j, const char* key, double fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// Distance driven `tau` seconds into a segment of `length` entered at v0 and left at v1: the
// profile planning::segmentTime times (accelerate at a, cruise at v_max if reached, brake at a).
double distanceInSegment(double length, double v0, double v1, double tau, const planning::KinematicLimits& lim) {
  const double a = lim.a_max;
  const double vp = std::min(lim.v_max, std::sqrt((2.0 * a * length + v0 * v0 + v1 * v1) / 2.0));
  const double t_acc = std::max(0.0, (vp - v0) / a), d_acc = std::max(0.0, (vp * vp - v0 * v0) / (2.0 * a));
  const double d_dec = std::max(0.0, (vp * vp - v1 * v1) / (2.0 * a));
  const double d_cruise = std::max(0.0, length - d_acc - d_dec);
  const double t_cruise = vp > 0 ? d_cruise / vp : 0.0;
  double s = 0.0;
  if (tau <= t_acc) {
    s = v0 * tau + 0.5 * a * tau * tau;
  } else if (tau <= t_acc + t_cruise) {
    s = d_acc + vp * (tau - t_acc);
  } else {
    const double u = std::min(tau - t_acc - t_cruise, std::max(0.0, (vp - v1) / a));
    s = d_acc + d_cruise + vp * u - 0.5 * a * u * u;
  }
  return std::clamp(s, 0.0, length);
}

double speedInSegment(double length, double v0, double v1, double tau, const planning::KinematicLimits& lim) {
  const double a = lim.a_max;
  const double vp = std::min(lim.v_max, std::sqrt((2.0 * a * length + v0 * v0 + v1 * v1) / 2.0));
  const double t_acc = std::max(0.0, (vp - v0) / a);
  const double d_acc = (vp * vp - v0 * v0) / (2.0 * a), d_dec = (vp * vp - v1 * v1) / (2.0 * a);
  const double t_cruise = vp > 0 ? std::max(0.0, length - d_acc - d_dec) / vp : 0.0;
  if (tau <= t_acc) return v0 + a * tau;
  if (tau <= t_acc + t_cruise) return vp;
  return std::max(v1, vp - a * (tau - t_acc - t_cruise));
}

// The plan against the grid as it is now (#18), again only when the plan or the grid moved.
const session::PlanStaleness& planCheck(const PanelContext& c, PanelState& state) {
  const auto& s = c.session;
  const std::string key = s.folder.string() + "|" + s.plan + "|" + s.grid_map + "|" + std::to_string(s.revisions.plan) + "|" +
                          std::to_string(s.revisions.grid) + "|" + std::to_string(reinterpret_cast<std::uintptr_t>(s.grid_data.get()));
  if (!state.plan_check || state.plan_check_key != key) {
    state.plan_check = std::make_shared<const session::PlanStaleness>(session::checkSessionPlan(s));
    state.plan_check_key = key;
  }
  return *state.plan_check;
}

}  // namespace

PlanMotion makePlanMotion(const std::vector<Eigen::Vector3d>& plan, const planning::KinematicLimits& limits, double radius) {
  PlanMotion m;
  m.limits = limits;
  m.radius = radius;
  for (const auto& p : plan) m.path.emplace_back(p.x(), p.y());
  const std::size_t n = m.path.size();
  const planning::PathTiming timing = planning::timePath(m.path, limits);
  m.t = timing.t;
  m.total_time = timing.total_time;
  m.length = timing.length;
  m.v.assign(n, 0.0);
  m.distance.assign(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double length = (m.path[k + 1] - m.path[k]).norm();
    m.distance[k + 1] = m.distance[k] + length;
    if (length <= 1e-9) {
      m.v[k + 1] = m.v[k];
      continue;
    }
    // segmentTime falls as the exit speed rises: bisect for the exit speed giving the model's time.
    const double v0 = m.v[k], dt = m.t[k + 1] - m.t[k];
    double lo = 0.0, hi = std::min(limits.v_max, std::sqrt(v0 * v0 + 2.0 * limits.a_max * length));
    for (int i = 0; i < 80; ++i) {
      const double mid = 0.5 * (lo + hi);
      (planning::segmentTime(length, v0, mid, limits) > dt ? lo : hi) = mid;
    }
    m.v[k + 1] = 0.5 * (lo + hi);
  }
  if (n > 0) m.v[n - 1] = 0.0;
  return m;
}

RobotPose robotAt(const PlanMotion& m, double time) {
  RobotPose r;
  const std::size_t n = m.path.size();
  if (n == 0) return r;
  r.position = m.path.front();
  if (n < 2) return r;
  time = std::clamp(time, 0.0, m.total_time);
  // The segment holding `time`: the last non-empty one starting at or before it.
  std::size_t k = static_cast<std::size_t>(std::upper_bound(m.t.begin(), m.t.end(), time) - m.t.begin());
  k = k == 0 ? 0 : k - 1;
  k = std::min(k, n - 2);
  while (k > 0 && (m.path[k + 1] - m.path[k]).norm() <= 1e-9) --k;  // repeats take no time (the end)
  const Eigen::Vector2d d = m.path[k + 1] - m.path[k];
  const double length = d.norm();
  r.segment = k;
  if (length <= 1e-9) {
    r.position = m.path[k];
    return r;
  }
  const double tau = std::max(0.0, time - m.t[k]);
  const double s = distanceInSegment(length, m.v[k], m.v[k + 1], tau, m.limits);
  r.position = m.path[k] + d * (s / length);
  r.heading = std::atan2(d.y(), d.x());
  r.speed = speedInSegment(length, m.v[k], m.v[k + 1], tau, m.limits);
  r.distance = m.distance[k] + s;
  return r;
}

planning::KinematicLimits planLimits(const session::Session& session, const nlohmann::json& report, double* radius) {
  const planning::CoveragePlanOptions defaults;
  planning::KinematicLimits lim = defaults.limits;
  double rad = defaults.radius;
  const auto settings = session.settings.find("plan");
  nlohmann::json from = report.is_object() && report.contains("options") ? report["options"]
                        : settings != session.settings.end()             ? *settings
                                                                         : nlohmann::json::object();
  lim.v_max = number(from, "v_max", number(from, "vmax", lim.v_max));  // vmax: older plan reports and sessions
  lim.a_max = number(from, "a_max", number(from, "amax", lim.a_max));
  lim.sharp_turn_deg = number(from, "sharp_turn_deg", lim.sharp_turn_deg);
  rad = number(from, "radius", rad);
  if (!lim.validate().empty()) lim = defaults.limits;
  if (radius) *radius = rad;
  return lim;
}

void updatePlanAnimation(const PanelContext& c, PanelState& state, double dt) {
  if (!c.has_session || !c.files) {
    state.plan_motion.reset();
    state.plan_motion_revision = ~0ull;
    state.plan_playing = false;
    return;
  }
  const SessionFiles& files = *c.files;
  // The plan file's revision (and the settings', which give the limits when there is no report).
  const std::uint64_t revision = files.plan_revision * 1000003ull + c.session.revisions.settings;
  if (revision != state.plan_motion_revision) {
    state.plan_motion_revision = revision;
    state.plan_motion.reset();
    if (files.plan.size() >= 2) {
      double radius = 0.25;
      const planning::KinematicLimits lim = planLimits(c.session, files.plan_report, &radius);
      state.plan_motion = std::make_shared<PlanMotion>(makePlanMotion(files.plan, lim, radius));
    }
  }
  if (!state.plan_motion) {
    state.plan_playing = false;
    return;
  }
  const double total = state.plan_motion->total_time;
  state.plan_time = std::clamp(state.plan_time, 0.0, total);
  if (state.plan_playing) {
    state.plan_time += dt * static_cast<double>(state.plan_speed);
    if (state.plan_time >= total) {
      state.plan_time = total;
      state.plan_playing = false;
    }
  }
}

std::optional<SceneOptions::Robot> animatedRobot(const PanelState& state) {
  if (!state.plan_animate || !state.plan_motion || state.plan_motion->path.size() < 2) return std::nullopt;
  const RobotPose pose = robotAt(*state.plan_motion, state.plan_time);
  SceneOptions::Robot r;
  r.position = pose.position;
  r.heading = pose.heading;
  r.radius = state.plan_motion->radius;
  r.segment = pose.segment;
  return r;
}

void drawPlanPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  drawStepPanel("plan", c, state, commands, /*figures=*/false);
  if (!c.has_session) return;
  ImGui::PushID("plan_view");
  if (state.last_summary.count("plan")) ImGui::TextWrapped("last run: %s", state.last_summary["plan"].c_str());
  // The report of the plan on show (the JSON beside its CSV), else what the last run said.
  const nlohmann::json* report = c.files && c.files->plan_report.is_object() ? &c.files->plan_report : nullptr;
  if (!report && state.last_figures.count("plan") && state.last_figures["plan"].is_object()) report = &state.last_figures["plan"];
  double radius = 0.25;
  const planning::KinematicLimits lim = planLimits(c.session, report ? *report : nlohmann::json(), &radius);
  ImGui::TextWrapped("robot: radius %.2f m, v_max %.2f m/s, a_max %.2f m/s^2", radius, lim.v_max, lim.a_max);
  ImGui::Text("stops at turns sharper than %.0f deg", lim.sharp_turn_deg);
  if (report) {
    const nlohmann::json& r = *report;
    ImGui::Text("coverage time %.1f s, path %.1f m, %d turns", number(r, "coverage_time_s", 0), number(r, "length_m", 0),
                static_cast<int>(number(r, "turns", 0)));
    ImGui::TextWrapped("covered %.1f %% of the reachable area (%.1f m^2), %d collisions when planned", 100.0 * number(r, "covered_fraction", 0),
                number(r, "reachable_area_m2", 0), static_cast<int>(number(r, "collisions", 0)));
  }
  // Stale or not, and the collisions with the grid as it is now (not the report's).
  if (!c.session.plan.empty() && !c.session.grid_map.empty()) {
    const session::PlanStaleness& check = planCheck(c, state);
    const bool bad = check.stale || check.collisions > 0 || !check.error.empty();
    ImGui::PushStyleColor(ImGuiCol_Text, bad ? ImVec4(1.f, 0.55f, 0.25f, 1.f) : ImVec4(0.6f, 0.9f, 0.6f, 1.f));
    if (!check.error.empty()) {
      ImGui::TextWrapped("%s", check.summary().c_str());
    } else {
      ImGui::TextWrapped("%s: %zu collisions with the current grid", check.stale ? "STALE (made from an older grid)"
                                                                    : check.made_from.empty() ? "grid of the plan not recorded"
                                                                                              : "up to date",
                         check.collisions);
    }
    ImGui::PopStyleColor();
    record(state, "plan/staleness");
    if (check.stale) tooltip(("re-run the plan step on the edited grid\n" + check.summary()).c_str());
  }
  // Every figure of the last run, as the other steps show theirs (#18); without a run in this
  // sitting, the report of the plan on show.
  if (state.last_figures.count("plan") && state.last_figures["plan"].is_object()) {
    drawSummaryTable("plan", state.last_figures["plan"], state);
  } else if (report) {
    drawSummaryTable("plan", *report, state);
  }
  const PlanMotion* motion = state.plan_motion.get();
  if (!motion) {
    ImGui::TextDisabled("no plan to animate (run the plan step)");
    ImGui::PopID();
    return;
  }
  ImGui::Separator();
  ImGui::Text("animation: %.1f s over %.1f m (time model)", motion->total_time, motion->length);
  const char* play_label = state.plan_playing ? "Pause" : "Play";
  if (ImGui::Button(play_label)) {
    if (!state.plan_playing && state.plan_time >= motion->total_time) state.plan_time = 0.0;
    state.plan_playing = !state.plan_playing;
    state.plan_animate = true;
    // The grid view shows the grid alone, and the map view the plan only as an overlay.
    if (state.view != View::Plan && !(state.view == View::Map && state.overlays.plan)) {
      state.view = View::Plan;
      state.request_frame = true;
    }
  }
  record(state, "plan/play");
  ImGui::SameLine();
  if (ImGui::Button("Restart")) {
    state.plan_time = 0.0;
    state.plan_animate = true;
  }
  record(state, "plan/restart");
  ImGui::SameLine();
  ImGui::Checkbox("show robot", &state.plan_animate);
  record(state, "plan/show_robot");
  float t = static_cast<float>(state.plan_time);
  // AlwaysClamp: values typed after Ctrl+click stay in the ranges too (#18: a speed of 1e6 was taken).
  if (ImGui::SliderFloat("time (s)", &t, 0.0f, static_cast<float>(motion->total_time), "%.1f", ImGuiSliderFlags_AlwaysClamp)) {
    state.plan_time = std::clamp(static_cast<double>(t), 0.0, motion->total_time);
    state.plan_animate = true;
  }
  record(state, "plan/time");
  ImGui::SliderFloat("speed x", &state.plan_speed, kMinSpeed, kMaxSpeed, "%.1f", ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  state.plan_speed = std::clamp(state.plan_speed, kMinSpeed, kMaxSpeed);
  record(state, "plan/speed");
  const RobotPose pose = robotAt(*motion, state.plan_time);
  ImGui::TextWrapped("robot at (%.2f, %.2f) m, %.2f m/s, %.1f of %.1f m", pose.position.x(), pose.position.y(), pose.speed,
              pose.distance, motion->length);
  ImGui::PopID();
}

}  // namespace mapstation::gui
