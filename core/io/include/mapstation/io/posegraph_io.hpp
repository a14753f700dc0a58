#pragma once
// Pose-graph files: g2o (VERTEX_SE2/EDGE_SE2, VERTEX_SE3:QUAT/EDGE_SE3:QUAT, FIX) and TORO
// (VERTEX2/EDGE2, EQUIV ignored with a count). Information matrices are kept in g2o order:
// 2D (x, y, theta); 3D (x, y, z, then the rotation part of g2o's quaternion error).
//  - g2o EDGE_SE2 info: upper triangle I11 I12 I13 I22 I23 I33; EDGE_SE3:QUAT: x y z qx qy qz qw,
//    then the 21 entries of the 6x6 upper triangle, row by row.
//  - TORO EDGE2 info order differs: I11 I12 I22 I33 I13 I23 (inf_ff inf_fs inf_ss inf_rr inf_fr
//    inf_sr in TORO's documentation).
// For every edge the measurement is the pose of `to` (second id) in the frame of `from` (first
// id), as g2o and GTSAM read both formats. Quaternions are normalized (a norm of ~0 is an error)
// and 2D angles wrapped into (-pi, pi].
#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "mapstation/geometry/se2.hpp"
#include "mapstation/geometry/se3.hpp"

namespace mapstation::io {

struct Vertex2 { long id = 0; geometry::Pose2 pose; };
struct Edge2 { long from = 0, to = 0; geometry::Pose2 measurement; Eigen::Matrix3d information = Eigen::Matrix3d::Identity(); };
struct Vertex3 { long id = 0; geometry::Pose3 pose = geometry::Pose3::Identity(); };
struct Edge3 { long from = 0, to = 0; geometry::Pose3 measurement = geometry::Pose3::Identity(); geometry::Matrix6d information = geometry::Matrix6d::Identity(); };

enum class PoseGraphFormat { G2o, Toro };

struct PoseGraphFile {
  int dimension = 0;  // 2 or 3; 0 for an empty file
  // How the file was written: TORO when any VERTEX2/EDGE2/EQUIV record appears.
  PoseGraphFormat format = PoseGraphFormat::G2o;
  std::vector<Vertex2> vertices2;
  std::vector<Edge2> edges2;
  std::vector<Vertex3> vertices3;
  std::vector<Edge3> edges3;
  std::vector<long> fixed;       // FIX lines
  std::size_t ignored_lines = 0;  // e.g. TORO EQUIV lines, counted and reported by `info`

  // Distinct ids over vertices and edge ends (files may carry edges only).
  std::size_t poseCount() const;
  std::size_t edgeCount() const { return dimension == 2 ? edges2.size() : edges3.size(); }
};

// Format from the keywords (VERTEX2/EDGE2 -> TORO). Mixing 2D and 3D records is an error;
// unknown keywords, a wrong field count, NaN/Inf, and a vertex id defined twice are errors
// naming the line. Blank lines and '#' comments are skipped.
PoseGraphFile readPoseGraph(const std::filesystem::path& file);
// Full precision (17 significant digits), information written from its symmetric part, through a
// temporary file and a rename. TORO is 2D only and has no FIX record: both are refused.
void writePoseGraph(const std::filesystem::path& file, const PoseGraphFile& graph,
                    PoseGraphFormat format = PoseGraphFormat::G2o);

}  // namespace mapstation::io
