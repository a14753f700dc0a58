// Looking at and opening session.json.bak (see session_backup.hpp).
#include "mapstation/session/session_backup.hpp"

#include <chrono>
#include <ctime>
#include <system_error>

namespace mapstation::session {
namespace {

std::filesystem::path folderOf(const std::filesystem::path& folder_or_file) {
  std::error_code ec;
  if (std::filesystem::is_directory(folder_or_file, ec)) return folder_or_file;
  const auto parent = folder_or_file.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace

std::string localTimeText(std::int64_t unix_ms) {
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  localtime_r(&t, &tm);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &tm);
  return text;
}

BackupInfo inspectBackup(const std::filesystem::path& folder_or_file) {
  BackupInfo info;
  const std::filesystem::path folder = folderOf(folder_or_file);
  info.file = folder / kSessionBackupFileName;
  std::error_code ec;
  info.exists = std::filesystem::is_regular_file(info.file, ec);
  if (!info.exists) return info;
  const auto mtime = std::filesystem::last_write_time(info.file, ec);
  if (!ec) {
    // file_clock -> system_clock: the offset between the two clocks now.
    const auto now_file = std::filesystem::file_time_type::clock::now();
    const auto now_sys = std::chrono::system_clock::now();
    const auto sys = now_sys + std::chrono::duration_cast<std::chrono::system_clock::duration>(mtime - now_file);
    info.written_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(sys.time_since_epoch()).count();
  }
  try {
    const Session s = loadSession(info.file);
    info.readable = true;
    info.scan_count = s.scans.size();
    info.loop_count = s.loop_closures.size();
  } catch (const std::exception& e) {
    info.problem = e.what();
  }
  return info;
}

Session loadBackup(const std::filesystem::path& folder_or_file) {
  const std::filesystem::path folder = folderOf(folder_or_file);
  Session s = loadSession(folder / kSessionBackupFileName);
  s.folder = folder;
  return s;
}

std::string withBackupHint(const std::string& message, const std::filesystem::path& folder_or_file) {
  const BackupInfo info = inspectBackup(folder_or_file);
  if (!info.readable) return message;
  const std::filesystem::path folder = folderOf(folder_or_file);
  return message + "; its backup " + info.file.string() + " can be read (" + std::to_string(info.scan_count) +
         " scans, saved " + localTimeText(info.written_unix_ms) + "): open the folder in the GUI (`mapstation " +
         folder.string() + "`) to take it, or copy it over " + kSessionFileName;
}

}  // namespace mapstation::session
