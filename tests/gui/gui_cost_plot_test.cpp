// The pose-graph cost plot as the operator sees it (#18): after a run whose cost falls, the panel
// labels the axis with what is plotted, and the curve drawn in the window falls from its first
// column to its last. Driven through the GUI test driver; pixels of the window.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/step_panels.hpp"
#include "test_data.hpp"
#include "window_pixels.hpp"

namespace mapstation::gui {
namespace {

using Driver = test::GuiTestDriver;

// The curve's top pixel in each column of the plot's box (-1 where the column has none): pixels
// of ImGui's PlotLines colour.
std::vector<int> curveRows(const std::vector<std::uint8_t>& image, const std::array<float, 4>& box) {
  const ImVec4 c = ImGui::GetStyle().Colors[ImGuiCol_PlotLines];
  const int r = static_cast<int>(std::lround(c.x * 255)), g = static_cast<int>(std::lround(c.y * 255)),
            b = static_cast<int>(std::lround(c.z * 255));
  std::vector<int> rows;
  for (int x = static_cast<int>(box[0]) + 2; x < static_cast<int>(box[2]) - 2; ++x) {
    int top = -1;
    for (int y = static_cast<int>(box[1]) + 2; y < static_cast<int>(box[3]) - 2 && top < 0; ++y) {
      const std::size_t i = (static_cast<std::size_t>(y) * Driver::kWidth + x) * 4;
      if (std::abs(image[i] - r) <= 20 && std::abs(image[i + 1] - g) <= 20 && std::abs(image[i + 2] - b) <= 20) top = y;
    }
    rows.push_back(top);
  }
  return rows;
}

TEST(CostPlot, TheAxisIsLabelledAndTheCurveFallsOnTheScreen) {
  // A straight track whose odometry poses wander sideways: the optimisation pulls them back, the
  // cost falls over several iterations.
  const auto dir = test::freshTempDir("gui_cost_plot");
  test::makeGuiTestSession(dir, 5, 0, [](session::Session& s) {
    for (auto& scan : s.scans) scan.odometry->translation().y() = scan.id % 2 ? 0.8 : 0.0;
    s.settings["posegraph"] = {{"init", "poses"}};
  });
  Driver d(test::guiTestPipeline(), test::ClickScroll::IntoPanel);
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  ASSERT_TRUE(d.openSection("posegraph"));
  d.click("posegraph/run");
  d.waitForJob();
  const auto& history = d.app->state().cost_history;
  ASSERT_GE(history.size(), 3u);
  ASSERT_LT(history.back().second, history.front().second) << "the run's cost falls";

  for (const bool log_scale : {true, false}) {
    SCOPED_TRACE(log_scale ? "log" : "linear");
    d.app->state().cost_log_scale = log_scale;
    d.frames(1);
    d.scrollTo("posegraph/plot");
    d.frames(2);
    // The label says what the y axis holds, and it is on the screen beside the plot.
    // (The excess over the final cost, relative unless the final cost is ~0, as here: a graph
    // without loops is solved exactly.)
    const bool relative = std::abs(history.back().second) > 1e-9 * history.front().second;
    const std::string excess = relative ? "(cost - final) / final" : "cost - final";
    EXPECT_EQ(d.app->state().cost_axis_label,
              "robust chi2 per iteration, y = " + (log_scale ? "log10(" + excess + ")" : excess));
    const auto axis = d.box("posegraph/axis"), plot = d.box("posegraph/plot");
    EXPECT_GT(axis[2] - axis[0], 100.f);
    EXPECT_LE(axis[3], plot[1] + 1.f) << "the label sits above the plot";
    ASSERT_GT(plot[1], 0.f);
    ASSERT_LT(plot[3], Driver::kHeight - Driver::kLogHeight) << "the plot is scrolled into view";
    // The curve: drawn from the first column to the last, high at the start, low at the end.
    const std::vector<std::uint8_t> image = readWindowPixels(Driver::kWidth, Driver::kHeight, false);
    const std::vector<int> rows = curveRows(image, plot);
    std::size_t first = 0, last = rows.size();
    while (first < rows.size() && rows[first] < 0) ++first;
    while (last > first && rows[last - 1] < 0) --last;
    ASSERT_LT(first + 1, last) << "no curve drawn in the plot";
    EXPECT_LT(first, 12u) << "the curve starts at the left edge";
    EXPECT_GT(last, rows.size() - 12) << "the curve ends at the right edge";
    EXPECT_LT(rows[first] + 40, rows[last - 1]) << "the first column is higher than the last (rows " << rows[first] << ", "
                                                << rows[last - 1] << ")";
  }
}

}  // namespace
}  // namespace mapstation::gui
