#pragma once
// Crash-safe replacement of a file: write to `<file>.tmp`, fsync, rename over `<file>`, fsync
// the folder. A failure at any point leaves the old file untouched and throws IoError.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace mapstation::io {

// `write` fills the stream; the stream's state is checked after it returns.
void writeFileAtomically(const std::filesystem::path& file,
                         const std::function<void(std::ostream&)>& write);
void writeFileAtomically(const std::filesystem::path& file, const std::string& content);

}  // namespace mapstation::io

namespace mapstation::io {

// For writers that must write to a path themselves (PCL): the temporary path to write to,
// and the commit that fsyncs it and renames it over `file`.
std::filesystem::path temporaryPathFor(const std::filesystem::path& file);
// Writes and fsyncs `content` to `path` (created or truncated) without renaming; the file is
// removed again on failure. For saves that must do more (e.g. a backup) before the rename.
void writeAndSync(const std::filesystem::path& path, const std::string& content);
void commitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& file);

}  // namespace mapstation::io
