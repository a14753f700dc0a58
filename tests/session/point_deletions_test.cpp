// Crop edits (session/point_deletions.hpp): the removal volume, session.json round trip and old
// files, the Command with undo/redo on the one stack, a pose change after the edit, and the map
// export and the flatten step leaving the deleted points out (how many and where).
#include "mapstation/session/point_deletions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io_error_expectations.hpp"
#include "run_mapstation.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/pipeline/map_export.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/autosave.hpp"
#include "mapstation/session/session_document.hpp"
#include "test_data.hpp"

namespace ms = mapstation;
using ms::session::PointDeletion;
using ms::session::Session;

namespace {

// The person standing in the room (world frame): a column of points, 0.4 x 0.4 m, 0.05 - 1.7 m.
bool inPerson(const Eigen::Vector3d& p) {
  return p.x() > 1.97 && p.x() < 2.43 && p.y() > 1.57 && p.y() < 2.03 && p.z() > 0.03;
}

// Two scans of a 4 x 4 m room (floor, 1 m walls) with the person, sensor 1 m up at x = 1.5 + k.
// `person_points` receives how many points of each scan are the person's.
Session writeRoomWithPerson(const std::string& name, std::size_t* person_points) {
  const auto dir = ms::test::freshTempDir(name);
  Session s;
  s.name = name;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d origin(1.5 + k, 2.0, 1.0);
    ms::geometry::PointCloud cloud;
    std::vector<Eigen::Vector3d> world;
    for (double x = 0.01; x < 4.0; x += 0.04)
      for (double y = 0.01; y < 4.0; y += 0.04) world.emplace_back(x, y, 0.0);
    for (double t = 0.0; t < 4.0; t += 0.04)
      for (double z = 0.0; z < 1.0; z += 0.04) {
        world.emplace_back(t, 0.0, z);
        world.emplace_back(t, 4.0, z);
        world.emplace_back(0.0, t, z);
        world.emplace_back(4.0, t, z);
      }
    std::size_t person = 0;
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j)
        for (int h = 1; h <= 34; ++h) {
          world.emplace_back(2.0 + 0.05 * i, 1.6 + 0.05 * j, 0.05 * h);
          ++person;
        }
    *person_points = person;
    for (const auto& p : world) cloud.points.push_back(p - origin);
    for (std::size_t i = 0; i < cloud.size(); ++i) cloud.intensity.push_back(static_cast<float>(i % 100));
    const std::string file = "scan_" + std::to_string(k) + ".pcd";
    ms::io::writePointCloud(dir / file, cloud);
    ms::session::Scan scan;
    scan.id = k;
    scan.file = file;
    ms::geometry::Pose3 pose = ms::geometry::Pose3::Identity();
    pose.translation() = origin;
    scan.initial = pose;
    s.scans.push_back(scan);
  }
  ms::session::saveSession(s, dir);
  return s;
}

// The box the operator drew over the person from straight above (camera 10 m up), as a deletion
// of `scan`: the projection is the world one composed with the scan's pose, so it lives in the
// scan's frame. The depth span keeps the floor under the person.
PointDeletion personDeletion(const Session& s, ms::session::ScanId scan) {
  Eigen::Matrix4d world = Eigen::Matrix4d::Zero();
  world(0, 0) = 1.0;   // u = x
  world(1, 1) = 1.0;   // v = y
  world(2, 2) = -1.0;  // depth = 10 - z
  world(2, 3) = 10.0;
  world(3, 3) = 1.0;   // w = 1 (orthographic)
  PointDeletion d;
  d.scan = scan;
  d.projection = world * s.findScan(scan)->bestPose()->matrix();
  d.outline = {{1.95, 1.55}, {2.45, 1.55}, {2.45, 2.05}, {1.95, 2.05}};
  d.depth_min = 10.0 - 1.8;
  d.depth_max = 10.0 - 0.03;
  return d;
}

ms::geometry::PointCloud mergedMap(const Session& s, ms::pipeline::MapExportReport* report = nullptr) {
  ms::pipeline::Progress progress;
  return ms::pipeline::buildMergedMap(s, ms::pipeline::MapExportOptions{}, progress, report);
}

std::size_t countInPerson(const ms::geometry::PointCloud& cloud, const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  std::size_t n = 0;
  for (const auto& p : cloud.points) n += inPerson(p - shift) ? 1 : 0;
  return n;
}

void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

}  // namespace

