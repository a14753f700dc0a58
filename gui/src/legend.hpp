#pragma once
// The legend in the corner of the 3D view (#18): the scale of the point colouring (a colour bar
// with the value range and its units: height, intensity, correction size; the per-scan hues) and
// the colours of what else the view draws (grid cells, trajectory, plan, edges, loop statuses).
// Read off the Scene the renderer draws, so the window and `--screenshot` show the same legend.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "mapstation/gui/scene.hpp"
#include "mapstation/gui/session_scene.hpp"

namespace mapstation::gui {

struct Legend {
  // The colour bar (ramp): shown when the view's points are coloured by a value.
  bool ramp = false;
  std::string title;  // "height", "intensity", "correction size"
  std::string units;  // "m", "sensor units"
  float min = 0.f, max = 0.f;
  // Categories: name and colour (scan hues, grid cells, lines).
  std::vector<std::pair<std::string, Rgba>> swatches;

  bool empty() const { return !ramp && swatches.empty(); }
  // One line: "height -1.20 .. 3.40 m; trajectory, plan path" (the log, tests, --screenshot).
  std::string text() const;
};

// What `scene`, drawn as `view`, needs explained.
Legend legendFor(const Scene& scene, View view);

// The ramp of shaders/colormap.glsl (blue, cyan, green, yellow, red over t in [0, 1]).
Rgba rampColor(float t);

// Draws the legend with ImGui on the background draw list (over the 3D view, under the panels),
// in the bottom-right corner of `viewport` (x0, y0, x1, y1; empty: the whole display). Returns
// the box it covers (x0, y0, x1, y1), zeros when there is nothing to draw.
std::array<float, 4> drawLegend(const Legend& legend, const std::array<float, 4>& viewport);

}  // namespace mapstation::gui
