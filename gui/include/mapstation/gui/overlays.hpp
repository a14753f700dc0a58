#pragma once
// What the 3D view draws over a view's own subject (#18). A view always draws its subject: the
// map view its points, the graph view its edges and vertices, the loops view its loop closures,
// the grid view the grid alone, the plan view the grid with the plan's path over it. The toggles
// (View panel, kept in PanelState) add or remove the rest:
//   grid        the grid map under the points of the map view
//   plan        the plan's path in the map view
//   trajectory  the trajectory line of the map, plan and loops views
//   loop_edges  every loop closure (by status) over the map view's points (the selected loop is
//               drawn whatever this says)
namespace mapstation::gui {

struct Overlays {
  bool grid = true;
  bool plan = true;
  bool trajectory = true;
  bool loop_edges = false;

  bool operator==(const Overlays& o) const {
    return grid == o.grid && plan == o.plan && trajectory == o.trajectory && loop_edges == o.loop_edges;
  }
  bool operator!=(const Overlays& o) const { return !(*this == o); }
};

}  // namespace mapstation::gui
