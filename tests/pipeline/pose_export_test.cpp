// Every pose set in every format, read back through the io readers.
#include "mapstation/pipeline/pose_export.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;
using session::Session;

geometry::Pose3 poseFor(std::size_t k, int set) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.2 + 0.1 * set, 1.0).normalized();
  return geometry::makePose(Eigen::AngleAxisd(0.1 * static_cast<double>(k) + 0.05 * set, axis).toRotationMatrix(),
                            Eigen::Vector3d(1.5 * static_cast<double>(k) + set, 0.25 * set - 0.1 * k, 0.01 * k));
}

// Four scans with every pose set and a chain of edges; scan ids are not their indices.
Session fullSession() {
  Session s;
  for (std::size_t k = 0; k < 4; ++k) {
    session::Scan scan;
    scan.id = static_cast<session::ScanId>(100 + 7 * k);
    scan.file = "scan" + std::to_string(k) + ".pcd";
    scan.t_end = 1000.25 + 0.5 * static_cast<double>(k);
    for (int set = 0; set < 4; ++set) scan.pose(static_cast<PoseSet>(set)) = poseFor(k, set);
    s.scans.push_back(scan);
  }
  for (std::size_t k = 1; k < 4; ++k) {
    session::PoseGraphEdge edge;
    edge.from = s.scans[k - 1].id;
    edge.to = s.scans[k].id;
    edge.measurement = geometry::relativePose(poseFor(k - 1, 0), poseFor(k, 0));
    edge.information = geometry::Matrix6d::Identity() * (10.0 * k);
    edge.information(0, 4) = edge.information(4, 0) = 0.5;
    s.edges.push_back(edge);
  }
  return s;
}

void expectSamePose(const geometry::Pose3& a, const geometry::Pose3& b) {
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), 1e-9)) << a.matrix() << "\nvs\n" << b.matrix();
}

class EachSetAndFormat : public ::testing::TestWithParam<std::tuple<PoseSet, PoseExportFormat>> {};

TEST_P(EachSetAndFormat, RoundTripsThroughTheReaders) {
  const auto [set, format] = GetParam();
  const Session s = fullSession();
  const auto folder = test::freshTempDir("pose_export");
  const auto file = folder / (std::string(session::poseSetName(set)) + "." + poseExportFormatName(format));
  const PoseExportReport report = exportPoses(s, set, format, file);
  EXPECT_EQ(report.poses, 4u);

  switch (format) {
    case PoseExportFormat::Tum: {
      const geometry::Trajectory read = io::readTrajectory(file, io::TrajectoryFormat::Tum);
      ASSERT_EQ(read.size(), 4u);
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_DOUBLE_EQ(read[k].t, s.scans[k].t_end);
        expectSamePose(read[k].pose, *s.scans[k].pose(set));
      }
      break;
    }
    case PoseExportFormat::Kitti: {
      const geometry::Trajectory read = io::readTrajectory(file, io::TrajectoryFormat::Kitti);
      ASSERT_EQ(read.size(), 4u);
      for (std::size_t k = 0; k < 4; ++k) expectSamePose(read[k].pose, *s.scans[k].pose(set));
      break;
    }
    case PoseExportFormat::G2o: {
      const io::PoseGraphFile read = io::readPoseGraph(file);
      EXPECT_EQ(read.dimension, 3);
      ASSERT_EQ(read.vertices3.size(), 4u);
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(read.vertices3[k].id, s.scans[k].id);
        expectSamePose(read.vertices3[k].pose, *s.scans[k].pose(set));
      }
      ASSERT_EQ(read.edges3.size(), 3u);
      EXPECT_EQ(report.edges, 3u);
      for (std::size_t e = 0; e < 3; ++e) {
        EXPECT_EQ(read.edges3[e].from, s.edges[e].from);
        EXPECT_EQ(read.edges3[e].to, s.edges[e].to);
        expectSamePose(read.edges3[e].measurement, s.edges[e].measurement);
        EXPECT_TRUE(tangentInformationFromG2o(read.edges3[e].information).isApprox(s.edges[e].information, 1e-9));
      }
      EXPECT_EQ(read.fixed, std::vector<long>{100});
      break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PoseExport, EachSetAndFormat,
                         ::testing::Combine(::testing::Values(PoseSet::Initial, PoseSet::Odometry, PoseSet::Optimized,
                                                              PoseSet::Refined),
                                            ::testing::Values(PoseExportFormat::Tum, PoseExportFormat::Kitti,
                                                              PoseExportFormat::G2o)));

