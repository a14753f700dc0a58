// session.json: the round trip of every field, and the crafted malformed files of
// tests/data/session, each failing with the file, the JSON path and the problem.
#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/session/session.hpp"
#include "session_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

void expectSamePose(const std::optional<Pose3>& a, const std::optional<Pose3>& b, const std::string& what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) {
    EXPECT_EQ(a->matrix(), b->matrix()) << what;  // bit-identical
  }
}

void expectSameSession(const Session& a, const Session& b) {
  EXPECT_EQ(a.format_version, b.format_version);
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    const Scan &x = a.scans[i], &y = b.scans[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.file, y.file);
    EXPECT_EQ(std::isnan(x.t_begin), std::isnan(y.t_begin));
    if (!std::isnan(x.t_begin)) {
      EXPECT_EQ(x.t_begin, y.t_begin);
    }
    if (!std::isnan(x.t_end)) {
      EXPECT_EQ(x.t_end, y.t_end);
    }
    EXPECT_EQ(x.sensor_id, y.sensor_id);
    for (PoseSet set : kAllPoseSets) expectSamePose(x.pose(set), y.pose(set), poseSetName(set));
  }
  EXPECT_EQ(a.imu_file, b.imu_file);
  EXPECT_EQ(a.grid_map, b.grid_map);
  EXPECT_EQ(a.plan, b.plan);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].from, b.edges[i].from);
    EXPECT_EQ(a.edges[i].to, b.edges[i].to);
    EXPECT_EQ(a.edges[i].kind, b.edges[i].kind);
    EXPECT_EQ(a.edges[i].measurement.matrix(), b.edges[i].measurement.matrix());
    EXPECT_EQ(a.edges[i].information, b.edges[i].information);
  }
  ASSERT_EQ(a.loop_closures.size(), b.loop_closures.size());
  for (std::size_t i = 0; i < a.loop_closures.size(); ++i) {
    const LoopClosure &x = a.loop_closures[i], &y = b.loop_closures[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.from, y.from);
    EXPECT_EQ(x.to, y.to);
    EXPECT_EQ(x.measurement.matrix(), y.measurement.matrix());
    EXPECT_EQ(x.information, y.information);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.origin, y.origin);
    EXPECT_EQ(x.fitness, y.fitness);
    EXPECT_EQ(x.inlier_rmse, y.inlier_rmse);
    EXPECT_EQ(x.method, y.method);
    EXPECT_EQ(x.score, y.score);
    EXPECT_EQ(x.verified, y.verified);
    EXPECT_EQ(x.reason, y.reason);
  }
  EXPECT_EQ(a.settings, b.settings);
}

TEST(SessionJson, FullSessionRoundTripsThroughTextIdentically) {
  const Session original = test::fullSession();
  const std::string text = toJson(original).dump(2);
  const Session back = sessionFromJson(nlohmann::json::parse(text), "memory");
  expectSameSession(original, back);
  EXPECT_EQ(toJson(back).dump(2), text);  // and the text itself is stable
}

TEST(SessionJson, WritesThePoseSetsAsRowMajorMatricesOrNull) {
  const nlohmann::json j = toJson(test::fullSession());
  const auto& scan0 = j["scans"][0];
  ASSERT_EQ(scan0["initial"].size(), 16u);
  const Pose3 p = *test::fullSession().scans[0].initial;
  EXPECT_EQ(scan0["initial"][3].get<double>(), p.translation().x());  // row 0, column 3
  EXPECT_EQ(scan0["initial"][1].get<double>(), p.linear()(0, 1));
  EXPECT_TRUE(scan0["odometry"].is_null());
  EXPECT_TRUE(j["scans"][2]["t_begin"].is_null());  // unknown time
  EXPECT_EQ(j["edges"][0]["information"].size(), 21u);
  EXPECT_EQ(j["edges"][0]["information"][1].get<double>(), 25.0);  // (0,1) of the upper triangle
  EXPECT_EQ(j["loop_closures"][0]["status"], "accepted");
  EXPECT_EQ(j["loop_closures"][0]["origin"], "manual");
}

