#include "mapstation/io/trajectory_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"
#include "text_format_support.hpp"

namespace mapstation::io {
namespace {

constexpr double kNanosecondsPerSecond = 1e9;
constexpr const char* kLioFirstColumn = "timestamp_nanoseconds";
const char* const kMatrixNames[12] = {"r00", "r01", "r02", "t0", "r10", "r11",
                                      "r12", "t1",  "r20", "r21", "r22", "t2"};

// Row-major 3x4 [R|t] as KITTI and HDMapping print it.
geometry::Pose3 poseFromRowMajor(const std::filesystem::path& file, std::size_t line, const double* v) {
  Eigen::Matrix3d R;
  R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  return geometry::makePose(detail::rotationFromRoundedMatrix(file, line, R), {v[3], v[7], v[11]});
}

void appendRowMajor(std::string& out, const geometry::Pose3& pose, char separator) {
  const Eigen::Matrix4d M = pose.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (r + c > 0) out += separator;
      detail::appendNumber(out, M(r, c));
    }
  }
}

// BALM rows end with a comma; the empty field after it is not a column.
std::vector<std::string_view> balmFields(std::string_view line) {
  auto fields = splitFields(trim(line), ',');
  if (fields.size() > 1 && fields.back().empty()) fields.pop_back();
  return fields;
}

geometry::Trajectory readTum(TextReader& reader) {
  static const char* const kNames[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  geometry::Trajectory trajectory;
  std::string line;
  while (reader.next(line)) {
    if (isBlankOrComment(line)) continue;
    const auto tokens = splitTokens(line);
    if (tokens.size() != 8) {
      reader.fail("expected 8 columns (t x y z qx qy qz qw), got " + std::to_string(tokens.size()));
    }
    double v[8];
    detail::parseNumbers(reader, tokens, 0, 8, kNames, v);
    const auto q = detail::normalizedQuaternionOrFail(reader.path(), reader.lineNumber(), v[4], v[5], v[6], v[7]);
    trajectory.push_back({v[0], geometry::poseFromQuaternion({v[1], v[2], v[3]}, q)});
  }
  return trajectory;
}

geometry::Trajectory readKitti(TextReader& reader) {
  geometry::Trajectory trajectory;
  std::string line;
  while (reader.next(line)) {
    if (isBlankOrComment(line)) continue;
    const auto tokens = splitTokens(line);
    if (tokens.size() != 12) {
      reader.fail("expected 12 numbers (row-major 3x4 [R|t]), got " + std::to_string(tokens.size()));
    }
    double v[12];
    detail::parseNumbers(reader, tokens, 0, 12, kMatrixNames, v);
    // KITTI files carry no time: the pose index stands in until applyTimestamps.
    const double t = static_cast<double>(trajectory.size());
    trajectory.push_back({t, poseFromRowMajor(reader.path(), reader.lineNumber(), v)});
  }
  return trajectory;
}

geometry::Trajectory readHdmappingLio(TextReader& reader) {
  std::string line;
  while (reader.next(line) && trim(line).empty()) {
  }
  const auto header = splitTokens(line);
  if (header.empty() || header[0] != kLioFirstColumn) {
    reader.fail(std::string("expected the HDMapping LIO header starting with '") + kLioFirstColumn + "'");
  }
  const std::size_t columns = header.size();
  if (columns != 13 && columns != 14 && columns != 17) {
    reader.fail("HDMapping LIO header has " + std::to_string(columns) +
                " columns; expected 13, 14 or 17 (timestamp, 12 pose entries, "
                "[timestampUnix, [om fi ka]])");
  }
  geometry::Trajectory trajectory;
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    const auto tokens = splitTokens(line);
    if (tokens.size() != columns) {
      reader.fail("expected " + std::to_string(columns) + " columns as in the header, got " +
                  std::to_string(tokens.size()));
    }
    const double ns = reader.toDouble(tokens[0], kLioFirstColumn);
    double v[12];
    detail::parseNumbers(reader, tokens, 1, 12, kMatrixNames, v);
    // The remaining columns (unix time, IMU angles) are checked to be numbers but not kept.
    for (std::size_t i = 13; i < columns; ++i) reader.toDouble(tokens[i], "trailing LIO column");
    trajectory.push_back({ns / kNanosecondsPerSecond, poseFromRowMajor(reader.path(), reader.lineNumber(), v)});
  }
  return trajectory;
}

