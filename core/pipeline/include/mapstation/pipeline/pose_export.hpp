#pragma once
// Exporting one pose set of a session (initial, odometry, optimized, refined) as
//  - TUM:   one line per scan having the pose, timestamp = the scan's t_end (or its index in the
//           session when some scan has no t_end);
//  - KITTI: one line per scan in scan order (so every scan must have the pose);
//  - g2o:   VERTEX_SE3:QUAT per scan having the pose (id = scan id), FIX on the first one, and
//           the session's pose-graph edges between them as EDGE_SE3:QUAT.
// A pose set that no scan has fails with "no scan has odometry poses yet (run the odometry step)".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/pipeline/export_error.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

enum class PoseExportFormat { Tum, Kitti, G2o };
std::optional<PoseExportFormat> poseExportFormatFromName(const std::string& name);  // tum, kitti, g2o
const char* poseExportFormatName(PoseExportFormat format);

struct PoseExportReport {
  std::size_t poses = 0;               // poses written
  std::size_t scans_without_pose = 0;  // scans left out (TUM, g2o)
  std::size_t edges = 0;               // g2o edges written
  std::size_t edges_skipped = 0;       // g2o edges with an end that has no pose in the set
  bool timestamps_are_indices = false;  // TUM: some scan had no t_end
  std::vector<std::string> warnings;
  std::string summary() const;  // one line
};

// The scans having `set`, in session order, with the TUM timestamps described above.
geometry::Trajectory sessionTrajectory(const session::Session& session, session::PoseSet set,
                                       PoseExportReport* report = nullptr);

// g2o graph of the pose set. The session keeps information over the SE(3) tangent
// (x, y, z, rx, ry, rz); g2o's rotation error is the vector part of a quaternion, about half the
// rotation vector, so the rotation rows and columns are scaled to keep the same cost.
io::PoseGraphFile sessionPoseGraph(const session::Session& session, session::PoseSet set,
                                   PoseExportReport* report = nullptr);
// The information over g2o's error from the one over our tangent, and back.
geometry::Matrix6d g2oInformationFromTangent(const geometry::Matrix6d& tangent_information);
geometry::Matrix6d tangentInformationFromG2o(const geometry::Matrix6d& g2o_information);

// Writes the file (atomically, through io/trajectory_io.hpp or io/posegraph_io.hpp).
PoseExportReport exportPoses(const session::Session& session, session::PoseSet set,
                             PoseExportFormat format, const std::filesystem::path& output);

}  // namespace mapstation::pipeline
