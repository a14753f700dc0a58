// Runs the real `mapstation eval` executable: exit codes, one-line errors, the JSON report.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_mapstation.hpp"
#include "synthetic_trajectories.hpp"
#include "test_data.hpp"

using namespace mapstation;

namespace {

using mapstation::test::CliRun;
using mapstation::test::readFileText;
using mapstation::test::runMapstation;

std::size_t lineCount(const std::string& s) {
  std::size_t n = 0;
  for (const char c : s) n += c == '\n';
  return n;
}

void writeTum(const std::filesystem::path& file, const geometry::Trajectory& t) {
  std::ofstream out(file);
  out.precision(17);
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const auto& p : t) {
    const Eigen::Quaterniond q(p.pose.linear());
    const Eigen::Vector3d x = p.pose.translation();
    out << p.t << ' ' << x.x() << ' ' << x.y() << ' ' << x.z() << ' ' << q.x() << ' ' << q.y() << ' '
        << q.z() << ' ' << q.w() << '\n';
  }
}

}  // namespace

TEST(EvalCli, BadUsageExitsTwoWithUsage) {
  // Each run starts the whole executable (~0.7 s of library loading here), so few cases: a
  // missing flag, a bad value and an inconsistent pair of values. The rest is parsed alike.
  const std::vector<std::vector<std::string>> cases = {
      {"eval", "--gt", "a.txt"},
      {"eval", "--gt", "a", "--est", "b", "--align", "affine"},
      {"eval", "--gt", "a", "--est", "b", "--delta", "2.5", "--delta-unit", "frames"}};
  for (const auto& args : cases) {
    std::string shown;
    for (const auto& a : args) shown += " " + a;
    const CliRun r = runMapstation(args);
    EXPECT_EQ(r.exit_code, 2) << shown;
    EXPECT_NE(r.err.find("usage: mapstation eval"), std::string::npos) << shown << "\n" << r.err;
  }
}

TEST(EvalCli, InputErrorsExitOneWithOneLine) {
  const auto missing = runMapstation({"eval", "--gt", "/nonexistent/gt.txt", "--est", "/nonexistent/est.txt"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(lineCount(missing.err), 1u) << missing.err;
  EXPECT_NE(missing.err.find("/nonexistent/gt.txt"), std::string::npos) << missing.err;

  const auto dir = test::freshTempDir("eval_cli_inputs");
  writeTum(dir / "gt.tum", evaluation::test::windingTrajectory(50));
  for (const char* crafted : {"wrong_column_count.tum", "nan_position.tum"}) {
    const auto bad = test::testDataFile(std::string("evaluation/") + crafted);
    const CliRun r = runMapstation({"eval", "--gt", (dir / "gt.tum").string(), "--est", bad.string()});
    EXPECT_EQ(r.exit_code, 1) << crafted << "\n" << r.out << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(crafted), std::string::npos) << r.err;
  }

  // KITTI files of different lengths cannot be paired by index.
  std::ofstream(dir / "a.kitti") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n";
  std::ofstream(dir / "b.kitti") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n";
  const CliRun counts =
      runMapstation({"eval", "--gt", (dir / "a.kitti").string(), "--est", (dir / "b.kitti").string()});
  EXPECT_EQ(counts.exit_code, 1);
  EXPECT_EQ(lineCount(counts.err), 1u) << counts.err;
  EXPECT_NE(counts.err.find("equal pose counts"), std::string::npos) << counts.err;
}

TEST(EvalCli, TumPairByTimestampWritesJson) {
  const auto dir = test::freshTempDir("eval_cli_tum");
  const auto gt = evaluation::test::windingTrajectory(80);  // ~90 m: RPE yes, KITTI segments no
  auto est = evaluation::test::transformed(gt, evaluation::test::someRigidTransform(), 1.0);
  for (auto& p : est) p.t += 0.002;
  writeTum(dir / "gt.tum", gt);
  writeTum(dir / "est.tum", est);
  const auto json_file = dir / "report.json";
  const CliRun r = runMapstation({"eval", "--gt", (dir / "gt.tum").string(), "--est", (dir / "est.tum").string(),
                                  "--delta", "5", "--json", json_file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ATE translation (m)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("by timestamp"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(readFileText(json_file));
  EXPECT_EQ(j.at("associated_pairs").get<int>(), 80);
  EXPECT_LT(j.at("ate_rmse_m").get<double>(), 1e-6);
  EXPECT_EQ(j.at("rpe").at("delta").get<double>(), 5.0);
  EXPECT_LT(j.at("rpe").at("trans_rmse_m").get<double>(), 1e-6);
  EXPECT_FALSE(j.contains("kitti"));
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json.tmp"));

  // Stamps 0.02 s apart exceed the 0.01 s default (see the association tests) but not --max-dt 0.03.
  for (auto& p : est) p.t += 0.018;
  writeTum(dir / "late.tum", est);
  const CliRun late = runMapstation(
      {"eval", "--gt", (dir / "gt.tum").string(), "--est", (dir / "late.tum").string(), "--max-dt", "0.03"});
  EXPECT_EQ(late.exit_code, 0) << late.err;
  EXPECT_NE(late.out.find("max |dt| 0.02"), std::string::npos) << late.out;
}

TEST(EvalCli, Kitti00MatchesTheReferenceNumbers) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/evo_kitti00");
  const auto json_file = test::freshTempDir("eval_cli_kitti") / "orb.json";
  const CliRun r = runMapstation({"eval", "--gt", (dir / "KITTI_00_gt.txt").string(), "--est",
                                  (dir / "KITTI_00_ORB.txt").string(), "--format", "kitti", "--align", "se3",
                                  "--delta", "10", "--delta-unit", "m", "--json", json_file.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("by index"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(readFileText(json_file));
  EXPECT_NEAR(j.at("ate_rmse_m").get<double>(), 1.3034, 1.3034e-3);
  EXPECT_NEAR(j.at("rpe").at("trans_rmse_m").get<double>(), 0.21814, 0.21814e-3);
  EXPECT_NEAR(j.at("kitti").at("t_rel_pct").get<double>(), 0.6997, 0.6997e-3);
  EXPECT_NEAR(j.at("kitti").at("r_rel_deg_per_100m").get<double>(), 0.2533, 0.2533e-3);
}
