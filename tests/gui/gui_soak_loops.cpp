// The soak's Loop closures panel (see gui_soak_actions.hpp): Add loop by two picks, a row of the
// loop table, its buttons, and the loop workbench opened on a loop.
#include <cstdio>
#include <cstdlib>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"

namespace mapstation::test::soak {

void Soak::addLoopByPicks() {
  const int n = static_cast<int>(d_.app->session().scans.size());
  addLoopBetween(pick(n), pick(n));
}

bool Soak::addLoopBetween(int a, int b) {
  gui::PanelState& st = d_.app->state();
  if (!st.adding_loop && drawn("loops/add")) {
    d_.scrollTo("loops/add");
    d_.click("loops/add");
  }
  const std::size_t loops = d_.app->session().loop_closures.size();
  // A click on the odometry edge a third of the way from each scan to its neighbour: the nearer
  // end of an edge is the scan picked (a click on the scan itself can hit a loop ending there).
  const auto& scans = d_.app->session().scans;
  auto pixel = [&](std::size_t i) {
    const auto pose = scans[i].bestPose();
    const Eigen::Vector3f at = pose ? Eigen::Vector3f(pose->translation().cast<float>()) : Eigen::Vector3f::Zero();
    return gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight, at);
  };
  for (const int index : {a, b}) {
    if (!st.adding_loop || scans.size() < 2) break;
    const std::size_t i = static_cast<std::size_t>(index) % scans.size();
    const std::size_t j = i + 1 < scans.size() ? i + 1 : i - 1;
    const Eigen::Vector2f px = pixel(i) + 0.3f * (pixel(j) - pixel(i));
    d_.clickAt(ImVec2(px.x(), px.y()));
    if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
      std::printf("add loop: scan %d at %.0f,%.0f, %zu picked, adding %d\n", index, px.x(), px.y(), st.add_loop_picks.size(), st.adding_loop);
    }
  }
  if (d_.app->session().loop_closures.size() <= loops) {
    if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
      for (const auto& line : d_.app->state().log) std::printf("log: %s\n", line.text.c_str());
    }
    return false;
  }
  ++counts.loops_added;
  return true;
}

bool Soak::selectLoop(int index) {
  const auto& loops = d_.app->session().loop_closures;
  if (loops.empty()) return false;
  d_.app->state().loop_filter = 0;
  d_.frame();
  const std::string row = "loops/row/" + std::to_string(loops[static_cast<std::size_t>(index) % loops.size()].id);
  if (!drawn(row)) return false;
  d_.scrollTo(row);
  d_.click(row);
  return true;
}

void Soak::loopButton(const std::string& button) {
  const std::string widget = "loops/" + button;
  if (!drawn(widget)) return;
  d_.scrollTo(widget);
  d_.click(widget);
}

void Soak::loopWorkbench() {
  gui::PanelState& st = d_.app->state();
  if (!st.workbench.loop) {
    if (!selectLoop(pick(16)) || !press("workbench/open")) return;
    ++counts.workbench;
  }
  static const char* fields[] = {"workbench/nudge_x", "workbench/nudge_y", "workbench/nudge_z", "workbench/nudge_w"};
  const std::string field = fields[pick(4)];
  switch (pick(10)) {
    case 0:
    case 1:
      if (drawn(field)) {  // the field's - or + button (the right end of its hit box)
        d_.scrollTo(field);
        const auto b = d_.box(field);
        const float h = b[3] - b[1];
        const float x = b[2] - (pick(2) ? 0.5f : 1.5f) * h;
        for (int i = 0, n = 1 + pick(3); i < n; ++i) d_.clickAt(ImVec2(x, 0.5f * (b[1] + b[3])));
      }
      break;
    case 2: {
      static const char* values[] = {"0.3", "-2", "1e30", "nan", "-1e30", "45", "720", "inf"};
      typeInto(field, values[pick(static_cast<int>(std::size(values)))]);
      break;
    }
    case 3: ctrlDrag(true); break;  // the nudge by hand
    case 4: press("workbench/align"); break;
    case 5: press(pick(2) ? "workbench/before" : "workbench/after"); break;
    case 6: press("workbench/reset_nudge"); break;
    case 7: press("workbench/accept"); break;
    case 8: press("workbench/reject"); break;
    default: press("workbench/leave"); break;
  }
  timePasses(1 + pick(4));
}

}  // namespace mapstation::test::soak
