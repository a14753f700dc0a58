#include "mapstation/io/scan_poses_io.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"
#include "text_format_support.hpp"

namespace mapstation::io {
namespace {

// The smallest possible entry: a one-character name and four rows like "0 0 0 1", each on its
// own line. A count needing more bytes than the file has is refused before anything is reserved.
constexpr std::uint64_t kMinBytesPerEntry = 2 + 4 * 8 - 1;

// HDMapping and RESSO write `count`, then per scan: the file name on its own line, the rows of
// the 4x4 matrix one per line (the last "0 0 0 1"). Blank lines between records are tolerated.
class ScanPoseParser {
 public:
  explicit ScanPoseParser(const std::filesystem::path& file) : reader_(file) {}

  std::vector<ScanPose> parse() {
    const std::int64_t count = readCount();
    std::vector<ScanPose> poses;
    poses.reserve(static_cast<std::size_t>(count));
    for (std::int64_t i = 0; i < count; ++i) poses.push_back(readEntry(i, count));
    std::string line;
    if (nextNonBlank(line)) {
      reader_.fail("unexpected content after the " + std::to_string(count) +
                   " scans announced on line " + std::to_string(count_line_) +
                   " (is the count too small?)");
    }
    return poses;
  }

 private:
  bool nextNonBlank(std::string& line) {
    while (reader_.next(line)) {
      if (!trim(line).empty()) return true;
    }
    return false;
  }

  std::int64_t readCount() {
    std::string line;
    if (!nextNonBlank(line)) fail(reader_.path(), "file is empty (expected the number of scans)");
    count_line_ = reader_.lineNumber();
    const auto tokens = splitTokens(line);
    if (tokens.size() != 1) {
      reader_.fail("expected the number of scans alone on the first line, got " +
                   std::to_string(tokens.size()) + " fields");
    }
    const std::int64_t count = reader_.toInt(tokens[0], "scan count");
    if (count < 0) reader_.fail("scan count " + std::to_string(count) + " is negative");
    try {
      checkCountFits(reader_.path(), static_cast<std::uint64_t>(count), kMinBytesPerEntry,
                     fileSizeOrFail(reader_.path()), "scan count");
    } catch (const IoError& e) {
      reader_.fail(e.problem());  // the same message, plus the line of the count
    }
    return count;
  }

  [[noreturn]] void failShort(std::int64_t index, std::int64_t count) const {
    failAtLine(reader_.path(), reader_.lineNumber(),
               "file ends inside scan " + std::to_string(index + 1) + " of the " +
                   std::to_string(count) + " announced on line " + std::to_string(count_line_));
  }

  ScanPose readEntry(std::int64_t index, std::int64_t count) {
    std::string line;
    if (!nextNonBlank(line)) failShort(index, count);
    ScanPose entry;
    entry.file = std::string(trim(line));
    const auto name_tokens = splitTokens(line);
    if (name_tokens.size() == 4 && std::all_of(name_tokens.begin(), name_tokens.end(), detail::looksNumeric)) {
      reader_.fail("expected the file name of scan " + std::to_string(index + 1) +
                   ", got a matrix row (short matrix above, or a count larger than the entries?)");
    }
    const std::size_t name_line = reader_.lineNumber();

    static const char* const kNames[4][4] = {{"m00", "m01", "m02", "m03"},
                                             {"m10", "m11", "m12", "m13"},
                                             {"m20", "m21", "m22", "m23"},
                                             {"m30", "m31", "m32", "m33"}};
    Eigen::Matrix4d M;
    std::size_t first_row_line = 0;
    for (int r = 0; r < 4; ++r) {
      if (!nextNonBlank(line)) failShort(index, count);
      if (r == 0) first_row_line = reader_.lineNumber();
      const auto tokens = splitTokens(line);
      if (tokens.size() != 4) {
        reader_.fail("expected 4 numbers in row " + std::to_string(r + 1) + " of the matrix of '" +
                     entry.file + "' (line " + std::to_string(name_line) + "), got " +
                     std::to_string(tokens.size()));
      }
      double v[4];
      detail::parseNumbers(reader_, tokens, 0, 4, kNames[r], v);
      M.row(r) << v[0], v[1], v[2], v[3];
    }
    // Printed with 6 digits the last row is still exactly "0 0 0 1"; anything else is a
    // projective matrix or a shifted record, not a pose.
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
      reader_.fail("last matrix row of '" + entry.file + "' must be 0 0 0 1");
    }
    const Eigen::Matrix3d R =
        detail::rotationFromRoundedMatrix(reader_.path(), first_row_line, M.topLeftCorner<3, 3>());
    entry.pose = geometry::makePose(R, M.block<3, 1>(0, 3));
    return entry;
  }

  TextReader reader_;
  std::size_t count_line_ = 0;
};

}  // namespace

std::vector<ScanPose> readScanPoses(const std::filesystem::path& file) { return ScanPoseParser(file).parse(); }

void writeScanPoses(const std::filesystem::path& file, const std::vector<ScanPose>& poses) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string& name = poses[i].file;
    const std::string which = "scan " + std::to_string(i) + " ('" + name + "')";
    // The name takes a whole line and is trimmed on reading: it must survive that unchanged.
    if (name.empty() || name.find_first_of("\r\n") != std::string::npos || trim(name).size() != name.size()) {
      fail(file, which + ": a scan file name must be non-empty, on one line, without leading or "
                         "trailing blanks; nothing was written");
    }
    detail::checkFinitePose(file, poses[i].pose, which);
  }
  std::string out = std::to_string(poses.size()) + "\n";
  out.reserve(poses.size() * 320 + 16);
  for (const auto& entry : poses) {
    out += entry.file;
    out += '\n';
    const Eigen::Matrix4d M = entry.pose.matrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        if (c) out += ' ';
        detail::appendNumber(out, M(r, c));
      }
      out += '\n';
    }
    out += "0 0 0 1\n";
  }
  writeFileAtomically(file, out);
}

}  // namespace mapstation::io
