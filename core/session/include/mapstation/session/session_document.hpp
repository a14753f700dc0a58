#pragma once
// The open session as the operator works on it: the Session (with its grid and plan), its one
// CommandStack, and everything about keeping it: save, save as, autosave and recovery. The GUI
// calls this; it is tested without the GUI. Every failure throws io::IoError naming the file and
// the problem, and leaves every file saved before intact.
//
//   SessionDocument doc = SessionDocument::open(folder);
//   if (doc.inspectAutosave().state is Recoverable or Stale) ask, then doc.recover() or doc.discardAutosave();
//   doc.stack().push(doc.session(), command) ...           // every change
//   if (doc.autosaveNeeded() and the interval passed): take doc.autosaveSnapshot() and
//       doc.autosaved(doc.changeSerial()), then session::writeAutosave(*snapshot) on any thread
//   doc.save() / doc.saveAs(folder)                         // also removes the autosave
#include <cstdint>
#include <filesystem>
#include <memory>

#include "mapstation/session/autosave.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {

class SessionDocument {
 public:
  SessionDocument() = default;  // an empty session without a folder
  explicit SessionDocument(Session session);  // taken as saved (clean)
  // loadSession(folder); IoError naming the file when it is missing, truncated or malformed.
  static SessionDocument open(const std::filesystem::path& folder);
  // The folder's session.json.bak as its session (session_backup.hpp), unsaved: nothing is written
  // until save(), which replaces the unreadable session.json. IoError naming the backup.
  static SessionDocument openBackup(const std::filesystem::path& folder);

  Session& session() { return session_; }
  const Session& session() const { return session_; }
  CommandStack& stack() { return stack_; }
  const CommandStack& stack() const { return stack_; }
  // Replaces the session (a new one, or one opened elsewhere): a fresh undo history, clean.
  void reset(Session session);

  // Commands pushed or undone since the last save (a recovery is one), or a backup opened and not
  // saved yet.
  bool hasUnsavedChanges() const { return !stack_.isClean() || recovered_unsaved_; }
  // A number that grows with every change of the session (the sum of its revisions).
  std::uint64_t changeSerial() const;

  // saveSession into the session's folder (with the grid and plan changed in memory), then the
  // stack is clean and the autosave removed. IoError when the session has no folder yet.
  void save();
  // The same into `folder` (created when missing). The grid and plan are read into memory first,
  // so the new folder gets its own copy of them rather than names of the old folder's files
  // (when they cannot be read, their paths are rebased instead). The old folder's autosave is
  // removed too.
  void saveAs(const std::filesystem::path& folder);

  // Autosave: whether there is something the last autosave (or save) does not hold.
  bool autosaveNeeded() const;
  // A copy for a worker to hand to writeAutosave (cheap: the grid and plan are shared), and the
  // serial it was taken at; autosaved(serial) once written, so autosaveNeeded() turns false.
  std::shared_ptr<const Session> autosaveSnapshot() const { return std::make_shared<const Session>(session_); }
  void autosaved(std::uint64_t serial) { autosaved_serial_ = serial; }

  // Recovery, for the session's folder.
  AutosaveInfo inspectAutosave() const;
  // The autosaved session replaces this one as a change of its own ("recover the autosave" on the
  // undo stack): unsaved until the next save, and undo returns to the session as saved. IoError
  // naming the bad file, this session unchanged, when the autosave cannot be read.
  void recover();
  // For a caller that reset() the document with content session.json does not hold (the GUI
  // opening session.json.bak, like openBackup): unsaved until the next save, even after an undo.
  void markRecovered() { recovered_unsaved_ = true; }
  void discardAutosave();

 private:
  Session session_;
  CommandStack stack_;
  bool recovered_unsaved_ = false;
  std::uint64_t autosaved_serial_ = 0;
};

}  // namespace mapstation::session
