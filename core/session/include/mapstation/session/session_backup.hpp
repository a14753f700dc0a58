#pragma once
// session.json.bak, the copy of the previous session.json every save keeps (session_store.cpp):
// when session.json itself is corrupt (a torn copy, a bad hand edit) the backup is often fine.
// Nothing here writes: opening the backup takes its content as an unsaved session of the folder,
// and only the operator's save replaces session.json (the corrupt file then becomes the .bak).
#include <cstdint>
#include <filesystem>
#include <string>

#include "mapstation/session/session.hpp"

namespace mapstation::session {


struct BackupInfo {
  std::filesystem::path file;  // <folder>/session.json.bak
  bool exists = false;
  bool readable = false;       // loads as a session
  std::string problem;         // why not, when it exists and does not load
  std::size_t scan_count = 0, loop_count = 0;
  std::int64_t written_unix_ms = 0;  // the file's modification time
};

// `folder_or_file`: a session folder or its session.json. Changes nothing.
BackupInfo inspectBackup(const std::filesystem::path& folder_or_file);

// "2024-05-01 14:03:59" in the local time zone: when a backup or an autosave was written.
std::string localTimeText(std::int64_t unix_ms);
// The backup as the session of its folder (Session::folder is the folder, so a save writes
// session.json there). IoError naming the backup when it does not load.
Session loadBackup(const std::filesystem::path& folder_or_file);
// `message` (a failed loadSession of `folder_or_file`) with a sentence about the backup when one
// loads: "...; its backup session.json.bak can be read (600 scans, saved 2026-12-24 10:00:00):
// open the folder in the GUI (`mapstation FOLDER`) to take it, or copy it over session.json".
// `message` unchanged otherwise.
std::string withBackupHint(const std::string& message, const std::filesystem::path& folder_or_file);

}  // namespace mapstation::session
