// The open session with its save, autosave and recovery (see session_document.hpp).
#include "mapstation/session/session_document.hpp"

#include <algorithm>
#include <system_error>
#include <utility>

#include "mapstation/io/error.hpp"
#include "mapstation/session/session_backup.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::session {

SessionDocument::SessionDocument(Session session) { reset(std::move(session)); }

SessionDocument SessionDocument::open(const std::filesystem::path& folder) { return SessionDocument(loadSession(folder)); }

SessionDocument SessionDocument::openBackup(const std::filesystem::path& folder) {
  SessionDocument doc(loadBackup(folder));
  doc.recovered_unsaved_ = true;  // session.json on disk is not this session until a save
  return doc;
}

namespace {

// The whole session swapped for another (the recovered autosave) and back. The revisions keep
// growing across the swap (views and caches compare them), and the parts' on-disk record goes
// with the content it describes.
class ReplaceSessionCommand : public Command {
 public:
  ReplaceSessionCommand(Session other, std::string label) : other_(std::move(other)), label_(std::move(label)) {}
  void apply(Session& session) override { swap(session); }
  void revert(Session& session) override { swap(session); }
  std::string label() const override { return label_; }

 private:
  void swap(Session& session) {
    Revisions r = session.revisions;
    const Revisions& o = other_.revisions;
    for (auto [mine, theirs] : {std::pair{&r.scans, o.scans}, {&r.poses, o.poses}, {&r.edges, o.edges},
                                {&r.loops, o.loops}, {&r.grid, o.grid}, {&r.plan, o.plan}, {&r.settings, o.settings}}) {
      *mine = std::max(*mine, theirs) + 1;
    }
    const std::filesystem::path folder = session.folder;
    std::swap(session, other_);
    session.revisions = r;
    session.folder = folder;
  }
  Session other_;
  std::string label_;
};

}  // namespace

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
  Session recovered = loadAutosave(session_.folder);  // first: a bad autosave changes nothing
  // The saved parts in memory, so undo brings back their content whatever a later save writes.
  try {
    loadGrid(session_);
  } catch (const io::IoError&) {
  }
  try {
    loadPlan(session_);
  } catch (const io::IoError&) {
  }
  stack_.push(session_, std::make_unique<ReplaceSessionCommand>(std::move(recovered), "recover the autosave"));
}

void SessionDocument::discardAutosave() {
  if (!session_.folder.empty()) session::discardAutosave(session_.folder);
}

}  // namespace mapstation::session