geometry::Trajectory readBalm(TextReader& reader) {
  static const char* const kRowNames[4][4] = {{"r00", "r01", "r02", "t0"},
                                              {"r10", "r11", "r12", "t1"},
                                              {"r20", "r21", "r22", "t2"},
                                              {"row 4 x", "row 4 y", "row 4 z", "timestamp"}};
  geometry::Trajectory trajectory;
  std::string line;
  double rows[4][4];
  int row = 0;
  std::size_t first_line = 0;
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    if (row == 0) first_line = reader.lineNumber();
    const auto fields = balmFields(line);
    if (fields.size() != 4) {
      reader.fail("expected 4 comma-separated numbers (BALM pose row " + std::to_string(row + 1) +
                  "), got " + std::to_string(fields.size()));
    }
    detail::parseNumbers(reader, fields, 0, 4, kRowNames[row], rows[row]);
    if (++row < 4) continue;
    row = 0;
    if (rows[3][0] != 0.0 || rows[3][1] != 0.0 || rows[3][2] != 0.0) {
      reader.fail("BALM pose row 4 must be 0,0,0,timestamp");
    }
    const double v[12] = {rows[0][0], rows[0][1], rows[0][2], rows[0][3], rows[1][0], rows[1][1],
                          rows[1][2], rows[1][3], rows[2][0], rows[2][1], rows[2][2], rows[2][3]};
    trajectory.push_back({rows[3][3], poseFromRowMajor(reader.path(), first_line, v)});
  }
  if (row != 0) {
    failAtLine(reader.path(), reader.lineNumber(),
               "truncated BALM pose: the file ends after " + std::to_string(row) +
                   " of the 4 rows of the pose starting at line " + std::to_string(first_line));
  }
  return trajectory;
}

void appendTum(std::string& out, const geometry::StampedPose& p) {
  const Eigen::Quaterniond q = geometry::quaternionFromRotation(p.pose.linear());
  const double v[8] = {p.t, p.pose.translation().x(), p.pose.translation().y(), p.pose.translation().z(),
                       q.x(), q.y(), q.z(), q.w()};
  for (int i = 0; i < 8; ++i) {
    if (i) out += ' ';
    detail::appendNumber(out, v[i]);
  }
  out += '\n';
}

}  // namespace

TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& file) {
  TextReader reader(file);
  std::string line;
  while (reader.next(line)) {
    if (isBlankOrComment(line)) continue;
    const auto tokens = splitTokens(line);
    if (tokens[0] == kLioFirstColumn) return TrajectoryFormat::HdmappingLio;
    if (line.find(',') != std::string::npos) {
      const auto fields = balmFields(line);
      if (fields.size() == 4 && std::all_of(fields.begin(), fields.end(), detail::looksNumeric)) {
        return TrajectoryFormat::Balm;
      }
    } else if (std::all_of(tokens.begin(), tokens.end(), detail::looksNumeric)) {
      if (tokens.size() == 8) return TrajectoryFormat::Tum;
      if (tokens.size() == 12) return TrajectoryFormat::Kitti;
    }
    reader.fail("cannot tell the trajectory format from this line: expected 8 numbers (TUM), 12 "
                "(KITTI), an HDMapping LIO header or 4 comma-separated numbers (BALM); got " +
                std::to_string(tokens.size()) + " blank-separated field(s)");
  }
  fail(file, "no trajectory data (the file is empty or only has comments)");
}

const char* trajectoryFormatName(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::Tum: return "tum";
    case TrajectoryFormat::Kitti: return "kitti";
    case TrajectoryFormat::HdmappingLio: return "hdmapping-lio";
    case TrajectoryFormat::Balm: return "balm";
  }
  return "unknown";
}

