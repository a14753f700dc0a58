#include "mapstation/pipeline/pose_export.hpp"

#include <cmath>
#include <unordered_set>

#include "mapstation/io/trajectory_io.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;
using session::Scan;
using session::Session;

// Which step (or action) produces a pose set, for the hint in the error.
const char* howToGet(PoseSet set) {
  switch (set) {
    case PoseSet::Initial: return "import the session with initial poses";
    case PoseSet::Odometry: return "run the odometry step";
    case PoseSet::Optimized: return "run the posegraph step";
    case PoseSet::Refined: return "run the refine step";
  }
  return "";
}

std::string scanLabel(const Scan& scan) { return "scan " + std::to_string(scan.id) + " (" + scan.file + ")"; }

// Indices (into session.scans) of the scans having the pose set; fails when there is none.
std::vector<std::size_t> scansWithPose(const Session& session, PoseSet set) {
  if (session.scans.empty()) throw ExportError("the session has no scans");
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < session.scans.size(); ++i) {
    if (session.scans[i].pose(set)) indices.push_back(i);
  }
  if (indices.empty()) {
    throw ExportError(std::string("no scan has ") + session::poseSetName(set) + " poses yet (" + howToGet(set) + ")");
  }
  return indices;
}

}  // namespace

std::optional<PoseExportFormat> poseExportFormatFromName(const std::string& name) {
  if (name == "tum") return PoseExportFormat::Tum;
  if (name == "kitti") return PoseExportFormat::Kitti;
  if (name == "g2o") return PoseExportFormat::G2o;
  return std::nullopt;
}

const char* poseExportFormatName(PoseExportFormat format) {
  switch (format) {
    case PoseExportFormat::Tum: return "tum";
    case PoseExportFormat::Kitti: return "kitti";
    case PoseExportFormat::G2o: return "g2o";
  }
  return "unknown";
}

std::string PoseExportReport::summary() const {
  std::string text = std::to_string(poses) + " poses";
  if (edges > 0 || edges_skipped > 0) text += ", " + std::to_string(edges) + " edges";
  if (scans_without_pose > 0) text += "; " + std::to_string(scans_without_pose) + " scans without this pose left out";
  if (edges_skipped > 0) text += "; " + std::to_string(edges_skipped) + " edges to them left out";
  if (timestamps_are_indices) text += "; timestamps are scan indices";
  return text;
}

geometry::Trajectory sessionTrajectory(const Session& session, PoseSet set, PoseExportReport* report) {
  const std::vector<std::size_t> indices = scansWithPose(session, set);
  // Mixing real times with indices would make a meaningless timeline: one missing t_end turns
  // every timestamp into the scan's index.
  bool all_timed = true;
  for (const std::size_t i : indices) all_timed = all_timed && std::isfinite(session.scans[i].t_end);

  geometry::Trajectory trajectory;
  trajectory.reserve(indices.size());
  for (const std::size_t i : indices) {
    const Scan& scan = session.scans[i];
    trajectory.push_back({all_timed ? scan.t_end : static_cast<double>(i), *scan.pose(set)});
  }
  if (report) {
    report->poses = trajectory.size();
    report->scans_without_pose = session.scans.size() - indices.size();
    report->timestamps_are_indices = !all_timed;
    if (!all_timed) report->warnings.push_back("some scans have no t_end; timestamps are scan indices");
  }
  return trajectory;
}

geometry::Matrix6d g2oInformationFromTangent(const geometry::Matrix6d& tangent_information) {
  // g2o's rotation error is q.vec() of the error quaternion, about phi / 2 for a rotation vector
  // phi. With phi = D e (D = diag(1, 1, 1, 2, 2, 2)) the cost phi' L phi is e' (D L D) e.
  geometry::Vector6d d;
  d << 1, 1, 1, 2, 2, 2;
  return d.asDiagonal() * tangent_information * d.asDiagonal();
}

geometry::Matrix6d tangentInformationFromG2o(const geometry::Matrix6d& g2o_information) {
  geometry::Vector6d d;
  d << 1, 1, 1, 0.5, 0.5, 0.5;
  return d.asDiagonal() * g2o_information * d.asDiagonal();
}

io::PoseGraphFile sessionPoseGraph(const Session& session, PoseSet set, PoseExportReport* report) {
  const std::vector<std::size_t> indices = scansWithPose(session, set);
  io::PoseGraphFile graph;
  graph.dimension = 3;
  std::unordered_set<session::ScanId> exported;
  for (const std::size_t i : indices) {
    const Scan& scan = session.scans[i];
    graph.vertices3.push_back({static_cast<long>(scan.id), *scan.pose(set)});
    exported.insert(scan.id);
  }
  // A pose graph is only defined up to a rigid motion; fixing the first vertex (as g2o's own
  // tools expect) pins that freedom the way the poses were exported.
  graph.fixed.push_back(static_cast<long>(session.scans[indices.front()].id));

  std::size_t skipped = 0;
  for (const auto& edge : session.edges) {
    if (!exported.count(edge.from) || !exported.count(edge.to)) {
      ++skipped;
      continue;
    }
    graph.edges3.push_back({static_cast<long>(edge.from), static_cast<long>(edge.to), edge.measurement,
                            g2oInformationFromTangent(edge.information)});
  }
  if (report) {
    report->poses = graph.vertices3.size();
    report->scans_without_pose = session.scans.size() - indices.size();
    report->edges = graph.edges3.size();
    report->edges_skipped = skipped;
    if (skipped > 0) {
      report->warnings.push_back(std::to_string(skipped) + " edges touch scans without " + session::poseSetName(set) +
                                 " poses and were left out");
    }
  }
  return graph;
}

PoseExportReport exportPoses(const Session& session, PoseSet set, PoseExportFormat format,
                             const std::filesystem::path& output) {
  PoseExportReport report;
  switch (format) {
    case PoseExportFormat::Tum:
      io::writeTrajectory(output, sessionTrajectory(session, set, &report), io::TrajectoryFormat::Tum);
      break;
    case PoseExportFormat::Kitti: {
      // KITTI lines carry no id or time: line k is scan k, so a gap would shift every later pose.
      const std::vector<std::size_t> indices = scansWithPose(session, set);
      if (indices.size() != session.scans.size()) {
        for (const Scan& scan : session.scans) {
          if (!scan.pose(set)) {
            throw ExportError("KITTI needs a pose for every scan (one line per scan), but " + scanLabel(scan) +
                              " has no " + session::poseSetName(set) + " pose (" + std::to_string(indices.size()) + " of " +
                              std::to_string(session.scans.size()) +
                              " scans have one); export --format tum or g2o instead");
          }
        }
      }
      geometry::Trajectory trajectory;
      for (std::size_t i = 0; i < session.scans.size(); ++i) {
        trajectory.push_back({static_cast<double>(i), *session.scans[i].pose(set)});
      }
      io::writeTrajectory(output, trajectory, io::TrajectoryFormat::Kitti);
      report.poses = trajectory.size();
      break;
    }
    case PoseExportFormat::G2o:
      io::writePoseGraph(output, sessionPoseGraph(session, set, &report), io::PoseGraphFormat::G2o);
      break;
  }
  return report;
}

}  // namespace mapstation::pipeline
