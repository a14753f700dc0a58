// The open session with its save, autosave and recovery (see session_document.hpp).
#include "mapstation/session/session_document.hpp"

#include <system_error>

#include "mapstation/io/error.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::session {

SessionDocument::SessionDocument(Session session) { reset(std::move(session)); }

SessionDocument SessionDocument::open(const std::filesystem::path& folder) { return SessionDocument(loadSession(folder)); }

void SessionDocument::reset(Session session) {
  session_ = std::move(session);
  stack_ = CommandStack();
  recovered_unsaved_ = false;
  autosaved_serial_ = changeSerial();
}

std::uint64_t SessionDocument::changeSerial() const {
  const Revisions& r = session_.revisions;
  return r.scans + r.poses + r.edges + r.loops + r.grid + r.plan + r.settings + r.deletions;  // each only grows
}

void SessionDocument::save() {
  if (session_.folder.empty()) io::fail(kSessionFileName, "the session has no folder yet; save it into a folder first (save as)");
  saveSession(session_);
  stack_.markClean();
  recovered_unsaved_ = false;
  autosaved_serial_ = changeSerial();
  discardAutosave();
}

void SessionDocument::saveAs(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) io::fail(folder, "cannot create the folder: " + ec.message());
  const std::filesystem::path before = session_.folder;
  // The parts go with the session into its new folder. A part that cannot be read stays a path
  // (rebased onto the new folder by saveSession): saving the rest must not fail on it.
  try {
    loadGrid(session_);
  } catch (const io::IoError&) {
  }
  try {
    loadPlan(session_);
  } catch (const io::IoError&) {
  }
  saveSession(session_, folder);
  stack_.markClean();
  recovered_unsaved_ = false;
  autosaved_serial_ = changeSerial();
  discardAutosave();
  if (!before.empty() && std::filesystem::absolute(before).lexically_normal() != std::filesystem::absolute(folder).lexically_normal()) {
    session::discardAutosave(before);
  }
}

bool SessionDocument::autosaveNeeded() const {
  return !session_.folder.empty() && hasUnsavedChanges() && changeSerial() != autosaved_serial_;
}

AutosaveInfo SessionDocument::inspectAutosave() const { return session::inspectAutosave(session_.folder); }

void SessionDocument::recover() {
  Session recovered = loadAutosave(session_.folder);
  reset(std::move(recovered));
  recovered_unsaved_ = true;  // unsaved until the operator saves, even after an undo
}

void SessionDocument::discardAutosave() {
  if (!session_.folder.empty()) session::discardAutosave(session_.folder);
}

}  // namespace mapstation::session