std::optional<TrajectoryFormat> trajectoryFormatFromName(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "tum") return TrajectoryFormat::Tum;
  if (lower == "kitti") return TrajectoryFormat::Kitti;
  if (lower == "hdmapping-lio" || lower == "lio" || lower == "hdmapping") return TrajectoryFormat::HdmappingLio;
  if (lower == "balm") return TrajectoryFormat::Balm;
  return std::nullopt;
}

geometry::Trajectory readTrajectory(const std::filesystem::path& file,
                                    std::optional<TrajectoryFormat> format) {
  const TrajectoryFormat chosen = format ? *format : detectTrajectoryFormat(file);
  TextReader reader(file);
  switch (chosen) {
    case TrajectoryFormat::Tum: return readTum(reader);
    case TrajectoryFormat::Kitti: return readKitti(reader);
    case TrajectoryFormat::HdmappingLio: return readHdmappingLio(reader);
    case TrajectoryFormat::Balm: return readBalm(reader);
  }
  fail(file, "unknown trajectory format");
}

geometry::Trajectory readBalmPoses(const std::filesystem::path& file) {
  return readTrajectory(file, TrajectoryFormat::Balm);
}

void applyTimestamps(geometry::Trajectory& trajectory, const std::filesystem::path& times_file) {
  TextReader reader(times_file);
  std::vector<double> times;
  times.reserve(trajectory.size());
  std::string line;
  while (reader.next(line)) {
    if (isBlankOrComment(line)) continue;
    const auto tokens = splitTokens(line);
    if (tokens.size() != 1) reader.fail("expected one timestamp per line, got " + std::to_string(tokens.size()) + " fields");
    const double t = reader.toDouble(tokens[0], "timestamp");
    if (!times.empty() && t < times.back()) reader.fail("timestamp goes backwards");
    times.push_back(t);
  }
  if (times.size() != trajectory.size()) {
    fail(times_file, "has " + std::to_string(times.size()) + " timestamps but the trajectory has " +
                         std::to_string(trajectory.size()) + " poses");
  }
  for (std::size_t i = 0; i < times.size(); ++i) trajectory[i].t = times[i];
}

void writeTrajectory(const std::filesystem::path& file, const geometry::Trajectory& trajectory,
                     TrajectoryFormat format) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    detail::checkFinitePose(file, trajectory[i].pose, "pose " + std::to_string(i));
    if (!std::isfinite(trajectory[i].t)) fail(file, "pose " + std::to_string(i) + " has a non-finite time; nothing was written");
  }
  std::string out;
  out.reserve(trajectory.size() * 300 + 256);
  switch (format) {
    case TrajectoryFormat::Tum:
      out += "# t x y z qx qy qz qw\n";
      for (const auto& p : trajectory) appendTum(out, p);
      break;
    case TrajectoryFormat::Kitti:
      // KITTI has no comment syntax and no time column; times go in a separate file.
      for (const auto& p : trajectory) {
        appendRowMajor(out, p.pose, ' ');
        out += '\n';
      }
      break;
    case TrajectoryFormat::HdmappingLio:
      out += "timestamp_nanoseconds pose00 pose01 pose02 pose03 pose10 pose11 pose12 pose13 pose20 "
             "pose21 pose22 pose23 timestampUnix_nanoseconds\n";
      for (const auto& p : trajectory) {
        detail::appendFixed(out, p.t * kNanosecondsPerSecond);
        out += ' ';
        appendRowMajor(out, p.pose, ' ');
        out += " 0\n";  // no separate unix clock is known; HDMapping reads 0 as "not available"
      }
      break;
    case TrajectoryFormat::Balm:
      for (const auto& p : trajectory) {
        const Eigen::Matrix4d M = p.pose.matrix();
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 4; ++c) {
            detail::appendNumber(out, M(r, c));
            out += ',';
          }
          out += '\n';
        }
        out += "0,0,0,";
        detail::appendNumber(out, p.t);
        out += ",\n";
      }
      break;
  }
  writeFileAtomically(file, out);
}

}  // namespace mapstation::io
