// The session document: save, save as, autosave and recovery with the grid and plan, tested
// without the GUI; bad input (truncated or malformed files) gives a clear error naming the file
// and damages nothing saved.
#include "mapstation/session/session_document.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/mapping/grid_edits.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/session_parts.hpp"
#include "session_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;
using geometry::Occupancy;

// A saved session with a 20 x 10 grid (grid/map_1.yaml) and a two-line plan (plan.csv).
SessionDocument savedDocument(const std::string& name) {
  Session s = test::fullSession();
  s.grid_map = "grid/map_1.yaml";
  auto layers = std::make_shared<mapping::GridLayers>();
  layers->grid = geometry::OccupancyGrid(20, 10, 0.1, Occupancy::Free);
  s.grid_data = layers;
  s.plan = "plan.csv";
  auto plan = std::make_shared<PlanData>();
  plan->csv = "x,y,t\n0.0000,0.0000,0.000\n1.0000,0.0000,2.000\n";
  plan->report = {{"map", "grid/map_1.yaml"}};
  s.plan_data = plan;
  const fs::path folder = mapstation::test::freshTempDir(name);
  saveSession(s, folder);
  return SessionDocument::open(folder);
}

void paint(SessionDocument& doc, double x, double y) {
  Session& s = doc.session();
  loadGrid(s);
  doc.stack().push(s, makeGridEditCommand(s, mapping::paintDisc(*s.grid_data, {x, y}, 0.0, Occupancy::Occupied)));
}

std::string text(const fs::path& file) { return io::readWholeFile(file); }

void overwrite(const fs::path& file, const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << content;
}

TEST(SessionDocument, OpensLazilyAndSavesOnlyWhatChanged) {
  SessionDocument doc = savedDocument("document_save");
  EXPECT_FALSE(doc.hasUnsavedChanges());
  EXPECT_EQ(doc.session().grid_data, nullptr);  // read on demand
  const fs::path folder = doc.session().folder;
  const std::string pgm = text(folder / "grid/map_1.pgm"), plan = text(folder / "plan.csv");
  paint(doc, 0.55, 0.55);
  EXPECT_TRUE(doc.hasUnsavedChanges());
  doc.save();
  EXPECT_FALSE(doc.hasUnsavedChanges());
  EXPECT_NE(text(folder / "grid/map_1.pgm"), pgm);
  EXPECT_EQ(text(folder / "plan.csv"), plan);
  // Loaded unchanged: what the current version saved.
  SessionDocument back = SessionDocument::open(folder);
  EXPECT_EQ(toJson(back.session()), toJson(doc.session()));
  EXPECT_EQ(loadGrid(back.session())->grid.cells, doc.session().grid_data->grid.cells);
  EXPECT_EQ(loadPlan(back.session())->csv, plan);
  EXPECT_EQ(back.session().plan_data->report["map"], "grid/map_1.yaml");
}

TEST(SessionDocument, SaveAsTakesTheGridAndPlanAlong) {
  SessionDocument doc = savedDocument("document_save_as");
  const fs::path old_folder = doc.session().folder;
  paint(doc, 0.55, 0.55);
  const fs::path target = mapstation::test::freshTempDir("document_save_as_target") / "copy";
  doc.saveAs(target);
  EXPECT_EQ(doc.session().folder, target);
  EXPECT_EQ(doc.session().grid_map, "grid/map_1.yaml");  // its own copy, not ../old/grid
  EXPECT_EQ(doc.session().plan, "plan.csv");
  EXPECT_TRUE(fs::exists(target / "grid/map_1.pgm"));
  EXPECT_TRUE(fs::exists(target / "plan.csv"));
  EXPECT_TRUE(fs::exists(target / "plan.json"));
  // The old folder keeps what it had saved.
  SessionDocument old = SessionDocument::open(old_folder);
  EXPECT_NE(loadGrid(old.session())->grid.cells, doc.session().grid_data->grid.cells);
}

TEST(SessionDocument, AutosaveKeepsTheUnsavedGridAndRecoveryBringsItBack) {
  SessionDocument doc = savedDocument("document_autosave");
  const fs::path folder = doc.session().folder;
  const std::string json = text(folder / kSessionFileName), pgm = text(folder / "grid/map_1.pgm");
  EXPECT_FALSE(doc.autosaveNeeded());
  paint(doc, 0.55, 0.55);
  ASSERT_TRUE(doc.autosaveNeeded());
  const auto snapshot = doc.autosaveSnapshot();
  writeAutosave(*snapshot);
  doc.autosaved(doc.changeSerial());
  EXPECT_FALSE(doc.autosaveNeeded());
  // Saved files untouched; the grid copy beside them.
  EXPECT_EQ(text(folder / kSessionFileName), json);
  EXPECT_EQ(text(folder / "grid/map_1.pgm"), pgm);
  EXPECT_TRUE(fs::exists(folder / kGridAutosaveFileName));

  // A crash: the next start finds it.
  SessionDocument reopened = SessionDocument::open(folder);
  const AutosaveInfo info = reopened.inspectAutosave();
  EXPECT_EQ(info.state, AutosaveState::Recoverable);
  EXPECT_TRUE(info.has_grid);
  EXPECT_FALSE(info.has_plan);
  reopened.recover();
  EXPECT_TRUE(reopened.hasUnsavedChanges());
  ASSERT_TRUE(reopened.session().grid_data);
  EXPECT_EQ(reopened.session().grid_data->grid.cells, doc.session().grid_data->grid.cells);
  reopened.save();  // writes the recovered grid under its name and removes the autosave
  EXPECT_FALSE(reopened.hasUnsavedChanges());
  EXPECT_FALSE(fs::exists(folder / kAutosaveFileName));
  EXPECT_FALSE(fs::exists(folder / kGridAutosaveFileName));
  SessionDocument back = SessionDocument::open(folder);
  EXPECT_EQ(loadGrid(back.session())->grid.cells, doc.session().grid_data->grid.cells);
}

