// Autosave and recovery (core part of the GUI's autosave): the side file, its states on opening,
// recovery and discard.
#include "mapstation/session/autosave.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "session_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

Session savedSession(const std::string& name) {
  Session s = test::fullSession();
  saveSession(s, mapstation::test::freshTempDir(name));
  return s;
}

TEST(Autosave, NoneWhenThereIsNoSideFile) {
  const Session s = savedSession("autosave_none");
  const AutosaveInfo info = inspectAutosave(s.folder);
  EXPECT_EQ(info.state, AutosaveState::None);
  EXPECT_EQ(info.file, s.folder / kAutosaveFileName);
}

TEST(Autosave, UnsavedEditsAreRecoverable) {
  Session s = savedSession("autosave_recover");
  const std::string saved = io::readWholeFile(s.folder / kSessionFileName);
  s.name = "edited";
  s.loop_closures[0].status = LoopStatus::Rejected;
  writeAutosave(s);
  // The autosave never touches session.json.
  EXPECT_EQ(io::readWholeFile(s.folder / kSessionFileName), saved);
  EXPECT_FALSE(fs::exists(s.folder / (std::string(kAutosaveFileName) + ".tmp")));

  const AutosaveInfo info = inspectAutosave(s.folder);
  EXPECT_EQ(info.state, AutosaveState::Recoverable) << info.problem;
  EXPECT_EQ(info.scan_count, s.scans.size());
  EXPECT_EQ(info.loop_count, s.loop_closures.size());
  EXPECT_GT(info.written_unix_ms, 1700000000000);

  const Session recovered = loadAutosave(s.folder);
  EXPECT_EQ(recovered.name, "edited");
  EXPECT_EQ(recovered.loop_closures[0].status, LoopStatus::Rejected);
  EXPECT_EQ(recovered.folder, s.folder);
  EXPECT_EQ(toJson(recovered), toJson(s));
  // Plain loading still gives the saved state.
  EXPECT_EQ(loadSession(s.folder).name, "full session");
}

TEST(Autosave, DiscardRemovesTheSideFile) {
  Session s = savedSession("autosave_discard");
  s.name = "edited";
  writeAutosave(s);
  discardAutosave(s.folder);
  EXPECT_EQ(inspectAutosave(s.folder).state, AutosaveState::None);
  discardAutosave(s.folder);  // nothing to remove is fine
}

TEST(Autosave, IdenticalWhenNothingChanged) {
  Session s = savedSession("autosave_identical");
  writeAutosave(s);
  EXPECT_EQ(inspectAutosave(s.folder).state, AutosaveState::Identical);
}

TEST(Autosave, StaleWhenSessionJsonWasSavedAfterIt) {
  Session s = savedSession("autosave_stale");
  s.name = "gui edits";
  writeAutosave(s);
  Session batch = loadSession(s.folder);  // e.g. a --batch run saving the folder afterwards
  batch.name = "batch result";
  saveSession(batch);
  EXPECT_EQ(inspectAutosave(s.folder).state, AutosaveState::Stale);
  EXPECT_EQ(loadAutosave(s.folder).name, "gui edits");  // still loadable when the operator wants it
}

TEST(Autosave, RecoverableBeforeTheFirstSave) {
  Session s = test::fullSession();
  s.folder = mapstation::test::freshTempDir("autosave_unsaved");  // no session.json yet
  writeAutosave(s);
  EXPECT_EQ(inspectAutosave(s.folder).state, AutosaveState::Recoverable);
}

TEST(Autosave, UnreadableSideFileIsReportedNotThrown) {
  const Session s = savedSession("autosave_torn");
  std::ofstream(s.folder / kAutosaveFileName) << "{\"autosave_version\": 1, \"session\": {";
  const AutosaveInfo info = inspectAutosave(s.folder);
  EXPECT_EQ(info.state, AutosaveState::Unreadable);
  EXPECT_NE(info.problem.find(kAutosaveFileName), std::string::npos) << info.problem;
  EXPECT_THROW(loadAutosave(s.folder), io::IoError);
}

TEST(Autosave, NewerAutosaveVersionIsUnreadable) {
  Session s = savedSession("autosave_version");
  writeAutosave(s);
  std::string text = io::readWholeFile(s.folder / kAutosaveFileName);
  const std::string key = "\"autosave_version\": 1";
  ASSERT_NE(text.find(key), std::string::npos) << text.substr(0, 200);
  text.replace(text.find(key), key.size(), "\"autosave_version\": 2");
  std::ofstream(s.folder / kAutosaveFileName) << text;
  const AutosaveInfo info = inspectAutosave(s.folder);
  EXPECT_EQ(info.state, AutosaveState::Unreadable);
  EXPECT_NE(info.problem.find("unsupported autosave version 2"), std::string::npos) << info.problem;
}

TEST(Autosave, NeedsAFolder) {
  Session s = test::fullSession();
  EXPECT_THROW(writeAutosave(s), io::IoError);
}

}  // namespace
}  // namespace mapstation::session
