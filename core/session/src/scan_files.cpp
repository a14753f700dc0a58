#include "mapstation/session/scan_files.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>

#include "mapstation/io/error.hpp"
#include "mapstation/io/point_cloud_io.hpp"

namespace mapstation::session {
namespace {

bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

bool hasWildcard(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// True for the extensions io reads.
bool isCloudFile(const std::filesystem::path& file) {
  const std::string ext = lowercase(file.extension().string());
  return ext == ".pcd" || ext == ".ply" || ext == ".las" || ext == ".laz" || ext == ".bin";
}

}  // namespace

bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  int leading_zeros_tie = 0;  // first equal-valued run written differently: fewer zeros first
  while (i < a.size() && j < b.size()) {
    if (isDigit(a[i]) && isDigit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && isDigit(a[ie])) ++ie;
      while (je < b.size() && isDigit(b[je])) ++je;
      // Compare values without converting (runs may be longer than any integer type).
      std::size_t ia = i, jb = j;
      while (ia + 1 < ie && a[ia] == '0') ++ia;
      while (jb + 1 < je && b[jb] == '0') ++jb;
      const std::size_t la = ie - ia, lb = je - jb;
      if (la != lb) return la < lb;
      const int c = a.compare(ia, la, b, jb, lb);
      if (c != 0) return c < 0;
      if (leading_zeros_tie == 0 && ie - i != je - j) leading_zeros_tie = ie - i < je - j ? -1 : 1;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
    ++i;
    ++j;
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  if (leading_zeros_tie != 0) return leading_zeros_tie < 0;
  return false;  // identical
}

ScanFileMatch expandScanPattern(const std::string& pattern) {
  namespace fs = std::filesystem;
  std::error_code ec;
  ScanFileMatch match;
  const fs::path p(pattern);
  std::vector<fs::path> candidates;
  if (!hasWildcard(p.filename().string()) && fs::is_directory(p, ec)) {
    for (const auto& entry : fs::directory_iterator(p, ec)) candidates.push_back(entry.path());
    if (ec) io::fail(p, "cannot list the folder: " + ec.message());
  } else if (!hasWildcard(p.filename().string())) {
    if (!fs::is_regular_file(p, ec)) io::fail(p, "no such scan file or folder");
    candidates.push_back(p);
  } else {
    const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (hasWildcard(folder.string())) io::fail(p, "wildcards are supported in the file name only, not in folders");
    if (!fs::is_directory(folder, ec)) io::fail(folder, "the folder of the scan pattern does not exist");
    const std::string name_pattern = p.filename().string();
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      if (::fnmatch(name_pattern.c_str(), entry.path().filename().c_str(), FNM_PERIOD) == 0) {
        candidates.push_back(entry.path());
      }
    }
    if (ec) io::fail(folder, "cannot list the folder: " + ec.message());
  }
  for (const fs::path& file : candidates) {
    if (!fs::is_regular_file(file, ec)) continue;  // sub-folders of a listed folder
    if (isCloudFile(file)) match.files.push_back(file);
    else ++match.skipped;
  }
  if (match.files.empty()) {
    io::fail(p, match.skipped ? "no point-cloud files (.pcd .ply .las .bin) among the " + std::to_string(match.skipped) +
                                    " matching files"
                              : std::string("no files match"));
  }
  std::sort(match.files.begin(), match.files.end(),
            [](const fs::path& a, const fs::path& b) { return naturalLess(a.string(), b.string()); });
  return match;
}

}  // namespace mapstation::session
