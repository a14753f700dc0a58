#pragma once
// Finding the scan files of a new session: a quoted glob pattern such as 'DIR/*.pcd' expanded by
// us (so it works the same from a shell, a script or the GUI), in natural order.
#include <filesystem>
#include <string>
#include <vector>

namespace mapstation::session {

// Natural order: runs of digits compare by their value, so "scan9" < "scan10" (and "a2" < "a02"
// < "a10": of equal values, the one with fewer leading zeros comes first).
bool naturalLess(const std::string& a, const std::string& b);

struct ScanFileMatch {
  std::vector<std::filesystem::path> files;  // readable cloud files, natural order
  std::size_t skipped = 0;                   // matches that are not cloud files (e.g. a README)
};

// `pattern` is a file, a folder (all its cloud files) or a path whose file-name part holds
// wildcards (* ? [...], as fnmatch; hidden files are not matched by a leading wildcard).
// Wildcards in the folder part are refused. Matches with a cloud extension (.pcd .ply .las .laz
// .bin, any case) are kept, other files are skipped.
// Fails (IoError naming the pattern) when the folder does not exist or nothing matches.
ScanFileMatch expandScanPattern(const std::string& pattern);

}  // namespace mapstation::session
