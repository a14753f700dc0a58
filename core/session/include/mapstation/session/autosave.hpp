#pragma once
// Autosave and recovery of unsaved edits: a side file `session.autosave.json` next to
// `session.json`, written atomically, never read by loadSession, with the grid and plan when they
// have unsaved changes (the grid as `session.autosave.grid.yaml` + .pgm + .nogo.png beside it,
// the plan inside the JSON). SessionDocument (session_document.hpp) puts this together with
// saving; how a GUI uses the pieces:
//
//   every N seconds (e.g. 60), when the CommandStack is not clean:  writeAutosave(session);
//   after every successful saveSession(session):                    discardAutosave(session.folder);
//   on opening a folder:  const AutosaveInfo a = inspectAutosave(folder);
//                         if (a.state == AutosaveState::Recoverable || a.state == AutosaveState::Stale)
//                           ask "Recover unsaved changes from <a.autosave_time>?" (for Stale add
//                           "session.json was saved again after them");
//                           yes -> session = loadAutosave(folder) (then mark the stack dirty, so the
//                                  operator saves it), no -> discardAutosave(folder);
//                         Unreadable: say a.problem and offer discardAutosave.
//
// The autosave records a hash of the session.json it was made on top of ("base"), so opening can
// tell edits on top of the saved file (Recoverable) from an autosave that another save has since
// overtaken (Stale: e.g. a --batch run saved the folder after the GUI crashed).
#include <cstdint>
#include <filesystem>
#include <string>

#include "mapstation/session/session.hpp"

namespace mapstation::session {

constexpr const char* kAutosaveFileName = "session.autosave.json";
constexpr const char* kGridAutosaveFileName = "session.autosave.grid.yaml";
constexpr int kAutosaveFormatVersion = 1;

// Writes `session` (as session.json would hold it) to `<session.folder>/session.autosave.json`
// through a temporary file, fsync and rename, so a crash during autosave never leaves a torn file.
// The grid and plan in memory go with it when they are not on disk yet (session.json, the map
// and the plan files stay as saved).
// Fails with IoError when the session has no folder yet or the folder cannot be written.
void writeAutosave(const Session& session);

enum class AutosaveState {
  None,         // no autosave file
  Recoverable,  // made on top of the current session.json (or of none) and differs from it
  Stale,        // session.json changed after the autosave was made (another save overtook it)
  Identical,    // holds exactly what session.json holds (nothing to recover)
  Unreadable,   // the file exists but does not load; `problem` says why
};
const char* autosaveStateName(AutosaveState state);  // "none", "recoverable", ...

struct AutosaveInfo {
  AutosaveState state = AutosaveState::None;
  std::filesystem::path file;          // <folder>/session.autosave.json
  std::int64_t written_unix_ms = 0;    // when writeAutosave ran (from the file's content)
  std::size_t scan_count = 0, loop_count = 0;  // what it holds, for the prompt
  bool has_grid = false, has_plan = false;     // it holds unsaved grid / plan content
  std::string problem;                 // for Unreadable
};

// Looks at `<folder>/session.autosave.json` without changing anything.
AutosaveInfo inspectAutosave(const std::filesystem::path& folder);
// The recovered session (folder set to `folder`), with the autosaved grid and plan in memory and
// marked not on disk (the next save writes them); fails with IoError naming the bad file.
Session loadAutosave(const std::filesystem::path& folder);
// Removes the autosave and its grid files (no error when there is none).
void discardAutosave(const std::filesystem::path& folder);

}  // namespace mapstation::session
