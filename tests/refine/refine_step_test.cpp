// The pipeline step "refine" on a small session of synthetic room scans written as PCD files:
// it writes Refined poses closer to the truth and keeps the other sets, picks its starting poses
// (optimized -> odometry -> initial, refined only when nothing else), reports the map quality,
// honours cancel, and refuses bad options naming the key.
#include "steps/refine_step.hpp"

#include <gtest/gtest.h>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/pipeline.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "run_mapstation.hpp"
#include "synthetic_scans.hpp"
#include "test_data.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;

class CancelAfter : public Progress {
 public:
  explicit CancelAfter(int reports) : left_(reports) {}
  void report(double, const std::string&) override { --left_; }
  bool cancelled() const override { return left_ <= 0; }

 private:
  int left_;
};

struct RoomSession {
  session::Session session;
  std::vector<geometry::Pose3> truth;
  std::vector<geometry::Pose3> start;
};

RoomSession writeRoomSession(const std::string& name) {
  RoomSession r;
  const auto room = test::roomScans(5, 12000, 0.01, 17);
  r.truth = room.truth;
  r.start = test::perturbed(room.truth, 0.05, 0.5, 23);
  r.session.folder = test::freshTempDir(name);
  std::filesystem::create_directories(r.session.folder / "scans");
  for (std::size_t k = 0; k < room.scans.size(); ++k) {
    geometry::PointCloud cloud;
    cloud.points = room.scans[k];
    const std::string file = "scans/scan_" + std::to_string(k) + ".pcd";
    io::writePointCloud(r.session.folder / file, cloud);
    session::Scan scan;
    scan.id = 40 + static_cast<session::ScanId>(k);
    scan.file = file;
    scan.odometry = r.start[k];
    scan.initial = room.truth[k] * geometry::poseFromRodrigues({0.3, 0, 0}, {0, 0, 0});  // worse, never used
    r.session.scans.push_back(scan);
  }
  return r;
}

double maxError(const session::Session& s, PoseSet set, const std::vector<geometry::Pose3>& truth) {
  double worst = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, (s.scans[i].pose(set)->translation() - truth[i].translation()).norm());
  }
  return worst;
}

TEST(RefineStep, IsRegisteredAndRefusesBadOptions) {
  EXPECT_TRUE(StepRegistry::standard().isImplemented("refine"));
  auto message = [](const nlohmann::json& o) {
    try {
      makeRefineStep(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"bucket_sise", 0.3}}).find("unknown refine option 'bucket_sise'"), std::string::npos);
  EXPECT_NE(message({{"bucket_size", "big"}}).find("bucket_size must be a number"), std::string::npos);
  EXPECT_NE(message({{"bucket_size", -1.0}}).find("bucket_size"), std::string::npos);
  EXPECT_NE(message({{"max_iterations", 2.5}}).find("max_iterations must be an integer"), std::string::npos);
  EXPECT_NE(message({{"from", "best"}}).find("from must be"), std::string::npos);
  EXPECT_NE(message({{"priors", "all"}}).find("priors must be"), std::string::npos);
  EXPECT_NE(message({{"loop_closures", 1}}).find("loop_closures must be true or false"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("must be a JSON object"), std::string::npos);
  const auto step = makeRefineStep({{"bucket_size", 0.4}});
  EXPECT_EQ(step->options()["bucket_size"], 0.4);
  EXPECT_EQ(step->options()["from"], "auto");
  EXPECT_EQ(refineStepOptionsFromJson(step->options()).refine.bucket_size, 0.4);  // round trip
}

