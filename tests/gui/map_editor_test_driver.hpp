#pragma once
// What the grid editor tests share (map_editor_editing_test.cpp: painting, no-go areas, saving;
// map_editor_unsaved_test.cpp: prompts, autosave and steps run on unsaved edits): a session with
// a grid map, and the GUI test driver opening it in the grid view with editor shortcuts.
#include <gtest/gtest.h>
#include <imgui.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/session/session_parts.hpp"
#include "test_data.hpp"

namespace mapstation::gui::map_editor_test {

using geometry::Occupancy;

inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The GUI test session plus a 16 x 12 m grid at 0.1 m: free, a wall along y = -4.
inline std::filesystem::path makeSessionWithGrid(const std::string& name) {
  const auto dir = test::freshTempDir(name);
  test::makeGuiTestSession(dir, 4, 1, [&dir](session::Session& s) {
    geometry::OccupancyGrid grid(160, 120, 0.1, Occupancy::Free);
    grid.origin_x = -4.0;
    grid.origin_y = -6.0;
    for (int x = 0; x < grid.width; ++x) grid.at(x, 20) = Occupancy::Occupied;
    std::filesystem::create_directories(dir / "map");
    io::writeGridMap(dir / "map" / "grid.yaml", grid);
    s.grid_map = "map/grid.yaml";
  });
  return dir;
}

// The shared driver, opening sessions in the grid view with the grid loaded for editing.
struct Driver : test::GuiTestDriver {
  using test::GuiTestDriver::GuiTestDriver;  // a pipeline of the test's own (e.g. slow steps)
  void open(const std::filesystem::path& dir) {
    ASSERT_TRUE(app->openSession(dir));
    app->state().view = View::Grid;
    app->state().request_frame = true;
    waitForClouds();
    frames(2);
    ASSERT_TRUE(app->mapEditor().grid()) << "the grid was not opened for editing";
  }
  const mapping::GridLayers& layers() { return *app->mapEditor().grid(); }
  Occupancy cellAt(double x, double y) {
    const Eigen::Vector2i c = mapping::cellOf(layers().grid, {x, y});
    return layers().grid.at(c.x(), c.y());
  }
  // One obstacle stroke across free cells (y = 2 m, x = 5 to 7 m); returns the cells with it.
  std::vector<Occupancy> paintAnObstacle() {
    app->state().editor.tool = GridTool::Obstacle;
    stroke({{5.0, 2.0}, {7.0, 2.0}});
    return layers().grid.cells;
  }
  // One stroke of the Free brush over the wall (y = -4 m, x = 5 to 7 m).
  void freeSomeOfTheWall() {
    app->state().editor.tool = GridTool::Free;
    stroke({{5.0, -4.0}, {7.0, -4.0}});
  }
  // The Session panel's Open... for `folder` (the file dialog starts there; its Open takes it),
  // and two frames for a prompt to show.
  void pressOpen(const std::filesystem::path& folder) {
    app->state().open_path = folder.string();
    frames(1);
    click("session/open_dialog");
    click("filedialog/ok");
    frames(2);
  }
  // Presses "<step>/run" and draws two frames; true when the step's job then runs (no question
  // comes first: the steps read the session's grid, unsaved edits included).
  bool pressRun(const std::string& step) {
    scrollTo(step + "/run");
    click(step + "/run");
    frames(2);
    return app->jobs().running() || app->jobs().progress().run > 0;
  }
  // A frame for a due autosave to start, its worker waited for, a frame to take its result.
  void finishAutosave() {
    frames(1);
    app->autosaver().wait();
    frames(1);
  }
};

// The cells of a grid map as they are on disk.
inline std::vector<Occupancy> cellsOnDisk(const std::filesystem::path& yaml) { return session::readGridFiles(yaml)->grid.cells; }

inline std::size_t countColor(const std::vector<std::uint8_t>& image, const Rgba& color) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < image.size(); i += 4) {
    n += image[i] == color[0] && image[i + 1] == color[1] && image[i + 2] == color[2];
  }
  return n;
}

}  // namespace mapstation::gui::map_editor_test
