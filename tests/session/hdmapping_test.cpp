// Importing the crafted HDMapping session of tests/data/hdmapping (see its README), and the
// .mjs problems that must fail with the file and the JSON path.
#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/session/hdmapping.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

fs::path craftedMjs() { return mapstation::test::testDataFile("hdmapping/session.mjs"); }

nlohmann::json craftedJson() {
  std::ifstream in(craftedMjs());
  return nlohmann::json::parse(in);
}

// A copy of the crafted session (with its pose files) whose .mjs is replaced by `mjs`.
fs::path variant(const std::string& name, const nlohmann::json& mjs) {
  const auto dir = mapstation::test::freshTempDir("hdmapping_" + name);
  for (const char* f : {"initial_poses.reg", "poses.reg"}) {
    fs::copy_file(mapstation::test::testDataFile(std::string("hdmapping/") + f), dir / f);
  }
  std::ofstream(dir / "session.mjs") << mjs.dump(2);
  return dir / "session.mjs";
}

TEST(HdmappingImport, ReadsScansPosesLoopsAndKeepsTheRestInSettings) {
  const Session s = importHdmappingSession(craftedMjs());
  EXPECT_EQ(s.name, "session");
  EXPECT_EQ(s.folder, craftedMjs().parent_path());
  ASSERT_EQ(s.scans.size(), 3u);
  // Foreign absolute paths (Windows, another machine) are looked up next to the .mjs.
  EXPECT_EQ(s.scans[0].file, "scan_lio_0.laz");
  EXPECT_EQ(s.scans[1].file, "scan_lio_1.laz");
  EXPECT_EQ(s.scans[2].file, "scan_lio_2.laz");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(s.scans[i].id, static_cast<ScanId>(i));

  // Initial poses from initial_poses.reg (6-digit rotations, re-orthonormalized by io).
  ASSERT_TRUE(s.scans[1].initial.has_value());
  EXPECT_NEAR(s.scans[1].initial->translation().x(), 1.5, 1e-12);
  EXPECT_NEAR(geometry::rotationAngle(s.scans[1].initial->linear()), 0.1, 1e-5);
  EXPECT_NEAR(s.scans[2].initial->translation().y(), 1.0, 1e-12);
  // poses.reg differs (listed in another order): the optimized set, matched by file name.
  ASSERT_TRUE(s.scans[2].optimized.has_value());
  EXPECT_NEAR(s.scans[2].optimized->translation().x(), 3.05, 1e-12);
  EXPECT_NEAR(s.scans[2].optimized->translation().y(), 0.95, 1e-12);
  EXPECT_NEAR(s.scans[1].optimized->translation().x(), 1.52, 1e-12);
  EXPECT_TRUE(s.scans[0].optimized->matrix().isIdentity(0.0));
  EXPECT_FALSE(s.scans[0].odometry.has_value());

  // Loop-closure edges: operator-made in HDMapping, so accepted + manual.
  ASSERT_EQ(s.loop_closures.size(), 2u);
  const LoopClosure& l0 = s.loop_closures[0];
  EXPECT_EQ(l0.id, 0);
  EXPECT_EQ(l0.from, 0);
  EXPECT_EQ(l0.to, 2);
  EXPECT_EQ(l0.status, LoopStatus::Accepted);
  EXPECT_EQ(l0.origin, LoopOrigin::Manual);
  EXPECT_EQ(l0.method, "hdmapping");
  const Pose3 expected = geometry::poseFromTaitBryan(Eigen::Vector3d(0.5, -0.25, 0.125), {0.01, -0.02, 1.5});
  EXPECT_TRUE(l0.measurement.matrix().isApprox(expected.matrix(), 1e-15));
  const geometry::TaitBryan back = geometry::taitBryanFromRotation(l0.measurement.linear());
  EXPECT_NEAR(back.ka, 1.5, 1e-12);
  EXPECT_EQ(l0.information, Matrix6d::Identity() * 1e6);
  const LoopClosure& l1 = s.loop_closures[1];
  EXPECT_EQ(l1.from, 1);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(l1.information(i, i), i + 1.0);
  EXPECT_EQ(l1.information(0, 1), 0.0);
  EXPECT_EQ(s.countLoops(LoopStatus::Accepted), 2u);

  const nlohmann::json& kept = s.settings.at("hdmapping");
  EXPECT_EQ(kept["source"], "session.mjs");
  EXPECT_EQ(kept["offset"], nlohmann::json::array({500000.0, 5800000.0, 100.0}));
  EXPECT_EQ(kept["ground_control_points"][0]["name"], "GCP1");
  EXPECT_EQ(kept["ground_control_points"][0]["index_to_node_inner"], 4);
  EXPECT_EQ(kept["exporting_software_version"], "0.85.0");
  ASSERT_EQ(kept["scan_flags"].size(), 2u);
  EXPECT_EQ(kept["scan_flags"][0]["id"], 0);
  EXPECT_EQ(kept["scan_flags"][0]["fixed_om"], true);
  EXPECT_EQ(kept["scan_flags"][1]["id"], 2);
  EXPECT_EQ(kept["scan_flags"][1]["fuse_inclination_from_IMU"], true);
}

TEST(HdmappingImport, PathsAreRelativeToTheChosenSessionFolderAndTheResultSaves) {
  const auto dir = mapstation::test::freshTempDir("hdmapping_elsewhere");
  HdmappingImportOptions options;
  options.session_folder = dir;
  Session s = importHdmappingSession(craftedMjs(), options);
  EXPECT_EQ(s.resolve(s.scans[0].file).lexically_normal(), (craftedMjs().parent_path() / "scan_lio_0.laz").lexically_normal());
  EXPECT_TRUE(fs::path(s.scans[0].file).is_relative());
  saveSession(s, dir);
  EXPECT_EQ(toJson(loadSession(dir)), toJson(s));
}