TEST(SessionJson, ReadsTheCraftedValidFileWithDefaultsForOptionalKeys) {
  const Session s = loadSession(mapstation::test::testDataFile("session/valid_minimal.json"));
  ASSERT_EQ(s.scans.size(), 3u);
  EXPECT_EQ(s.scans[0].t_begin, 10.0);
  EXPECT_TRUE(std::isnan(s.scans[1].t_begin));
  EXPECT_TRUE(std::isnan(s.scans[2].t_end));  // key absent
  EXPECT_FALSE(s.scans[2].initial.has_value());
  EXPECT_DOUBLE_EQ(s.scans[1].initial->linear()(1, 0), 1.0);
  EXPECT_EQ(s.edges[0].information(3, 3), 400.0);
  EXPECT_EQ(s.loop_closures[0].method, "icp");
  // A file from before loop verification: no score, not verified, no reason.
  EXPECT_EQ(s.loop_closures[0].score, 0.0);
  EXPECT_FALSE(s.loop_closures[0].verified);
  EXPECT_TRUE(s.loop_closures[0].reason.empty());
  EXPECT_EQ(s.settings["odometry"]["voxel"], 0.5);
  EXPECT_EQ(s.folder, mapstation::test::testDataFile("session"));
}

TEST(SessionJson, AcceptsAFullInformationMatrixAndRotationsWithSixDigits) {
  nlohmann::json j = toJson(test::fullSession());
  nlohmann::json full = nlohmann::json::array();
  const Matrix6d info = test::sampleInformation(3.0);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) full.push_back(info(r, c));
  j["edges"][0]["information"] = full;
  // 30 degrees about z printed with 6 digits, as hand-written files have it.
  j["scans"][0]["initial"] = {0.866025, -0.5, 0, 1, 0.5, 0.866025, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
  const Session s = sessionFromJson(j, "memory");
  EXPECT_EQ(s.edges[0].information, info);
  EXPECT_TRUE(geometry::isRotation(s.scans[0].initial->linear(), 1e-12));  // re-orthonormalized
  EXPECT_NEAR(s.scans[0].initial->linear()(0, 1), -0.5, 1e-6);
}

TEST(SessionJson, RejectsNonFiniteValuesInMemory) {
  Session s = test::fullSession();
  nlohmann::json j = toJson(s);
  j["edges"][1]["measurement"][3] = std::numeric_limits<double>::quiet_NaN();
  try {
    sessionFromJson(j, "memory.json");
    FAIL() << "accepted a NaN measurement";
  } catch (const io::IoError& e) {
    EXPECT_EQ(e.location(), "edges[1].measurement[3]");
    EXPECT_NE(e.problem().find("non-finite"), std::string::npos) << e.what();
  }
}

// One crafted file, where the error must point, and what it must say.
struct BadFile {
  const char* file;
  const char* location;  // substring of IoError::location()
  const char* problem;   // substring of IoError::problem()
};

class MalformedSession : public ::testing::TestWithParam<BadFile> {};

TEST_P(MalformedSession, FailsNamingSessionJsonThePathAndTheProblem) {
  const BadFile& bad = GetParam();
  // Loaded as <folder>/session.json, as the application does.
  const auto folder = mapstation::test::freshTempDir(std::string("malformed_") + bad.file);
  std::filesystem::copy_file(mapstation::test::testDataFile(std::string("session/") + bad.file), folder / "session.json");
  try {
    loadSession(folder);
    FAIL() << bad.file << " was accepted";
  } catch (const io::IoError& e) {
    EXPECT_EQ(std::filesystem::path(e.file()).filename(), "session.json") << e.what();
    EXPECT_NE(e.location().find(bad.location), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find(bad.problem), std::string::npos) << e.what();
  }
}

