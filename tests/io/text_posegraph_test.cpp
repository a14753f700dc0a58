// Pose-graph files: g2o 2D/3D and TORO 2D.
#include <gtest/gtest.h>

#include <random>

#include "mapstation/io/posegraph_io.hpp"
#include "test_data.hpp"
#include "text_io_test_helpers.hpp"

namespace mapstation {
namespace {

Eigen::Matrix3d randomInformation3(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix3d A = Eigen::Matrix3d::NullaryExpr([&] { return unit(rng); });
  const Eigen::Matrix3d I = A * A.transpose() * 100.0 + Eigen::Matrix3d::Identity();
  return 0.5 * (I + I.transpose());  // exactly symmetric, as an information matrix must be
}

geometry::Matrix6d randomInformation6(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  geometry::Matrix6d A = geometry::Matrix6d::NullaryExpr([&] { return unit(rng); });
  const geometry::Matrix6d I = A * A.transpose() * 100.0 + geometry::Matrix6d::Identity();
  return 0.5 * (I + I.transpose());
}

io::PoseGraphFile randomGraph2(std::size_t n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  io::PoseGraphFile graph;
  graph.dimension = 2;
  for (std::size_t i = 0; i < n; ++i) {
    graph.vertices2.push_back({static_cast<long>(i), geometry::Pose2(50 * unit(rng), 50 * unit(rng), 3.1 * unit(rng))});
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    graph.edges2.push_back({static_cast<long>(i), static_cast<long>((i * 7 + 1) % n),
                            geometry::Pose2(unit(rng), unit(rng), 3.1 * unit(rng)), randomInformation3(rng)});
  }
  return graph;
}

io::PoseGraphFile randomGraph3(std::size_t n) {
  std::mt19937 rng(6);
  io::PoseGraphFile graph;
  graph.dimension = 3;
  for (std::size_t i = 0; i < n; ++i) graph.vertices3.push_back({static_cast<long>(i), test::randomPose(rng)});
  for (std::size_t i = 0; i + 1 < n; ++i) {
    graph.edges3.push_back({static_cast<long>(i), static_cast<long>(i + 1), test::randomPose(rng, 2.0), randomInformation6(rng)});
  }
  graph.fixed = {0, 3};
  return graph;
}

void expectSame2(const io::PoseGraphFile& a, const io::PoseGraphFile& b) {
  ASSERT_EQ(a.vertices2.size(), b.vertices2.size());
  ASSERT_EQ(a.edges2.size(), b.edges2.size());
  for (std::size_t i = 0; i < a.vertices2.size(); ++i) {
    EXPECT_EQ(a.vertices2[i].id, b.vertices2[i].id);
    EXPECT_EQ(a.vertices2[i].pose.x, b.vertices2[i].pose.x);
    EXPECT_EQ(a.vertices2[i].pose.y, b.vertices2[i].pose.y);
    EXPECT_EQ(a.vertices2[i].pose.theta, b.vertices2[i].pose.theta);
  }
  for (std::size_t i = 0; i < a.edges2.size(); ++i) {
    EXPECT_EQ(a.edges2[i].from, b.edges2[i].from);
    EXPECT_EQ(a.edges2[i].to, b.edges2[i].to);
    EXPECT_EQ(a.edges2[i].measurement.theta, b.edges2[i].measurement.theta);
    EXPECT_EQ(a.edges2[i].information, b.edges2[i].information) << i;
  }
}

TEST(TextPoseGraph, G2o2dAndToroRoundTripsAreBitExact) {
  const auto dir = test::freshTempDir("posegraph_roundtrip2");
  const auto graph = randomGraph2(60);
  io::writePoseGraph(dir / "graph.g2o", graph, io::PoseGraphFormat::G2o);
  const auto g2o = io::readPoseGraph(dir / "graph.g2o");
  EXPECT_EQ(g2o.format, io::PoseGraphFormat::G2o);
  EXPECT_EQ(g2o.dimension, 2);
  expectSame2(graph, g2o);

  io::writePoseGraph(dir / "graph.graph", graph, io::PoseGraphFormat::Toro);
  const auto toro = io::readPoseGraph(dir / "graph.graph");
  EXPECT_EQ(toro.format, io::PoseGraphFormat::Toro);
  expectSame2(graph, toro);
}

TEST(TextPoseGraph, G2o3dRoundTripKeepsFullPrecisionAndFix) {
  const auto dir = test::freshTempDir("posegraph_roundtrip3");
  const auto graph = randomGraph3(40);
  io::writePoseGraph(dir / "graph3.g2o", graph);
  const auto back = io::readPoseGraph(dir / "graph3.g2o");
  EXPECT_EQ(back.dimension, 3);
  EXPECT_EQ(back.fixed, graph.fixed);
  ASSERT_EQ(back.vertices3.size(), graph.vertices3.size());
  ASSERT_EQ(back.edges3.size(), graph.edges3.size());
  for (std::size_t i = 0; i < graph.vertices3.size(); ++i) {
    EXPECT_EQ(back.vertices3[i].pose.translation(), graph.vertices3[i].pose.translation());
    EXPECT_LT(test::maxDifference(back.vertices3[i].pose, graph.vertices3[i].pose), 1e-14) << i;
  }
  for (std::size_t i = 0; i < graph.edges3.size(); ++i) {
    EXPECT_LT(test::maxDifference(back.edges3[i].measurement, graph.edges3[i].measurement), 1e-14) << i;
    EXPECT_EQ(back.edges3[i].information, graph.edges3[i].information) << i;
  }
  EXPECT_EQ(back.poseCount(), 40u);
  EXPECT_EQ(back.edgeCount(), 39u);
}

TEST(TextPoseGraph, WriterSymmetrizesTheInformation) {
  const auto dir = test::freshTempDir("posegraph_symmetric");
  io::PoseGraphFile graph;
  graph.dimension = 2;
  Eigen::Matrix3d info;
  info << 10, 1, 2, 3, 20, 4, 6, 8, 30;  // lower triangle differs from the upper one
  graph.edges2.push_back({0, 1, geometry::Pose2(1, 0, 0), info});
  io::writePoseGraph(dir / "g.g2o", graph);
  const auto back = io::readPoseGraph(dir / "g.g2o");
  ASSERT_EQ(back.edges2.size(), 1u);
  const Eigen::Matrix3d expected = 0.5 * (info + info.transpose());
  EXPECT_EQ(back.edges2[0].information, expected);
  EXPECT_EQ(back.poseCount(), 2u);  // edges only: the ids come from the edge ends
}

TEST(TextPoseGraph, ToroInformationOrderAndEquiv) {
  const auto file = test::testDataFile("text/toro_info_order.graph");
  const auto graph = io::readPoseGraph(file);
  EXPECT_EQ(graph.format, io::PoseGraphFormat::Toro);
  EXPECT_EQ(graph.ignored_lines, 1u);
  ASSERT_EQ(graph.edges2.size(), 1u);
  // EDGE2 ... I11 I12 I22 I33 I13 I23 = 11 12 22 33 13 23
  Eigen::Matrix3d expected;
  expected << 11, 12, 13, 12, 22, 23, 13, 23, 33;
  EXPECT_EQ(graph.edges2[0].information, expected);
}

TEST(TextPoseGraph, G2oWithFixCommentsAndBlankLines) {
  const auto file = test::testDataFile("text/g2o_fix_and_comments.g2o");
  const auto graph = io::readPoseGraph(file);
  EXPECT_EQ(graph.fixed, std::vector<long>{0});
  EXPECT_EQ(graph.poseCount(), 3u);  // vertices 0, 1 and edge end 2
  EXPECT_EQ(graph.edgeCount(), 2u);
  Eigen::Matrix3d expected;
  expected << 11, 12, 13, 12, 22, 23, 13, 23, 33;  // g2o: I11 I12 I13 I22 I23 I33
  EXPECT_EQ(graph.edges2[0].information, expected);
  EXPECT_DOUBLE_EQ(graph.vertices2[1].pose.theta, M_PI / 2);
}

TEST(TextPoseGraph, WriterRefusals) {
  const auto dir = test::freshTempDir("posegraph_refuse");
  auto graph3 = randomGraph3(3);
  test::expectIoError([&] { io::writePoseGraph(dir / "g.graph", graph3, io::PoseGraphFormat::Toro); }, dir / "g.graph",
                      "", "TORO output supports 2D graphs only");
  auto graph2 = randomGraph2(3);
  graph2.fixed = {0};
  test::expectIoError([&] { io::writePoseGraph(dir / "g.graph", graph2, io::PoseGraphFormat::Toro); }, dir / "g.graph",
                      "", "TORO has no FIX record");
  graph2.fixed.clear();
  graph2.edges2[1].information(2, 2) = std::nan("");
  test::expectIoError([&] { io::writePoseGraph(dir / "g.g2o", graph2); }, dir / "g.g2o", "", "has a non-finite value");
  EXPECT_FALSE(std::filesystem::exists(dir / "g.g2o"));
}

TEST(TextPoseGraphBadInput, EdgeSe3With20InformationNumbers) {
  const auto file = test::testDataFile("text/edge_se3_20_info.g2o");
  test::expectIoErrorAtLine([&] { io::readPoseGraph(file); }, file, 3, "EDGE_SE3:QUAT needs 30 values after the keyword");
}

TEST(TextPoseGraphBadInput, UnknownKeyword) {
  const auto file = test::testDataFile("text/unknown_keyword.g2o");
  test::expectIoErrorAtLine([&] { io::readPoseGraph(file); }, file, 4, "unknown keyword 'VERTEX_XY'");
}

TEST(TextPoseGraphBadInput, Mixed2dAnd3d) {
  const auto file = test::testDataFile("text/mixed_2d_3d.g2o");
  test::expectIoErrorAtLine([&] { io::readPoseGraph(file); }, file, 3,
                            "VERTEX_SE3:QUAT is a 3D record, but line 1 made this a 2D graph");
}

TEST(TextPoseGraphBadInput, NanEdgeZeroQuaternionDuplicateVertex) {
  const auto nan_file = test::testDataFile("text/g2o_nan_edge.g2o");
  test::expectIoErrorAtLine([&] { io::readPoseGraph(nan_file); }, nan_file, 2, "non-finite value for dy");
  const auto quat_file = test::testDataFile("text/g2o_zero_quaternion.g2o");
  test::expectIoErrorAtLine([&] { io::readPoseGraph(quat_file); }, quat_file, 2, "quaternion has norm ~0");
  const auto dup_file = test::testDataFile("text/g2o_duplicate_vertex.g2o");
  test::expectIoErrorAtLine([&] { io::readPoseGraph(dup_file); }, dup_file, 3, "vertex id 1 is defined twice (first at line 2)");
}

TEST(TextPoseGraphBadInput, NonExistentFile) {
  const auto file = test::testDataFile("text/no_such_graph.g2o");
  test::expectIoError([&] { io::readPoseGraph(file); }, file, "", "file does not exist");
}

struct RealGraph {
  const char* file;
  int dimension;
  std::size_t poses;
  std::size_t edges;
};

// Pose and edge counts as listed in shared/data/posegraph/README.md.
const RealGraph kRealGraphs[] = {
    {"pose2example.txt", 2, 11, 12},       {"MIT.g2o", 2, 808, 827},
    {"intel.g2o", 2, 1728, 2512},          {"manhattan.g2o", 2, 3500, 5453},
    {"input_M3500_g2o.g2o", 2, 3500, 5453}, {"kitti_00.g2o", 2, 4541, 4677},
    {"kitti_02.g2o", 2, 4661, 4703},       {"city10000.g2o", 2, 10000, 20687},
    {"ais2klinik.g2o", 2, 15115, 16727},   {"pose3example.txt", 3, 5, 6},
    {"tinyGrid3D.g2o", 3, 9, 11},          {"pose3example-grid.txt", 3, 27, 44},
    {"smallGrid3D.g2o", 3, 125, 297},      {"parking-garage.g2o", 3, 1661, 6275},
    {"sphere_bignoise_vertex3.g2o", 3, 2200, 8647}, {"sphere2500.g2o", 3, 2500, 4949},
    {"w100.graph", 2, 100, 300},
};

TEST(TextPoseGraphRealData, EveryFileMatchesItsReadmeCounts) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "posegraph");
  std::size_t checked = 0;
  for (const auto& g : kRealGraphs) {
    SCOPED_TRACE(g.file);
    const auto graph = io::readPoseGraph(folder / g.file);
    EXPECT_EQ(graph.dimension, g.dimension);
    EXPECT_EQ(graph.poseCount(), g.poses);
    EXPECT_EQ(graph.edgeCount(), g.edges);
    for (const auto& e : graph.edges2) EXPECT_TRUE(e.information.isApprox(e.information.transpose()));
    for (const auto& v : graph.vertices3) EXPECT_TRUE(geometry::isValidPose(v.pose, 1e-12));
    ++checked;
  }
  // Every g2o/TORO file of the folder is in the table above.
  std::size_t in_folder = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const auto ext = entry.path().extension();
    if (ext == ".g2o" || ext == ".graph" || (ext == ".txt" && entry.path().filename().string().rfind("pose", 0) == 0)) {
      ++in_folder;
    }
  }
  EXPECT_EQ(checked, in_folder);
}