TEST(HdmappingImport, PosesFileEqualToTheInitialOneGivesNoOptimizedSet) {
  nlohmann::json mjs = craftedJson();
  mjs["Session Settings"]["poses_file_name"] = "initial_poses.reg";
  const Session s = importHdmappingSession(variant("same_poses", mjs));
  for (const Scan& scan : s.scans) {
    EXPECT_TRUE(scan.initial.has_value());
    EXPECT_FALSE(scan.optimized.has_value());
  }
  mjs["Session Settings"].erase("initial_poses_file_name");  // only poses_file_name: initial
  const Session t = importHdmappingSession(variant("only_poses", mjs));
  EXPECT_NEAR(t.scans[0].initial->translation().x(), 0.0, 0.0);
  EXPECT_FALSE(t.scans[0].optimized.has_value());
}

struct BadMjs {
  const char* name;
  void (*edit)(nlohmann::json&);
  const char* location;
  const char* problem;
};

class MalformedMjs : public ::testing::TestWithParam<BadMjs> {};

TEST_P(MalformedMjs, FailsNamingTheFileAndThePath) {
  const BadMjs& bad = GetParam();
  nlohmann::json mjs = craftedJson();
  bad.edit(mjs);
  const auto file = variant(bad.name, mjs);
  try {
    importHdmappingSession(file);
    FAIL() << bad.name << " was accepted";
  } catch (const io::IoError& e) {
    EXPECT_EQ(fs::path(e.file()).filename(), "session.mjs") << e.what();
    EXPECT_NE(e.location().find(bad.location), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find(bad.problem), std::string::npos) << e.what();
  }
}

const BadMjs kBadMjs[] = {
    {"no_settings", [](nlohmann::json& j) { j.erase("Session Settings"); }, "top level", "missing key 'Session Settings'"},
    {"no_laz", [](nlohmann::json& j) { j.erase("laz_file_names"); }, "top level", "missing key 'laz_file_names'"},
    {"file_name_number", [](nlohmann::json& j) { j["laz_file_names"][1]["file_name"] = 7; },
     "laz_file_names[1].file_name", "expected a string"},
    {"duplicate_names", [](nlohmann::json& j) { j["laz_file_names"][2]["file_name"] = "D:\\x\\scan_lio_0.laz"; },
     "laz_file_names[2].file_name", "appears twice"},
    {"fixed_flag_string", [](nlohmann::json& j) { j["laz_file_names"][0]["fixed_x"] = "yes"; },
     "laz_file_names[0].fixed_x", "expected true or false"},
    {"index_out_of_range", [](nlohmann::json& j) { j["loop_closure_edges"][0]["index_to"] = 3; },
     "loop_closure_edges[0].index_to", "outside the 3 scans"},
    {"index_missing", [](nlohmann::json& j) { j["loop_closure_edges"][1].erase("index_from"); },
     "loop_closure_edges[1]", "missing key 'index_from'"},
    {"self_edge", [](nlohmann::json& j) { j["loop_closure_edges"][1]["index_from"] = 2; },
     "loop_closure_edges[1]", "same scan 2"},
    {"negative_weight", [](nlohmann::json& j) { j["loop_closure_edges"][1]["w_fi"] = -5.0; },
     "loop_closure_edges[1].w_fi", "negative weight"},
    {"angle_string", [](nlohmann::json& j) { j["loop_closure_edges"][0]["om"] = "0.1"; },
     "loop_closure_edges[0].om", "expected a number"},
    {"no_pose_files", [](nlohmann::json& j) {
       j["Session Settings"].erase("poses_file_name");
       j["Session Settings"]["initial_poses_file_name"] = "";
     }, "Session Settings", "neither initial_poses_file_name nor poses_file_name"},
    {"offset_string", [](nlohmann::json& j) { j["Session Settings"]["offset_x"] = "500000"; },
     "Session Settings.offset_x", "expected a number"},
    {"gcp_not_array", [](nlohmann::json& j) { j["ground_control_points"] = 5; }, "ground_control_points", "expected an array"},
};

INSTANTIATE_TEST_SUITE_P(Variants, MalformedMjs, ::testing::ValuesIn(kBadMjs),
                         [](const ::testing::TestParamInfo<BadMjs>& info) { return std::string(info.param.name); });

TEST(HdmappingImport, APosesFileWithoutAScanFailsNamingThePosesFile) {
  const auto file = variant("missing_pose", craftedJson());
  std::ofstream(file.parent_path() / "initial_poses.reg") << "2\nscan_lio_0.laz\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
                                                             "scan_lio_1.laz\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  try {
    importHdmappingSession(file);
    FAIL() << "accepted a poses file without scan_lio_2.laz";
  } catch (const io::IoError& e) {
    EXPECT_EQ(fs::path(e.file()).filename(), "initial_poses.reg") << e.what();
    EXPECT_NE(e.problem().find("no pose for scan 'scan_lio_2.laz'"), std::string::npos) << e.what();
  }
}

TEST(HdmappingImport, NotJsonFailsWithTheByteOffset) {
  const auto dir = mapstation::test::freshTempDir("hdmapping_not_json");
  std::ofstream(dir / "broken.mjs") << "{\"Session Settings\": {\"offset_x\": 1,,}}";
  try {
    importHdmappingSession(dir / "broken.mjs");
    FAIL();
  } catch (const io::IoError& e) {
    EXPECT_NE(e.location().find("byte"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mapstation::session
