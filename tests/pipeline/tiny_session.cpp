#include "tiny_session.hpp"

#include <cmath>

#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::test {

geometry::PointCloud tinyScanCloud(std::size_t k) {
  geometry::PointCloud cloud;
  const Eigen::Vector3d centers[] = {{0.25, 0.25, 0.25}, {3.25, 0.25, 0.25}};
  const Eigen::Vector3d offsets[] = {{-0.01, -0.01, 0.0}, {0.01, -0.01, 0.0}, {0.0, 0.01, -0.01}, {0.0, 0.0, 0.01}};
  for (const auto& c : centers) {
    for (const auto& o : offsets) {
      cloud.points.push_back(c + o);
      cloud.intensity.push_back(static_cast<float>(10 * k + cloud.intensity.size()));
    }
  }
  return cloud;
}

geometry::Pose3 tinyInitialPose(std::size_t k) {
  const double yaw = 0.01 * static_cast<double>(k);
  return geometry::makePose(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                            Eigen::Vector3d(static_cast<double>(k), 0.0, 0.0));
}

session::Session writeTinySession(const std::filesystem::path& folder, std::size_t scan_count) {
  std::filesystem::create_directories(folder / "scans");
  session::Session s;
  s.name = "tiny";
  for (std::size_t k = 0; k < scan_count; ++k) {
    const std::string file = "scans/scan_" + std::to_string(k) + ".pcd";
    io::writePointCloud(folder / file, tinyScanCloud(k));
    session::Scan scan;
    scan.id = static_cast<session::ScanId>(k);
    scan.file = file;
    scan.t_begin = 9.9 + static_cast<double>(k);
    scan.t_end = 10.0 + static_cast<double>(k);
    scan.initial = tinyInitialPose(k);
    s.scans.push_back(scan);
    if (k > 0) {
      session::PoseGraphEdge edge;
      edge.from = static_cast<session::ScanId>(k - 1);
      edge.to = static_cast<session::ScanId>(k);
      edge.measurement = geometry::relativePose(tinyInitialPose(k - 1), tinyInitialPose(k));
      edge.information = geometry::Matrix6d::Identity() * 100.0;
      s.edges.push_back(edge);
    }
  }
  session::saveSession(s, folder);
  return s;
}

}  // namespace mapstation::test