TEST(SessionDocument, AnUnsavedPlanIsAutosavedInsideTheJson) {
  SessionDocument doc = savedDocument("document_autosave_plan");
  SessionPatch patch;
  patch.plan = "plan-2.csv";
  auto plan = std::make_shared<PlanData>();
  plan->csv = "x,y,t\n2.0000,0.0000,0.000\n";
  patch.plan_data = plan;
  doc.stack().push(doc.session(), makePatchCommand("plan", std::move(patch)));
  writeAutosave(*doc.autosaveSnapshot());
  EXPECT_FALSE(fs::exists(doc.session().folder / "plan-2.csv"));
  SessionDocument reopened = SessionDocument::open(doc.session().folder);
  EXPECT_TRUE(reopened.inspectAutosave().has_plan);
  reopened.recover();
  EXPECT_EQ(reopened.session().plan, "plan-2.csv");
  reopened.save();
  EXPECT_EQ(text(reopened.session().folder / "plan-2.csv"), plan->csv);
  EXPECT_FALSE(fs::exists(reopened.session().folder / "plan-2.json"));  // it had no report
}

TEST(SessionDocument, DiscardRemovesTheAutosaveAndItsGrid) {
  SessionDocument doc = savedDocument("document_discard");
  paint(doc, 0.55, 0.55);
  writeAutosave(*doc.autosaveSnapshot());
  doc.discardAutosave();
  EXPECT_EQ(doc.inspectAutosave().state, AutosaveState::None);
  EXPECT_FALSE(fs::exists(doc.session().folder / kGridAutosaveFileName));
  EXPECT_FALSE(fs::exists(doc.session().folder / "session.autosave.grid.pgm"));
}

TEST(SessionDocument, ATruncatedSessionFileIsAClearErrorNamingIt) {
  SessionDocument doc = savedDocument("document_truncated");
  const fs::path file = doc.session().folder / kSessionFileName;
  const std::string saved = text(file);
  overwrite(file, saved.substr(0, saved.size() / 2));
  try {
    SessionDocument::open(doc.session().folder);
    FAIL() << "a truncated session.json opened";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(SessionDocument, AMalformedAutosaveIsUnreadableAndRecoveryChangesNothing) {
  SessionDocument doc = savedDocument("document_bad_autosave");
  const fs::path folder = doc.session().folder;
  const std::string json = text(folder / kSessionFileName);
  overwrite(folder / kAutosaveFileName, "{\"autosave_version\": 1, \"written_unix_ms\": 5, \"base\": ");
  const AutosaveInfo info = doc.inspectAutosave();
  EXPECT_EQ(info.state, AutosaveState::Unreadable);
  EXPECT_NE(info.problem.find(kAutosaveFileName), std::string::npos) << info.problem;
  const std::string name = doc.session().name;
  EXPECT_THROW(doc.recover(), io::IoError);
  EXPECT_EQ(doc.session().name, name);
  EXPECT_EQ(text(folder / kSessionFileName), json);
  // An autosave naming a grid copy that is truncated: the error names the grid's file.
  paint(doc, 0.55, 0.55);
  writeAutosave(*doc.autosaveSnapshot());
  const fs::path pgm = folder / "session.autosave.grid.pgm";
  overwrite(pgm, text(pgm).substr(0, 30));
  const AutosaveInfo broken = doc.inspectAutosave();
  EXPECT_EQ(broken.state, AutosaveState::Unreadable);
  EXPECT_NE(broken.problem.find("session.autosave.grid"), std::string::npos) << broken.problem;
  EXPECT_THROW(doc.recover(), io::IoError);
  EXPECT_EQ(text(folder / kSessionFileName), json);
}

TEST(SessionDocument, AFailedSaveKeepsTheDocumentUnsavedAndTheFilesIntact) {
  SessionDocument doc = savedDocument("document_failed_save");
  const fs::path folder = doc.session().folder;
  const std::string json = text(folder / kSessionFileName), pgm = text(folder / "grid/map_1.pgm");
  paint(doc, 0.55, 0.55);
  fs::create_directories(folder / "session.json.tmp" / "in-the-way");
  EXPECT_THROW(doc.save(), io::IoError);
  EXPECT_TRUE(doc.hasUnsavedChanges());
  EXPECT_EQ(text(folder / kSessionFileName), json);
  EXPECT_EQ(text(folder / "grid/map_1.pgm"), pgm);
  fs::remove_all(folder / "session.json.tmp");
  doc.save();
  EXPECT_NE(text(folder / "grid/map_1.pgm"), pgm);
}

TEST(SessionDocument, SaveWithoutAFolderFailsClearly) {
  SessionDocument doc{Session{}};
  EXPECT_THROW(doc.save(), io::IoError);
  EXPECT_FALSE(doc.autosaveNeeded());
}

}  // namespace
}  // namespace mapstation::session