TEST(PoseExportTest, APoseSetNoScanHasIsAClearError) {
  Session s = fullSession();
  for (auto& scan : s.scans) {
    scan.odometry.reset();
    scan.refined.reset();
  }
  const auto file = test::freshTempDir("pose_export_missing") / "out.txt";
  for (const auto format : {PoseExportFormat::Tum, PoseExportFormat::Kitti, PoseExportFormat::G2o}) {
    try {
      exportPoses(s, PoseSet::Odometry, format, file);
      ADD_FAILURE() << "exported poses that do not exist";
    } catch (const ExportError& e) {
      EXPECT_EQ(std::string(e.what()), "no scan has odometry poses yet (run the odometry step)");
    }
  }
  try {
    exportPoses(s, PoseSet::Refined, PoseExportFormat::Tum, file);
    ADD_FAILURE();
  } catch (const ExportError& e) {
    EXPECT_EQ(std::string(e.what()), "no scan has refined poses yet (run the refine step)");
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_THROW(exportPoses(Session{}, PoseSet::Initial, PoseExportFormat::Tum, file), ExportError);
}

TEST(PoseExportTest, APartialSetExportsWhatExistsExceptInKitti) {
  Session s = fullSession();
  s.scans[2].optimized.reset();
  const auto folder = test::freshTempDir("pose_export_partial");

  const PoseExportReport tum = exportPoses(s, PoseSet::Optimized, PoseExportFormat::Tum, folder / "a.tum");
  EXPECT_EQ(tum.poses, 3u);
  EXPECT_EQ(tum.scans_without_pose, 1u);
  const auto read = io::readTrajectory(folder / "a.tum", io::TrajectoryFormat::Tum);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_DOUBLE_EQ(read[2].t, s.scans[3].t_end);

  const PoseExportReport g2o = exportPoses(s, PoseSet::Optimized, PoseExportFormat::G2o, folder / "a.g2o");
  EXPECT_EQ(g2o.poses, 3u);
  EXPECT_EQ(g2o.edges, 1u);  // only 100 -> 107 has both ends
  EXPECT_EQ(g2o.edges_skipped, 2u);
  EXPECT_EQ(io::readPoseGraph(folder / "a.g2o").edges3.size(), 1u);

  try {
    exportPoses(s, PoseSet::Optimized, PoseExportFormat::Kitti, folder / "a.kitti");
    ADD_FAILURE() << "KITTI with a gap";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("scan 114 (scan2.pcd) has no optimized pose"), std::string::npos) << e.what();
  }
}

TEST(PoseExportTest, TumFallsBackToScanIndicesWithoutEndTimes) {
  Session s = fullSession();
  s.scans[1].t_end = std::nan("");
  PoseExportReport report;
  const geometry::Trajectory t = sessionTrajectory(s, PoseSet::Initial, &report);
  ASSERT_EQ(t.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(t[k].t, static_cast<double>(k));
  EXPECT_TRUE(report.timestamps_are_indices);
  EXPECT_FALSE(report.warnings.empty());
}

TEST(PoseExportTest, G2oInformationKeepsTheCost) {
  // A small rotation error phi costs phi' L phi in our tangent; g2o sees e = q.vec() ~ phi / 2.
  geometry::Matrix6d L = geometry::Matrix6d::Identity();
  L(3, 3) = 7.0;
  L(1, 4) = L(4, 1) = 0.3;
  geometry::Vector6d xi;
  xi << 0.01, -0.02, 0.005, 1e-4, -2e-4, 3e-4;
  const geometry::Pose3 err = geometry::se3Exp(xi);
  const Eigen::Quaterniond q(err.rotation());
  geometry::Vector6d e;
  e << err.translation(), q.vec() * (q.w() < 0 ? -1.0 : 1.0);
  const double ours = xi.dot(L * xi);
  const double theirs = e.dot(g2oInformationFromTangent(L) * e);
  EXPECT_NEAR(theirs, ours, 1e-3 * ours);
  EXPECT_TRUE(tangentInformationFromG2o(g2oInformationFromTangent(L)).isApprox(L, 1e-12));
}

TEST(PoseExportTest, FormatNames) {
  for (const auto f : {PoseExportFormat::Tum, PoseExportFormat::Kitti, PoseExportFormat::G2o}) {
    EXPECT_EQ(poseExportFormatFromName(poseExportFormatName(f)), f);
  }
  EXPECT_FALSE(poseExportFormatFromName("TUM2").has_value());
}

}  // namespace
}  // namespace mapstation::pipeline