TEST(PointDeletion, ContainsTheOutlinedPrismWithinItsDepthSpan) {
  PointDeletion d;
  d.projection = Eigen::Matrix4d::Identity();  // u = x, v = y, depth = z
  d.outline = {{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}};  // not convex: a notch from the top
  d.depth_min = -1.0;
  d.depth_max = 1.0;
  EXPECT_TRUE(d.contains({0.5, 0.5, 0.0}));
  EXPECT_TRUE(d.contains({1.5, 0.5, 0.9}));
  EXPECT_FALSE(d.contains({1.0, 1.5, 0.0}));  // in the notch
  EXPECT_FALSE(d.contains({0.5, 0.5, 1.5}));  // behind the span
  EXPECT_FALSE(d.contains({3.0, 0.5, 0.0}));
  d.projection(3, 3) = -1.0;  // behind the camera (w < 0) is never inside
  EXPECT_FALSE(d.contains({-0.5, -0.5, 0.0}));
}

TEST(PointDeletion, TheCeilingCutKeepsWhatLiesAboveIt) {
  PointDeletion d;
  d.projection = Eigen::Matrix4d::Identity();  // u = x, v = y, depth = z
  d.outline = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  d.depth_min = -5.0;
  d.depth_max = 5.0;
  EXPECT_TRUE(d.contains({1.0, 1.0, 1.5}));
  d.ceiling = Eigen::Vector4d(0, 0, 1, -1.0);  // z <= 1
  EXPECT_TRUE(d.contains({1.0, 1.0, 0.5}));
  EXPECT_TRUE(d.contains({1.0, 1.0, 1.0}));
  EXPECT_FALSE(d.contains({1.0, 1.0, 1.5}));  // in the prism, above the cut
  EXPECT_EQ(ms::session::pointDeletionProblem(d), "");
  d.ceiling = Eigen::Vector4d(0, 0, 0, 1.0);
  EXPECT_NE(ms::session::pointDeletionProblem(d).find("no normal"), std::string::npos);
  d.ceiling = Eigen::Vector4d(0, 0, std::nan(""), 1.0);
  EXPECT_NE(ms::session::pointDeletionProblem(d).find("NaN"), std::string::npos);
}

TEST(PointDeletion, SavedInSessionJsonAndReadBack) {
  std::size_t person = 0;
  Session s = writeRoomWithPerson("crop_round_trip", &person);
  // Without crop edits session.json has no point_deletions key (files stay as they were).
  EXPECT_EQ(ms::test::readFileText(s.folder / "session.json").find("point_deletions"), std::string::npos);
  s.point_deletions = {personDeletion(s, 0), personDeletion(s, 1)};
  s.point_deletions[1].outline.push_back({1.9, 1.8});  // five corners
  s.point_deletions[1].ceiling = Eigen::Vector4d(0.01, -0.02, 0.9997, -1.25);  // made under a ceiling cut
  ms::session::saveSession(s);
  const Session back = ms::session::loadSession(s.folder);
  ASSERT_EQ(back.point_deletions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.point_deletions[i].scan, s.point_deletions[i].scan);
    EXPECT_EQ(back.point_deletions[i].outline, s.point_deletions[i].outline);
    EXPECT_TRUE(back.point_deletions[i].projection.isApprox(s.point_deletions[i].projection, 1e-15));
    EXPECT_EQ(back.point_deletions[i].depth_min, s.point_deletions[i].depth_min);
    EXPECT_EQ(back.point_deletions[i].depth_max, s.point_deletions[i].depth_max);
    EXPECT_EQ(back.point_deletions[i].ceiling, s.point_deletions[i].ceiling);
  }
  EXPECT_FALSE(back.point_deletions[0].ceiling.has_value());  // no key: no cut
}

TEST(PointDeletion, AnOldSessionWithoutTheFieldLoads) {
  const auto dir = ms::test::freshTempDir("crop_old_session");
  writeText(dir / "session.json",
            R"({"format_version": 1, "scans": [{"id": 0, "file": "a.pcd", "initial": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]})");
  const Session s = ms::session::loadSession(dir);
  EXPECT_TRUE(s.point_deletions.empty());
  EXPECT_TRUE(ms::session::deletionsOf(s, 0).empty());
}

