// `mapstation PATH` (#18): a path that is not a session says so (exit 1, no usage dump); a session
// opens the GUI (here, without a display, the GUI's own "no display" error shows it got that far);
// a corrupt session.json beside a readable session.json.bak is offered in the GUI and named in the
// CLI errors; `mapstation info` tells a stale plan and its collisions with the current grid.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/plan_staleness.hpp"
#include "mapstation/session/session_document.hpp"
#include "mapstation/session/session_parts.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using test::runMapstation;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool displayPresent() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

void write(const fs::path& file, const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << content;
}

// A saved session with one scan-less name change saved on top (so session.json.bak exists).
fs::path savedSessionWithBackup(const std::string& name) {
  const fs::path dir = test::freshTempDir(name);
  session::Session s;
  s.name = "first";
  session::saveSession(s, dir);
  s.name = "second";
  session::saveSession(s, dir);
  return dir;
}

TEST(SessionArgument, APathThatIsNoSessionSaysSoWithExitOne) {
  const auto missing = runMapstation({"/no/such/path"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(contains(missing.err, "mapstation: /no/such/path is not a MapStation session: no such file or directory")) << missing.err;
  EXPECT_FALSE(contains(missing.err, "unknown command")) << missing.err;
  EXPECT_FALSE(contains(missing.err, "usage:")) << missing.err;

  const fs::path dir = test::freshTempDir("session_argument_not_session");
  const auto empty_folder = runMapstation({dir.string()});
  EXPECT_EQ(empty_folder.exit_code, 1);
  EXPECT_TRUE(contains(empty_folder.err, dir.string() + " is not a MapStation session: the folder has no session.json")) << empty_folder.err;

  write(dir / "notes.txt", "hello\n");
  const auto text_file = runMapstation({(dir / "notes.txt").string()});
  EXPECT_EQ(text_file.exit_code, 1);
  EXPECT_TRUE(contains(text_file.err, "is not a MapStation session: not a folder nor a session.json")) << text_file.err;

  write(dir / "session.json", "{\"format_version\": 1, \"scans\": [");
  const auto corrupt = runMapstation({dir.string()});
  EXPECT_EQ(corrupt.exit_code, 1);
  EXPECT_TRUE(contains(corrupt.err, "is not a MapStation session: ")) << corrupt.err;
  EXPECT_TRUE(contains(corrupt.err, (dir / "session.json").string())) << corrupt.err;

  // A bare word that is nothing on disk is still an unknown command (usage, exit 2).
  const auto word = runMapstation({"frobnicate"});
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_TRUE(contains(word.err, "unknown command 'frobnicate'")) << word.err;
}

TEST(SessionArgument, ASessionOrNothingGoesToTheGui) {
  if (displayPresent()) GTEST_SKIP() << "a display is set: the GUI would open (the window smoke test covers that)";
  const fs::path dir = savedSessionWithBackup("session_argument_gui");
  for (const std::vector<std::string>& args : {std::vector<std::string>{dir.string()},
                                               std::vector<std::string>{(dir / "session.json").string()},
                                               std::vector<std::string>{}}) {
    const auto run = runMapstation(args);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_TRUE(contains(run.err, "no display")) << run.err;  // the GUI mode, not "not a session"
    EXPECT_FALSE(contains(run.err, "not a MapStation session")) << run.err;
  }
}

TEST(SessionArgument, ACorruptSessionFileBesideAReadableBackupIsNamedAndNothingIsWritten) {
  const fs::path dir = savedSessionWithBackup("session_argument_backup");
  const std::string backup = test::readFileText(dir / "session.json.bak");
  write(dir / "session.json", "{\"format_version\": 1, \"name\": ");
  const auto info = runMapstation({"info", dir.string()});
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_TRUE(contains(info.err, "session.json.bak can be read (0 scans")) << info.err;
  EXPECT_TRUE(contains(info.err, "copy it over session.json")) << info.err;
  const auto batch = runMapstation({"--batch", dir.string(), "--steps", "odometry"});
  EXPECT_EQ(batch.exit_code, 1);
  EXPECT_TRUE(contains(batch.err, "session.json.bak can be read")) << batch.err;
  if (!displayPresent()) {
    const auto gui = runMapstation({dir.string()});
    EXPECT_EQ(gui.exit_code, 1);  // no display here; with one the GUI opens and asks
    EXPECT_TRUE(contains(gui.err, "the GUI offers to open it")) << gui.err;
    EXPECT_TRUE(contains(gui.err, "no display")) << gui.err;
  }
  EXPECT_EQ(test::readFileText(dir / "session.json"), "{\"format_version\": 1, \"name\": ");
  EXPECT_EQ(test::readFileText(dir / "session.json.bak"), backup);
}

TEST(SessionArgument, InfoTellsAStalePlanAndItsCollisionsWithTheCurrentGrid) {
  const fs::path dir = test::freshTempDir("session_argument_stale_plan");
  geometry::OccupancyGrid g(40, 20, 0.1, geometry::Occupancy::Free);
  io::writeGridMap(dir / "map.yaml", g);
  session::Session s;
  s.grid_map = "map.yaml";
  s.plan = "plan.csv";
  auto plan = std::make_shared<session::PlanData>();
  plan->csv = "x,y,t\n0.5000,1.0000,0.000\n3.5000,1.0000,6.000\n";
  mapping::GridLayers layers;
  layers.grid = g;
  plan->report = {{"collisions", 0}, {"options", {{"radius", 0.2}}}, {session::kPlanGridFingerprintKey, session::gridFingerprint(layers)}};
  s.plan_data = plan;
  session::saveSession(s, dir);
  const auto fresh = runMapstation({"info", dir.string()});
  EXPECT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_TRUE(contains(fresh.out, "up to date: made from the current grid; 0 collisions with the current grid")) << fresh.out;

  // An obstacle painted across the saved plan, saved.
  session::SessionDocument doc = session::SessionDocument::open(dir);
  session::Session& d = doc.session();
  session::loadGrid(d);
  doc.stack().push(d, session::makeGridEditCommand(d, mapping::paintDisc(*d.grid_data, {2.0, 1.0}, 0.3, geometry::Occupancy::Occupied)));
  doc.save();
  const auto stale = runMapstation({"info", dir.string()});
  EXPECT_EQ(stale.exit_code, 0) << stale.err;
  EXPECT_TRUE(contains(stale.out, "stale: made from another grid")) << stale.out;
  EXPECT_TRUE(contains(stale.out, "1 collision with the current grid (its report said 0)")) << stale.out;
}

}  // namespace
}  // namespace mapstation
