// Loading and crash-safe saving of session.json with the grid and plan files it names.
//
// Save order: (1) every new file (the grid's image, YAML and mask, the plan's CSV and JSON when
// they changed in memory, then session.json) goes to `<file>.tmp` and is fsynced; (2) the current
// session.json is copied to session.json.bak (itself through a temporary and a rename); (3) the
// temporaries are renamed over their files, session.json last, and the folder fsynced. A failure
// in (1) or (2) removes the temporaries and leaves every file untouched; each rename in (3) is
// atomic, so session.json is always either the old or the new complete file.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "json_fields.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::session {
namespace {

std::filesystem::path absoluteNormal(const std::filesystem::path& p) {
  auto a = std::filesystem::absolute(p).lexically_normal();
  if (!a.has_filename() && a.has_parent_path()) a = a.parent_path();  // "a/b/" -> "a/b"
  return a;
}

// A relative path valid from `from` rewritten to be valid from `to` (absolute paths unchanged).
std::string rebase(const std::string& relative, const std::filesystem::path& from, const std::filesystem::path& to) {
  if (relative.empty() || std::filesystem::path(relative).is_absolute()) return relative;
  return pathRelativeTo(from / relative, to);
}

// The grid and plan held in memory are written into the new folder under their own names; what
// stays on disk only is rebased so it keeps naming the same files.
void rebasePaths(Session& s, const std::filesystem::path& from, const std::filesystem::path& to) {
  for (Scan& scan : s.scans) scan.file = rebase(scan.file, from, to);
  s.imu_file = rebase(s.imu_file, from, to);
  if (!s.grid_data) s.grid_map = rebase(s.grid_map, from, to);
  if (!s.plan_data) s.plan = rebase(s.plan, from, to);
}

struct Staged {
  std::filesystem::path temporary, file;
};

void removeStaged(const std::vector<Staged>& staged) {
  for (const Staged& s : staged) ::unlink(s.temporary.c_str());
}

}  // namespace

Session loadSession(const std::filesystem::path& folder_or_file) {
  std::error_code ec;
  const bool is_folder = std::filesystem::is_directory(folder_or_file, ec);
  const std::filesystem::path file = is_folder ? folder_or_file / kSessionFileName : folder_or_file;
  Session s = sessionFromJson(detail::parseJsonFile(file, kMaxJsonDepth), file);
  s.folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  s.on_disk.grid_map = s.grid_map;
  s.on_disk.plan = s.plan;
  return s;
}

void saveSession(Session& session, const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / kSessionFileName;
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) io::fail(file, "the session folder does not exist");

  Session to_write = session;
  const bool moving = !session.folder.empty() && absoluteNormal(session.folder) != absoluteNormal(folder);
  if (moving) rebasePaths(to_write, absoluteNormal(session.folder), absoluteNormal(folder));
  const std::string content = toJson(to_write).dump(2) + "\n";

  // (1) Every file to its temporary; nothing is renamed until all are written.
  std::vector<io::GridMapFile> files = unsavedPartFiles(session, folder);
  files.push_back({file, content});
  std::vector<Staged> staged;
  try {
    for (const io::GridMapFile& f : files) {
      std::filesystem::create_directories(f.path.parent_path());
      const Staged s{io::temporaryPathFor(f.path), f.path};
      io::writeAndSync(s.temporary, f.bytes);
      staged.push_back(s);
    }
  } catch (const std::filesystem::filesystem_error& e) {
    removeStaged(staged);
    io::fail(e.path1(), std::string("cannot create the folder: ") + e.code().message());
  } catch (...) {
    removeStaged(staged);
    throw;
  }
  std::size_t committed = 0;
  try {
    // (2) The backup of the previous session.json.
    if (std::filesystem::is_regular_file(file, ec)) {
      const auto backup = folder / kSessionBackupFileName;
      const auto backup_temporary = io::temporaryPathFor(backup);
      io::writeAndSync(backup_temporary, io::readWholeFile(file));
      io::commitTemporary(backup_temporary, backup);
    }
    // (3) The renames, session.json last.
    for (const Staged& s : staged) {
      io::commitTemporary(s.temporary, s.file);
      ++committed;
    }
  } catch (...) {
    removeStaged(std::vector<Staged>(staged.begin() + static_cast<std::ptrdiff_t>(committed), staged.end()));
    throw;
  }
  if (moving) {
    session.scans = std::move(to_write.scans);
    session.imu_file = to_write.imu_file;
    session.grid_map = to_write.grid_map;
    session.plan = to_write.plan;
  }
  session.on_disk.grid_revision = session.revisions.grid;
  session.on_disk.plan_revision = session.revisions.plan;
  session.on_disk.grid_map = session.grid_map;
  session.on_disk.plan = session.plan;
  session.folder = folder;
}

bool existingSessionMayBeReplaced(const std::filesystem::path& folder, bool force) {
  const std::filesystem::path file = folder / kSessionFileName;
  std::error_code ec;
  const bool exists = std::filesystem::exists(file, ec);
  if (exists && !force) io::fail(file, "a session already exists here (use --force to replace it)");
  return exists;
}

void saveSession(Session& session) {
  if (session.folder.empty()) io::fail(kSessionFileName, "the session has no folder yet; save it into a folder first");
  saveSession(session, session.folder);
}

}  // namespace mapstation::session
