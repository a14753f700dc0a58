// The soak's step panels (see gui_soak_actions.hpp): a step's Run button, Cancel, a grid stroke
// while a job runs (which refuses nothing the stroke does not touch), and the plan animation.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/gui/step_panels.hpp"

namespace mapstation::test::soak {

using gui::GridTool;

void Soak::openSectionOf(const std::string& step) {
  if (step == "loops" || step == "align") return;  // the Loop closures panel is open by default
  if (!drawn(step + "/run")) {
    if (step == "odometry") {
      d_.openSection("odometry");
    } else if (d_.has("header/" + step)) {
      d_.scrollTo("header/" + step);
      d_.click("header/" + step);
    }
  }
}

bool Soak::runStep(const std::string& step) {
  openSectionOf(step);
  if (!drawn(step + "/run")) return false;
  d_.scrollTo(step + "/run");
  const std::uint64_t run = d_.app->jobs().progress().run;
  if (!d_.click(step + "/run")) return false;
  return d_.app->jobs().progress().run != run;
}

void Soak::cancelJob() {
  if (!d_.app->jobs().running()) return;
  press("job/cancel");
  if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
    const auto b = d_.box("job/cancel");
    std::printf("cancel: box %.0f,%.0f-%.0f,%.0f, requested %d, running %d\n", b[0], b[1], b[2], b[3],
                d_.app->jobs().progress().cancel_requested, d_.app->jobs().running());
  }
}

void Soak::strokeDuringJob(const std::string& step) {
  if (d_.app->jobs().running() || !d_.app->mapEditor().grid()) return;
  if (!runStep(step)) return;
  // A job is refused only when what it read or replaces changed while it ran: a grid stroke leaves
  // a refine or an odometry run alone (both kept), and flatten and plan lock the grid editor.
  const bool grid_job = step == "flatten" || step == "plan";
  const std::uint64_t grid_before = d_.app->session().revisions.grid;
  const int refused_before = counts.jobs_refused;
  paintStroke(GridTool::Obstacle);
  if (grid_job && d_.app->jobs().running())
    EXPECT_EQ(d_.app->session().revisions.grid, grid_before) << last_action << ": the grid editor is locked while " << step << " runs";
  d_.waitForJob();
  scanLog();
  EXPECT_EQ(counts.jobs_refused, refused_before) << last_action << ": a grid stroke spoils no " << step;
}

void Soak::planAnimation() {
  openSectionOf("plan");
  if (!drawn("plan/play") || !d_.app->state().plan_motion) {
    timePasses(1);
    return;
  }
  switch (pick(6)) {
    case 0:
    case 1: d_.scrollTo("plan/play"); d_.click("plan/play"); break;  // Play / Pause
    case 2: d_.scrollTo("plan/restart"); d_.click("plan/restart"); break;
    case 3: {  // seek: a click somewhere on the time slider
      d_.scrollTo("plan/time");
      const auto b = d_.box("plan/time");
      d_.clickAt(ImVec2(b[0] + std::uniform_real_distribution<float>(0.f, 1.f)(rng_) * (b[2] - b[0]), 0.5f * (b[1] + b[3])));
      break;
    }
    case 4: typeInto("plan/speed", pick(2) ? "50" : "100"); break;
    default: d_.scrollTo("plan/show_robot"); d_.click("plan/show_robot"); break;
  }
  timePasses(1 + pick(10));
}

}  // namespace mapstation::test::soak
