#include "gui_test_session.hpp"

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::test {

session::Session makeGuiTestSession(const std::filesystem::path& folder, int scans, int loops) {
  std::filesystem::create_directories(folder / "scans");
  session::Session s;
  s.name = "gui test";
  for (int i = 0; i < scans; ++i) {
    // A floor patch and two walls (three planes fix all six degrees of freedom), in the scan's
    // own frame.
    geometry::PointCloud cloud;
    for (int a = 0; a < 40; ++a) {
      for (int b = 0; b < 40; ++b) {
        cloud.points.emplace_back(-2.0 + 0.1 * a, -2.0 + 0.1 * b, -0.5);
        cloud.points.emplace_back(3.0, -2.0 + 0.1 * a, -0.5 + 0.05 * b);
        cloud.points.emplace_back(-2.0 + 0.1 * a, 2.0, -0.5 + 0.05 * b);
        cloud.intensity.push_back(static_cast<float>(a));
        cloud.intensity.push_back(static_cast<float>(b));
        cloud.intensity.push_back(50.f);
      }
    }
    const std::string file = "scans/scan_" + std::to_string(i) + ".pcd";
    io::writePointCloud(folder / file, cloud);
    session::Scan scan;
    scan.id = i;
    scan.file = file;
    scan.t_begin = 0.1 * i;
    scan.t_end = 0.1 * i + 0.1;
    session::Pose3 pose = session::Pose3::Identity();
    pose.translation() = Eigen::Vector3d(2.0 * i, 0.0, 0.5);
    scan.odometry = pose;
    s.scans.push_back(scan);
    if (i > 0) {
      session::PoseGraphEdge e;
      e.from = i - 1;
      e.to = i;
      e.measurement.translation() = Eigen::Vector3d(2.0, 0, 0);
      s.edges.push_back(e);
    }
  }
  for (int k = 0; k < loops; ++k) {
    session::LoopClosure loop;
    loop.id = k + 1;
    loop.from = 0;
    loop.to = scans - 1 - k;
    loop.measurement.translation() = Eigen::Vector3d(2.0 * loop.to, 0, 0);
    loop.fitness = 0.8 - 0.1 * k;
    loop.inlier_rmse = 0.02;
    loop.method = "icp";
    s.loop_closures.push_back(loop);
  }
  session::saveSession(s, folder);
  return session::loadSession(folder);
}

session::Session makeGuiTestSession(const std::filesystem::path& folder, int scans, int loops,
                                    const std::function<void(session::Session&)>& change) {
  session::Session s = makeGuiTestSession(folder, scans, loops);
  change(s);
  session::saveSession(s, folder);
  return s;
}

void addRoomGridAndQuickPlan(const std::filesystem::path& folder, session::Session& s) {
  geometry::OccupancyGrid grid(80, 50, 0.1, geometry::Occupancy::Free);
  for (int x = 0; x < grid.width; ++x) grid.at(x, 0) = grid.at(x, grid.height - 1) = geometry::Occupancy::Occupied;
  for (int y = 0; y < grid.height; ++y) grid.at(0, y) = grid.at(grid.width - 1, y) = geometry::Occupancy::Occupied;
  grid.origin_x = -1.0;
  grid.origin_y = -2.5;
  io::writeGridMap(folder / "map.yaml", grid);
  s.grid_map = "map.yaml";
  s.settings["plan"] = {{"time_limit", 0.5}, {"radius", 0.3}};
}

}  // namespace mapstation::test