TEST(TextPoseGraphRealData, InformationAndToroDetails) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "posegraph");
  const auto w100 = io::readPoseGraph(folder / "w100.graph");
  EXPECT_EQ(w100.format, io::PoseGraphFormat::Toro);
  EXPECT_EQ(w100.ignored_lines, 40u);  // README: 40 EQUIV lines
  // "EDGE2 1 0 ... 1 0 1 1 0 0" is the identity in TORO's order (in g2o's it would have I33 = 0).
  EXPECT_EQ(w100.edges2.front().information, Eigen::Matrix3d::Identity());
  EXPECT_EQ(w100.edges2.front().from, 1);
  EXPECT_EQ(w100.edges2.front().to, 0);

  // manhattan's anisotropic information: "44.635358 -7.962220 0.000000 376.516380 0.000000 9745.791650"
  const auto manhattan = io::readPoseGraph(folder / "manhattan.g2o");
  EXPECT_EQ(manhattan.format, io::PoseGraphFormat::G2o);
  EXPECT_TRUE(manhattan.vertices2.empty());
  const Eigen::Matrix3d& I = manhattan.edges2.front().information;
  EXPECT_DOUBLE_EQ(I(0, 0), 44.635358);
  EXPECT_DOUBLE_EQ(I(1, 0), -7.962220);
  EXPECT_DOUBLE_EQ(I(1, 1), 376.516380);
  EXPECT_DOUBLE_EQ(I(2, 2), 9745.791650);

  const auto pose3 = io::readPoseGraph(folder / "pose3example.txt");
  EXPECT_EQ(pose3.edges3.front().information, geometry::Matrix6d::Identity() * 10000.0);
  EXPECT_NEAR(pose3.vertices3[1].pose.translation().x(), 1.001367, 1e-12);
}

}  // namespace
}  // namespace mapstation
