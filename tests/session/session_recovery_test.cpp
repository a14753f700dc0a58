// Recovery as an undoable change and opening session.json.bak (#18), without the GUI: the
// recovered autosave is one entry on the undo stack (unsaved; undo gives the saved session back),
// and a corrupt session.json beside a readable backup opens the backup as an unsaved session
// without writing anything until save.
#include <gtest/gtest.h>

#include <fstream>

#include "mapstation/io/error.hpp"
#include "mapstation/session/autosave.hpp"
#include "mapstation/session/session_backup.hpp"
#include "mapstation/session/session_document.hpp"
#include "mapstation/session/session_parts.hpp"
#include "session_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

std::string text(const fs::path& file) { return io::readWholeFile(file); }

void overwrite(const fs::path& file, const std::string& content) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << content;
}

fs::path savedSession(const std::string& name) {
  Session s = test::fullSession();
  s.grid_map.clear();
  s.plan.clear();
  s.imu_file.clear();
  const fs::path folder = mapstation::test::freshTempDir(name);
  saveSession(s, folder);
  return folder;
}

TEST(SessionRecovery, TheRecoveredStateIsAnUnsavedChangeThatUndoTakesBack) {
  const fs::path folder = savedSession("recovery_undo");
  const LoopId loop = loadSession(folder).loop_closures.front().id;
  const LoopStatus saved_status = loadSession(folder).findLoop(loop)->status;
  const LoopStatus other = saved_status == LoopStatus::Rejected ? LoopStatus::Accepted : LoopStatus::Rejected;
  {
    SessionDocument doc = SessionDocument::open(folder);
    doc.stack().push(doc.session(), makeSetLoopStatusCommand(loop, other));
    writeAutosave(*doc.autosaveSnapshot());
  }
  SessionDocument doc = SessionDocument::open(folder);
  const Revisions before = doc.session().revisions;
  ASSERT_EQ(doc.inspectAutosave().state, AutosaveState::Recoverable);
  doc.recover();
  EXPECT_TRUE(doc.hasUnsavedChanges());
  EXPECT_FALSE(doc.stack().isClean());
  ASSERT_TRUE(doc.stack().canUndo());
  EXPECT_EQ(doc.stack().undoLabel(), "recover the autosave");
  EXPECT_EQ(doc.session().findLoop(loop)->status, other);
  EXPECT_EQ(doc.session().folder, folder);
  EXPECT_GT(doc.session().revisions.loops, before.loops);  // views see the change
  // Undo: the session as saved, nothing unsaved; redo: the recovered state again.
  doc.stack().undo(doc.session());
  EXPECT_FALSE(doc.hasUnsavedChanges());
  EXPECT_EQ(doc.session().findLoop(loop)->status, saved_status);
  EXPECT_GT(doc.session().revisions.loops, before.loops + 1);  // revisions only grow
  doc.stack().redo(doc.session());
  EXPECT_TRUE(doc.hasUnsavedChanges());
  EXPECT_EQ(doc.session().findLoop(loop)->status, other);
  doc.save();
  EXPECT_FALSE(doc.hasUnsavedChanges());
  EXPECT_EQ(loadSession(folder).findLoop(loop)->status, other);
  EXPECT_FALSE(fs::exists(folder / kAutosaveFileName));
}

TEST(SessionBackup, ACorruptSessionFileBesideAReadableBackupOpensTheBackupUnsaved) {
  const fs::path folder = savedSession("backup_open");
  {
    SessionDocument doc = SessionDocument::open(folder);
    doc.session().name = "second save";
    doc.stack().push(doc.session(), makeSetLoopStatusCommand(doc.session().loop_closures.front().id, LoopStatus::Rejected));
    doc.save();  // the first save becomes session.json.bak
  }
  ASSERT_TRUE(fs::exists(folder / kSessionBackupFileName));
  const std::string backup = text(folder / kSessionBackupFileName);
  const std::string corrupt = text(folder / kSessionFileName).substr(0, 40);
  overwrite(folder / kSessionFileName, corrupt);

  std::string message;
  try {
    SessionDocument::open(folder);
    FAIL() << "a corrupt session.json opened";
  } catch (const io::IoError& e) {
    message = e.what();
  }
  const std::string hinted = withBackupHint(message, folder);
  EXPECT_EQ(hinted.rfind(message, 0), 0u);
  EXPECT_NE(hinted.find("session.json.bak can be read (4 scans"), std::string::npos) << hinted;

  const BackupInfo info = inspectBackup(folder / kSessionFileName);
  EXPECT_TRUE(info.readable) << info.problem;
  EXPECT_EQ(info.scan_count, 4u);
  EXPECT_GT(info.written_unix_ms, 0);

  SessionDocument doc = SessionDocument::openBackup(folder);
  EXPECT_EQ(doc.session().folder, folder);
  EXPECT_EQ(doc.session().name, "full session");  // the first save's content
  EXPECT_TRUE(doc.hasUnsavedChanges());
  // Nothing written by opening it.
  EXPECT_EQ(text(folder / kSessionFileName), corrupt);
  EXPECT_EQ(text(folder / kSessionBackupFileName), backup);
  doc.save();
  EXPECT_FALSE(doc.hasUnsavedChanges());
  EXPECT_EQ(loadSession(folder).name, "full session");
}

TEST(SessionBackup, AnUnreadableOrMissingBackupAddsNothing) {
  const fs::path folder = savedSession("backup_missing");
  EXPECT_FALSE(inspectBackup(folder).exists);
  EXPECT_EQ(withBackupHint("bad", folder), "bad");
  overwrite(folder / kSessionBackupFileName, "{ not json");
  const BackupInfo info = inspectBackup(folder);
  EXPECT_TRUE(info.exists);
  EXPECT_FALSE(info.readable);
  EXPECT_NE(info.problem.find(kSessionBackupFileName), std::string::npos) << info.problem;
  EXPECT_EQ(withBackupHint("bad", folder), "bad");
  EXPECT_THROW(SessionDocument::openBackup(folder), io::IoError);
}

}  // namespace
}  // namespace mapstation::session