const BadFile kBadFiles[] = {
    {"not_json.json", "byte", "not valid JSON"},
    {"truncated.json", "byte", "not valid JSON"},
    {"empty.json", "byte", "not valid JSON"},
    {"nan_literal.json", "byte", "not valid JSON"},
    {"deep_nesting.json", "byte", "nested deeper than 64"},
    {"duplicate_key.json", "top level", "duplicate key 'name'"},
    {"top_level_array.json", "top level", "expected an object"},
    {"newer_version.json", "format_version", "newer than this MapStation reads"},
    {"version_zero.json", "format_version", "unknown version 0"},
    {"version_string.json", "format_version", "expected an integer"},
    {"missing_format_version.json", "top level", "missing key 'format_version'"},
    {"missing_scans.json", "top level", "missing key 'scans'"},
    {"scans_not_array.json", "scans", "expected an array"},
    {"scan_missing_file.json", "scans[1]", "missing key 'file'"},
    {"scan_empty_file.json", "scans[1].file", "empty file name"},
    {"scan_id_float.json", "scans[0].id", "expected an integer"},
    {"scan_id_negative.json", "scans[0].id", ">= 0"},
    {"scan_time_string.json", "scans[0].t_begin", "expected a number or null"},
    {"scan_t_end_before_begin.json", "scans[0].t_end", "before t_begin"},
    {"number_overflow.json", "byte", "number overflow"},
    {"pose_15_numbers.json", "scans[1].odometry", "expected 16 numbers"},
    {"pose_not_array.json", "scans[1].odometry", "expected 16 numbers"},
    {"pose_string_element.json", "scans[0].initial[3]", "expected a number"},
    {"pose_scaled_rotation.json", "scans[0].initial", "not orthonormal"},
    {"pose_reflection.json", "scans[0].initial", "reflection"},
    {"pose_bad_last_row.json", "scans[0].initial", "last row must be 0 0 0 1"},
    {"duplicate_scan_id.json", "scans[2].id", "duplicate scan id 1"},
    {"duplicate_loop_id.json", "loop_closures[1].id", "duplicate loop id 0"},
    {"edge_unknown_scan.json", "edges[0].to", "unknown scan id 7"},
    {"edge_self_loop.json", "edges[0]", "same scan 0"},
    {"edge_missing_measurement.json", "edges[0]", "missing key 'measurement'"},
    {"loop_unknown_scan.json", "loop_closures[0].from", "unknown scan id 42"},
    {"loop_bad_status.json", "loop_closures[0].status", "unknown status 'maybe'"},
    {"loop_bad_origin.json", "loop_closures[0].origin", "unknown origin 'robot'"},
    {"loop_fitness_out_of_range.json", "loop_closures[0].fitness", "[0, 1]"},
    {"loop_negative_rmse.json", "loop_closures[0].inlier_rmse", ">= 0"},
    {"loop_score_out_of_range.json", "loop_closures[0].score", "[0, 1]"},
    {"loop_verified_not_bool.json", "loop_closures[0].verified", "true or false"},
    {"information_20_numbers.json", "edges[0].information", "21 numbers"},
    {"information_not_psd.json", "edges[0].information", "not positive semi-definite"},
    {"information_asymmetric.json", "loop_closures[0].information", "not symmetric"},
    {"unknown_scan_key.json", "scans[0].odometyr", "unknown key"},
    {"unknown_top_key.json", "loops", "unknown key"},
    {"settings_not_object.json", "settings", "expected an object"},
};

INSTANTIATE_TEST_SUITE_P(CraftedFiles, MalformedSession, ::testing::ValuesIn(kBadFiles),
                         [](const ::testing::TestParamInfo<BadFile>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           return name;
                         });

TEST(SessionJson, MissingFileIsAnIoError) {
  const auto folder = mapstation::test::freshTempDir("session_missing");
  EXPECT_THROW(loadSession(folder), io::IoError);
}

}  // namespace
}  // namespace mapstation::session
