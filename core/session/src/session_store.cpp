// Loading and crash-safe saving of session.json.
//
// Save order: (1) the new content goes to session.json.tmp and is fsynced; (2) the current
// session.json is copied to session.json.bak (itself through a temporary and a rename); (3) the
// temporary is renamed over session.json and the folder fsynced. A failure in (1) or (2) leaves
// session.json untouched; the rename in (3) is atomic, so at every instant session.json is either
// the old or the new complete file.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "json_fields.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/session.hpp"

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

void rebasePaths(Session& s, const std::filesystem::path& from, const std::filesystem::path& to) {
  for (Scan& scan : s.scans) scan.file = rebase(scan.file, from, to);
  s.imu_file = rebase(s.imu_file, from, to);
  s.grid_map = rebase(s.grid_map, from, to);
  s.plan = rebase(s.plan, from, to);
}

}  // namespace

Session loadSession(const std::filesystem::path& folder_or_file) {
  std::error_code ec;
  const bool is_folder = std::filesystem::is_directory(folder_or_file, ec);
  const std::filesystem::path file = is_folder ? folder_or_file / kSessionFileName : folder_or_file;
  Session s = sessionFromJson(detail::parseJsonFile(file, kMaxJsonDepth), file);
  s.folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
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

  const auto temporary = io::temporaryPathFor(file);
  io::writeAndSync(temporary, content);
  try {
    if (std::filesystem::is_regular_file(file, ec)) {
      const auto backup = folder / kSessionBackupFileName;
      const auto backup_temporary = io::temporaryPathFor(backup);
      io::writeAndSync(backup_temporary, io::readWholeFile(file));
      io::commitTemporary(backup_temporary, backup);
    }
    io::commitTemporary(temporary, file);
  } catch (...) {
    ::unlink(temporary.c_str());
    throw;
  }
  if (moving) {
    session.scans = std::move(to_write.scans);
    session.imu_file = to_write.imu_file;
    session.grid_map = to_write.grid_map;
    session.plan = to_write.plan;
  }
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
