// The soak's Map section (see gui_soak_actions.hpp): grid strokes with the brush tools and no-go
// polygons, in the grid view.
#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_soak_actions.hpp"
#include "mapstation/gui/map_editor.hpp"

namespace mapstation::test::soak {

using gui::GridTool;
using gui::View;

void Soak::ensureGridView() {
  gui::PanelState& st = d_.app->state();
  if (st.view == View::Graph || st.view == View::Loops) d_.tap(GLFW_KEY_4);
}

void Soak::paintStroke(std::optional<GridTool> with) {
  if (!d_.app->mapEditor().grid()) return;
  ensureGridView();
  // The Map section's tool buttons when they are drawn, else the tool as the panel sets it.
  static const GridTool tools[] = {GridTool::Obstacle, GridTool::Obstacle, GridTool::Free,      GridTool::Unknown,
                                   GridTool::Restore,  GridTool::NoGoBrush, GridTool::NoGoEraser};
  const GridTool tool = with ? *with : tools[pick(static_cast<int>(std::size(tools)))];
  const std::string button = std::string("editor/tool/") + gui::gridToolName(tool);
  if (pick(2) && drawn(button)) {
    d_.scrollTo(button);
    d_.click(button);
  }
  d_.app->state().editor.tool = tool;
  if (pick(3) == 0) d_.app->state().editor.brush_radius = 0.05f * static_cast<float>(1 + pick(40));
  std::vector<Eigen::Vector2d> path;
  Eigen::Vector2d p(std::uniform_real_distribution<double>(-3.0, 11.0)(rng_), std::uniform_real_distribution<double>(-5.5, 5.5)(rng_));
  for (int i = 0, n = 2 + pick(5); i < n; ++i) {
    path.push_back(p);
    p += Eigen::Vector2d(std::uniform_real_distribution<double>(-1.5, 1.5)(rng_), std::uniform_real_distribution<double>(-1.5, 1.5)(rng_));
  }
  d_.stroke(path);
  if (std::getenv("MAPSTATION_GUI_TEST_VERBOSE")) {
    const ImVec2 px = d_.pixelOf(path.front().x(), path.front().y());
    std::printf("stroke %s from %.1f,%.1f (pixel %.0f,%.0f), view %d, capture %d, undo '%s'\n", gui::gridToolName(tool), path.front().x(),
                path.front().y(), px.x, px.y, static_cast<int>(d_.app->state().view), ImGui::GetIO().WantCaptureMouse,
                d_.app->stack().canUndo() ? d_.app->stack().undoLabel().c_str() : "");
  }
  ++counts.strokes;
  if (pick(2)) d_.app->state().editor.tool = GridTool::Navigate;
}

void Soak::noGoPolygon() {
  if (!d_.app->mapEditor().grid()) return;
  ensureGridView();
  d_.app->state().editor.tool = GridTool::NoGoPolygon;
  const Eigen::Vector2d c(std::uniform_real_distribution<double>(-2.0, 10.0)(rng_), std::uniform_real_distribution<double>(-4.0, 4.0)(rng_));
  const int n = 1 + pick(6);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n, r = 0.5 + 0.2 * pick(6);
    d_.clickAt(d_.pixelOf(c.x() + r * std::cos(a), c.y() + r * std::sin(a)));
  }
  switch (pick(3)) {
    case 0: d_.key(GLFW_KEY_ENTER); break;  // closes it when it has three vertices
    case 1: d_.key(GLFW_KEY_ESCAPE); break;
    default:
      if (drawn("editor/close_polygon")) d_.clickAt(d_.centre("editor/close_polygon"));
      break;
  }
  ++counts.polygons;
  if (pick(2)) d_.app->state().editor.tool = GridTool::Navigate;
}

}  // namespace mapstation::test::soak