TEST(RefineStep, WritesRefinedPosesFromTheOdometryAndKeepsTheOthers) {
  RoomSession r = writeRoomSession("refine_step_run");
  const auto step = makeRefineStep({{"scan_voxel_size", 0.0}, {"threads", 2}});
  Progress quiet;
  StepResult result = step->run(r.session, quiet);
  ASSERT_TRUE(result.command);
  session::Session after = r.session;
  result.command->apply(after);
  EXPECT_LT(maxError(after, PoseSet::Refined, r.truth), 0.005) << result.summary.text;
  EXPECT_GT(maxError(after, PoseSet::Odometry, r.truth), 0.02);  // the starting poses stay as they were
  EXPECT_EQ(result.summary.figures["from"], "odometry");
  EXPECT_EQ(result.summary.figures["odometry_priors"], 4);
  EXPECT_LT(result.summary.figures["plane_thickness_after_m2"].get<double>(),
            0.7 * result.summary.figures["plane_thickness_before_m2"].get<double>());
  EXPECT_LT(result.summary.figures["mme_after"].get<double>(), result.summary.figures["mme_before"].get<double>());
  EXPECT_EQ(result.summary.figures["pose_change_per_scan"].size(), 5u);
  EXPECT_EQ(result.summary.figures["pose_change_per_scan"][0]["translation_m"], 0.0);  // the fixed scan
  EXPECT_NE(result.summary.text.find("from odometry poses"), std::string::npos);
  result.command->revert(after);
  EXPECT_FALSE(after.scans[0].refined.has_value());
}

TEST(RefineStep, ChoosesItsStartingPoses) {
  RoomSession r = writeRoomSession("refine_step_from");
  session::Session s = r.session;
  const auto quick = makeRefineStep({{"max_iterations", 1}, {"quality", false}, {"scan_voxel_size", 0.2}});
  Progress quiet;
  // Optimized poses win over odometry, but only when every scan has one.
  s.scans[0].optimized = r.truth[0];
  EXPECT_EQ(quick->run(s, quiet).summary.figures["from"], "odometry");
  for (std::size_t i = 0; i < s.scans.size(); ++i) s.scans[i].optimized = r.start[i];
  EXPECT_EQ(quick->run(s, quiet).summary.figures["from"], "optimized");
  // An older refined set is not the input while anything else is complete...
  for (auto& scan : s.scans) scan.refined = scan.optimized;
  EXPECT_EQ(quick->run(s, quiet).summary.figures["from"], "optimized");
  // ...but it is when asked for, or when it is all there is.
  const auto from_refined = makeRefineStep({{"max_iterations", 1}, {"quality", false}, {"from", "refined"}});
  EXPECT_EQ(from_refined->run(s, quiet).summary.figures["from"], "refined");
  for (auto& scan : s.scans) scan.optimized.reset(), scan.odometry.reset(), scan.initial.reset();
  EXPECT_EQ(quick->run(s, quiet).summary.figures["from"], "refined");
  EXPECT_THROW(from_refined->run(r.session, quiet), std::runtime_error);  // that session has none
  s.scans[2].refined.reset();
  try {
    quick->run(s, quiet);
    FAIL() << "a scan without any pose must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scan 42"), std::string::npos) << e.what();
  }
}

TEST(RefineStep, HonoursCancel) {
  RoomSession r = writeRoomSession("refine_step_cancel");
  CancelAfter progress(8);  // during the iterations (5 reads and the first quality report come first)
  EXPECT_THROW(makeRefineStep({{"scan_voxel_size", 0.2}})->run(r.session, progress), Cancelled);
}

TEST(RefineCli, RefinesASessionAndSavesIt) {
  RoomSession r = writeRoomSession("refine_cli");
  session::saveSession(r.session);
  const auto run = test::runMapstation({"refine", r.session.folder.string(), "--iterations", "3", "--threads", "1",
                                        "--json", (r.session.folder / "report.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("multiview NDT from odometry poses"), std::string::npos) << run.out;
  const session::Session saved = session::loadSession(r.session.folder);
  for (const auto& scan : saved.scans) EXPECT_TRUE(scan.refined.has_value());
  EXPECT_TRUE(saved.scans[0].odometry.has_value());
  const auto report = nlohmann::json::parse(test::readFileText(r.session.folder / "report.json"));
  EXPECT_EQ(report["steps"][0]["options"]["max_iterations"], 3);

  EXPECT_EQ(test::runMapstation({"refine"}).exit_code, 2);
  EXPECT_EQ(test::runMapstation({"refine", r.session.folder.string(), "--bucket", "-1"}).exit_code, 2);
  const auto missing = test::runMapstation({"refine", (r.session.folder / "nowhere").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace mapstation::pipeline
