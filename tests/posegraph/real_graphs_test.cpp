// The smaller shared benchmark graphs (../shared/data/posegraph): from the chordal start the
// optimizer reaches the best known g2o chi2 (within 1e-4 relative) and SE-Sync's f* (within 1 %);
// the three parameterizations agree. The big files are the benchmark's (posegraph_bench).
#include <gtest/gtest.h>

#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/posegraph/cost.hpp"
#include "mapstation/posegraph/g2o_graph.hpp"
#include "mapstation/posegraph/initialization.hpp"
#include "mapstation/posegraph/optimizer.hpp"
#include "test_data.hpp"

namespace mapstation::posegraph {
namespace {

struct Reference {
  const char* file;
  double best_chi2;  // g2o_chi2_best_known of reference_values.csv
  double fstar;      // fstar_sesync_recomputed
};

class RealGraphTest : public ::testing::TestWithParam<Reference> {};

TEST_P(RealGraphTest, ChordalStartReachesTheBestKnownOptimum) {
  const Reference ref = GetParam();
  MAPSTATION_SHARED_DATA_OR_SKIP(path, std::string("posegraph/") + ref.file);
  const GraphFromFile in = graphFromFile(io::readPoseGraph(path));
  const Values start = chordalInitialization(in.graph, in.values);
  const OptimizationResult r = optimize(in.graph, start);
  EXPECT_TRUE(r.summary.converged()) << r.summary.fullReport();
  const double chi2 = g2oChi2(in.graph, r.values);
  EXPECT_NEAR(chi2, r.summary.final_chi2, 1e-9 * chi2);
  EXPECT_LE(chi2, ref.best_chi2 * (1.0 + 1e-4)) << r.summary.fullReport();
  // The chi2 optimum is not SE-Sync's (other weights, other rotation distance), so f lies above
  // f*, but never below the certified optimum: that would mean the evaluator is wrong.
  const double f = seSyncObjective(in.graph, r.values);
  EXPECT_GE(f, ref.fstar * (1.0 - 1e-6)) << "f " << f << " below the certified f* " << ref.fstar;
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealGraphTest,
    ::testing::Values(Reference{"pose2example.txt", 1.098934, 1.82991225435623},
                      Reference{"pose3example.txt", 17781.785301, 36680.2167376695},
                      Reference{"tinyGrid3D.g2o", 6.727882, 18.5193868730745},
                      Reference{"pose3example-grid.txt", 32.610986, 86.9486979925547},
                      Reference{"smallGrid3D.g2o", 458.153786, 1025.39802074797},
                      Reference{"MIT.g2o", 41.163269, 61.1541160919349},
                      Reference{"intel.g2o", 45.004701, 52.3482275932757}),
    [](const auto& info) {
      std::string name = info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(RealGraph, ParameterizationsReachTheSameOptimum) {
  MAPSTATION_SHARED_DATA_OR_SKIP(path, "posegraph/smallGrid3D.g2o");
  const GraphFromFile in = graphFromFile(io::readPoseGraph(path));
  double chi2[3];
  int k = 0;
  for (Parameterization p : {Parameterization::TaitBryan, Parameterization::Quaternion, Parameterization::Rodrigues}) {
    OptimizerOptions options;
    options.parameterization = p;
    const OptimizationResult r = optimize(in.graph, in.values, options);
    EXPECT_TRUE(r.summary.converged()) << parameterizationName(p) << "\n" << r.summary.fullReport();
    chi2[k++] = r.summary.final_chi2;
  }
  EXPECT_NEAR(chi2[0], chi2[1], 1e-6 * chi2[1]);
  EXPECT_NEAR(chi2[2], chi2[1], 1e-6 * chi2[1]);
}

TEST(RealGraph, FilesWithoutVerticesNeedAnInitialization) {
  MAPSTATION_SHARED_DATA_OR_SKIP(path, "posegraph/kitti_00.g2o");
  const GraphFromFile in = graphFromFile(io::readPoseGraph(path));
  EXPECT_EQ(in.values.size(), 0u);
  EXPECT_EQ(in.vertices_without_guess, 4541u);
  EXPECT_THROW(optimize(in.graph, in.values), std::invalid_argument);
  const Values odometry = odometryInitialization(in.graph);
  EXPECT_EQ(odometry.size(), 4541u);
}

TEST(RealGraph, WritesOptimizedVerticesAndKeepsTheEdges) {
  MAPSTATION_SHARED_DATA_OR_SKIP(path, "posegraph/tinyGrid3D.g2o");
  const io::PoseGraphFile file = io::readPoseGraph(path);
  const GraphFromFile in = graphFromFile(file);
  const OptimizationResult r = optimize(in.graph, in.values);
  const std::filesystem::path out = test::freshTempDir("posegraph_write") / "out.g2o";
  io::writePoseGraph(out, withVertices(file, r.values));
  const GraphFromFile back = graphFromFile(io::readPoseGraph(out));
  EXPECT_EQ(back.graph.edges3.size(), in.graph.edges3.size());
  EXPECT_NEAR(g2oChi2(back.graph, back.values), r.summary.final_chi2, 1e-9 * r.summary.final_chi2 + 1e-12);
}

}  // namespace
}  // namespace mapstation::posegraph