TEST(PointDeletion, MalformedRecordsFailNamingTheFileAndTheRecord) {
  const auto dir = ms::test::freshTempDir("crop_malformed");
  const std::string head =
      R"({"format_version": 1, "scans": [{"id": 0, "file": "a.pcd"}], "point_deletions": [)";
  const std::string projection = R"("projection": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])";
  const std::string outline = R"("outline": [[0,0],[1,0],[1,1]])";
  const struct {
    std::string record, problem, location;
  } cases[] = {
      {R"({"scan": 4, )" + projection + ", " + outline + R"(, "depth": [0, 1]})", "unknown scan id 4",
       "point_deletions[0].scan"},
      {R"({"scan": 0, "projection": [1,0,0], )" + outline + R"(, "depth": [0, 1]})", "16 numbers",
       "point_deletions[0].projection"},
      {R"({"scan": 0, )" + projection + R"(, "outline": [[0,0],[1,0]], "depth": [0, 1]})", "at least 3",
       "point_deletions[0].outline"},
      {R"({"scan": 0, )" + projection + ", " + outline + R"(, "depth": [2, 1]})", "min is greater than max",
       "point_deletions[0].depth"},
      {R"({"scan": 0, )" + projection + ", " + outline + R"(, "depth": [0, 1], "colour": 1})", "unknown key",
       "point_deletions[0].colour"},
      {R"({"scan": 0, )" + projection + R"(, "outline": [[0,0],[1,"x"],[1,1]], "depth": [0, 1]})", "number",
       "point_deletions[0].outline[1][1]"},
      {R"({"scan": 0, )" + projection + ", " + outline + R"(, "depth": [0, 1], "ceiling": [0, 0, 1]})", "4 numbers",
       "point_deletions[0].ceiling"},
      {R"({"scan": 0, )" + projection + ", " + outline + R"(, "depth": [0, 1], "ceiling": [0, 0, 0, 2]})", "no normal",
       "point_deletions[0].ceiling"},
  };
  for (const auto& c : cases) {
    writeText(dir / "session.json", head + c.record + "]}");
    ms::test::expectIoErrorWhere([&] { ms::session::loadSession(dir); }, dir / "session.json", c.problem, c.location,
                                 ms::test::LocationMatch::Exact);
  }
}

TEST(PointDeletion, TheCommandIsOneUndoWithRedo) {
  std::size_t person = 0;
  Session s = writeRoomWithPerson("crop_command", &person);
  ms::session::SessionDocument doc(s);
  const auto revision = doc.session().revisions.deletions;
  doc.stack().push(doc.session(), ms::session::makeDeletePointsCommand({personDeletion(s, 0), personDeletion(s, 1)},
                                                                       "delete 2 scans' points"));
  EXPECT_TRUE(doc.hasUnsavedChanges());
  EXPECT_EQ(doc.stack().undoLabel(), "delete 2 scans' points");
  EXPECT_EQ(doc.session().point_deletions.size(), 2u);
  EXPECT_GT(doc.session().revisions.deletions, revision);
  EXPECT_EQ(ms::session::deletionsOf(doc.session(), 1).size(), 1u);
  doc.stack().undo(doc.session());
  EXPECT_TRUE(doc.session().point_deletions.empty());
  EXPECT_FALSE(doc.hasUnsavedChanges());
  doc.stack().redo(doc.session());
  ASSERT_EQ(doc.session().point_deletions.size(), 2u);
  EXPECT_TRUE(doc.session().point_deletions[1] == personDeletion(s, 1));
  // The autosave holds it (a crash before the save loses no crop edit), and so does the save.
  ASSERT_TRUE(doc.autosaveNeeded());
  ms::session::writeAutosave(*doc.autosaveSnapshot());
  EXPECT_EQ(ms::session::loadAutosave(s.folder).point_deletions.size(), 2u);
  doc.save();
  EXPECT_EQ(ms::session::loadSession(s.folder).point_deletions.size(), 2u);

  // Refused, changing nothing: an unknown scan, a malformed volume, nothing at all.
  PointDeletion unknown = personDeletion(s, 0);
  unknown.scan = 9;
  PointDeletion flat = personDeletion(s, 0);
  flat.outline.resize(2);
  std::vector<std::vector<PointDeletion>> refused = {{personDeletion(s, 0), unknown}, {flat}, {}};
  for (auto& deletions : refused) {
    ms::session::CommandStack stack;
    EXPECT_THROW(stack.push(doc.session(), ms::session::makeDeletePointsCommand(deletions, "bad")), std::invalid_argument);
    EXPECT_EQ(doc.session().point_deletions.size(), 2u);
    EXPECT_EQ(stack.size(), 0u);
  }
}

