// The soak's View panel (see gui_soak_actions.hpp): view and colouring switches, Measure, the
// overlay toggles and the legend.
#include <gtest/gtest.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"

namespace mapstation::test::soak {

void Soak::switchView() {
  if (pick(2)) {
    d_.tap(GLFW_KEY_1 + pick(5));
  } else {
    d_.app->state().coloring = static_cast<gui::PointColoring>(pick(4));  // the colour combo's choice
    d_.frame();
  }
}

void Soak::measure() {
  gui::PanelState& st = d_.app->state();
  if (!st.measure.active || pick(4) == 0) {
    if (pick(2)) {
      d_.tap(GLFW_KEY_M);
    } else {
      if (!drawn("view/measure") && d_.has("header/view")) press("header/view");
      press("view/measure");
    }
  }
  // Clicks on a scan's origin (its points are near) or anywhere in the view.
  const auto& scans = d_.app->session().scans;
  for (int i = 0, n = 1 + pick(3); i < n; ++i) {
    const std::size_t s = static_cast<std::size_t>(pick(static_cast<int>(std::max<std::size_t>(scans.size(), 1))));
    const auto pose = s < scans.size() ? scans[s].bestPose() : std::nullopt;
    if (pose && pick(2)) {
      const Eigen::Vector2f px = gui::worldToPixels(d_.app->camera(), GuiTestDriver::kWidth, GuiTestDriver::kHeight,
                                                    Eigen::Vector3f(pose->translation().cast<float>()));
      d_.clickAt(ImVec2(px.x() + static_cast<float>(pick(21) - 10), px.y() + static_cast<float>(pick(21) - 10)));
    } else {
      d_.clickAt(inView());
    }
  }
  if (pick(4) == 0) press("measure/clear");
  if (pick(4) == 0) press("measure/done");
  ++counts.measured;
}

void Soak::overlayToggle() {
  const bool idle = noJobs();
  const std::string before = fingerprint(d_.app->session());
  const bool unsaved = d_.app->hasUnsavedChanges();
  if (!drawn("view/overlay/grid") && d_.has("header/view")) press("header/view");
  static const char* widgets[] = {"view/overlay/grid", "view/overlay/plan", "view/overlay/trajectory", "view/overlay/loops", "view/legend"};
  const std::string widget = widgets[pick(static_cast<int>(std::size(widgets)))];
  if (drawn(widget)) d_.clickAt(d_.centre(widget));
  d_.frame();
  ++counts.overlays;
  if (idle && noJobs()) {
    EXPECT_EQ(fingerprint(d_.app->session()), before) << last_action << ": an overlay is no session edit";
    EXPECT_EQ(d_.app->hasUnsavedChanges(), unsaved) << last_action;
  }
}

}  // namespace mapstation::test::soak