TEST(PointDeletion, ExportLeavesTheDeletedPointsOutAndTheyFollowTheScansPose) {
  std::size_t person = 0;
  Session s = writeRoomWithPerson("crop_export", &person);
  ms::pipeline::MapExportReport before;
  const auto full = mergedMap(s, &before);
  ASSERT_GT(person, 100u);
  EXPECT_EQ(countInPerson(full), 2 * person);

  ms::session::CommandStack stack;
  stack.push(s, ms::session::makeDeletePointsCommand({personDeletion(s, 0)}, "delete"));
  ms::pipeline::MapExportReport report;
  const auto cropped = mergedMap(s, &report);
  EXPECT_EQ(cropped.size(), full.size() - person);
  EXPECT_EQ(report.points_deleted, person);
  EXPECT_NE(report.summary().find(std::to_string(person) + " points deleted"), std::string::npos) << report.summary();
  EXPECT_EQ(countInPerson(cropped), person);  // scan 1's view of the person stays: only scan 0 was cropped
  // The floor under the person is kept (the depth span stops above it).
  std::size_t floor_under = 0;
  for (const auto& p : cropped.points) floor_under += (p.x() > 2.0 && p.x() < 2.4 && p.y() > 1.6 && p.y() < 2.0 && p.z() == 0.0);
  EXPECT_EQ(floor_under, 2u * 100u);  // 10 x 10 floor points per scan

  // A later pose change (here scan 0 moved 0.5 m along x) moves the deletion with the scan.
  ms::session::SessionPatch patch;
  ms::geometry::Pose3 moved = *s.scans[0].initial;
  moved.translation().x() += 0.5;
  patch.poses[ms::session::PoseSet::Initial][0] = moved;
  stack.push(s, ms::session::makePatchCommand("move", std::move(patch)));
  const auto after_move = mergedMap(s);
  EXPECT_EQ(after_move.size(), full.size() - person);
  // Scan 0's points now sit 0.5 m further along x; none of them is the person.
  ms::geometry::PointCloud scan0 = ms::session::readScanCloud(s, s.scans[0]);
  EXPECT_EQ(scan0.size(), full.size() / 2 - person);
  for (auto& p : scan0.points) p = moved * p;
  EXPECT_EQ(countInPerson(scan0, Eigen::Vector3d(0.5, 0, 0)), 0u);
  EXPECT_EQ(scan0.intensity.size(), scan0.size());  // the fields are compacted with their points

  stack.undo(s);
  stack.undo(s);
  EXPECT_EQ(mergedMap(s).size(), full.size());
}

TEST(PointDeletion, FlattenDoesNotSeeTheDeletedPerson) {
  std::size_t person = 0;
  Session s = writeRoomWithPerson("crop_flatten", &person);
  const auto registry = ms::pipeline::StepRegistry::standard();
  const auto cellAt = [](const ms::mapping::GridLayers& g, double x, double y) {
    return g.grid.at(static_cast<int>((x - g.grid.origin_x) / g.grid.resolution),
                     static_cast<int>((y - g.grid.origin_y) / g.grid.resolution));
  };
  ms::pipeline::Progress progress;
  ms::pipeline::StepResult plain = registry.create("flatten", nlohmann::json::object())->run(s, progress);
  ms::session::CommandStack stack;
  stack.push(s, std::move(plain.command));
  const auto with_person = s.grid_data;
  EXPECT_EQ(cellAt(*with_person, 2.2, 1.8), ms::geometry::Occupancy::Occupied);
  EXPECT_EQ(plain.summary.figures["deleted_points"], 0);

  stack.push(s, ms::session::makeDeletePointsCommand({personDeletion(s, 0), personDeletion(s, 1)}, "delete"));
  ms::pipeline::StepResult cropped = registry.create("flatten", nlohmann::json::object())->run(s, progress);
  EXPECT_EQ(cropped.summary.figures["deleted_points"], 2 * person);
  // Of the person's points, those in the flattener's range were used before and are not now.
  const auto used_before = plain.summary.figures["points"].get<std::size_t>();
  const auto used_after = cropped.summary.figures["points"].get<std::size_t>();
  EXPECT_LT(used_after, used_before);
  EXPECT_LE(used_before - used_after, 2 * person);
  stack.push(s, std::move(cropped.command));
  EXPECT_NE(cellAt(*s.grid_data, 2.2, 1.8), ms::geometry::Occupancy::Occupied);
  EXPECT_LT(cropped.summary.figures["occupied_cells"].get<int>(), plain.summary.figures["occupied_cells"].get<int>());
  EXPECT_EQ(cellAt(*s.grid_data, 0.01, 2.0), ms::geometry::Occupancy::Occupied);  // the walls stay
}
