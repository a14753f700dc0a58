#include "mapstation/session/initial_poses.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

#include "mapstation/io/error.hpp"
#include "mapstation/io/scan_poses_io.hpp"
#include "mapstation/io/text_reader.hpp"
#include "mapstation/io/trajectory_io.hpp"

namespace mapstation::session {
namespace {

using geometry::Pose3;

std::string lowercaseExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string timeText(double t) {
  std::ostringstream s;
  s.precision(17);
  s << t;
  return s.str();
}

// Pairs a list of poses (no names) with the scans by one of the positional rules.
ScanPoses pairByPosition(const std::filesystem::path& file, const std::vector<Pose3>& poses,
                         const std::vector<double>& times, const std::vector<std::filesystem::path>& scans,
                         const PoseMatchingOptions& options) {
  ScanPoses out;
  out.poses_in_file = poses.size();
  std::vector<std::size_t> index(scans.size());
  if (options.pose_index_from_name) {
    out.rule = "pose index = number in the file name";
    std::set<std::size_t> used;
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const auto number = numberInFileName(scans[i]);
      if (!number) io::fail(file, "scan '" + scans[i].filename().string() + "' has no number in its name to pick its pose");
      if (*number < 0 || static_cast<std::uint64_t>(*number) >= poses.size()) {
        io::fail(file, "scan '" + scans[i].filename().string() + "' asks for pose " + std::to_string(*number) +
                           " but the file has " + std::to_string(poses.size()) + " poses (0.." +
                           std::to_string(poses.size() ? poses.size() - 1 : 0) + ")");
      }
      index[i] = static_cast<std::size_t>(*number);
      if (!used.insert(index[i]).second) io::fail(file, "two scans ask for pose " + std::to_string(index[i]));
    }
  } else {
    const std::size_t first = options.first_pose.value_or(0);
    if (!options.first_pose && poses.size() != scans.size()) {
      io::fail(file, "has " + std::to_string(poses.size()) + " poses for " + std::to_string(scans.size()) +
                         " scans; say which pose the first scan takes (--first-pose N) or take the pose index from "
                         "the number in each scan's file name (--pose-index-from-name)");
    }
    if (first > poses.size() || scans.size() > poses.size() - first) {
      io::fail(file, "has " + std::to_string(poses.size()) + " poses; " + std::to_string(scans.size()) +
                         " scans from pose " + std::to_string(first) + " on need " +
                         std::to_string(first + scans.size()));
    }
    out.rule = options.first_pose ? "scan i takes pose " + std::to_string(first) + " + i" : "in order";
    for (std::size_t i = 0; i < scans.size(); ++i) index[i] = first + i;
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    out.poses.push_back(poses[index[i]]);
    if (!times.empty()) out.times.push_back(times[index[i]]);
  }
  return out;
}

// .reg/.mri/.mrp entries name their scans: pair by file name, as HDMapping does.
ScanPoses pairByName(const std::filesystem::path& file, const std::vector<io::ScanPose>& entries,
                     const std::vector<std::filesystem::path>& scans) {
  std::map<std::string, Pose3> by_name;
  for (const io::ScanPose& e : entries) {
    const std::string name = std::filesystem::path(e.file).filename().string();
    if (!by_name.emplace(name, e.pose).second) io::fail(file, "two poses for the file name '" + name + "'");
  }
  ScanPoses out;
  out.poses_in_file = entries.size();
  out.rule = "by file name";
  for (const auto& scan : scans) {
    const auto it = by_name.find(scan.filename().string());
    if (it == by_name.end()) io::fail(file, "no pose for scan '" + scan.filename().string() + "'");
    out.poses.push_back(it->second);
  }
  return out;
}

}  // namespace

std::optional<std::int64_t> numberInFileName(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  std::size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end == 0) return std::nullopt;
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (end - begin > 18) return std::nullopt;  // would not fit; no pose file is that long anyway
  return std::stoll(stem.substr(begin, end - begin));
}

ScanPoses posesForScans(const std::filesystem::path& pose_file, const std::vector<std::filesystem::path>& scans,
                        const PoseMatchingOptions& options) {
  if (options.first_pose && options.pose_index_from_name) {
    io::fail(pose_file, "choose one pairing rule: a first pose index or the number in the file name, not both");
  }
  const std::string ext = lowercaseExtension(pose_file);
  const bool positional_rule = options.first_pose || options.pose_index_from_name;
  if (ext == ".reg" || ext == ".mri" || ext == ".mrp") {
    const auto entries = io::readScanPoses(pose_file);
    if (!positional_rule) return pairByName(pose_file, entries, scans);
    std::vector<Pose3> poses;
    for (const auto& e : entries) poses.push_back(e.pose);
    return pairByPosition(pose_file, poses, {}, scans, options);
  }
  const io::TrajectoryFormat format = io::detectTrajectoryFormat(pose_file);
  const geometry::Trajectory trajectory = io::readTrajectory(pose_file, format);
  std::vector<Pose3> poses;
  std::vector<double> times;
  for (const auto& p : trajectory) {
    poses.push_back(p.pose);
    // KITTI has no times (readTrajectory numbers the lines); the others carry real ones.
    if (format != io::TrajectoryFormat::Kitti) times.push_back(p.t);
  }
  ScanPoses out = pairByPosition(pose_file, poses, times, scans, options);
  out.rule += std::string(" (") + io::trajectoryFormatName(format) + ")";
  return out;
}

std::vector<double> readScanTimestamps(const std::filesystem::path& file, std::size_t expected_count) {
  io::TextReader reader(file);
  std::vector<double> times;
  std::string line;
  while (reader.next(line)) {
    if (io::isBlankOrComment(line)) continue;
    const auto tokens = io::splitTokens(line);
    if (tokens.size() != 1) reader.fail("expected one timestamp a line, got " + std::to_string(tokens.size()) + " values");
    times.push_back(reader.toDouble(tokens[0], "timestamp"));
  }
  if (times.size() != expected_count) {
    io::fail(file, "has " + std::to_string(times.size()) + " timestamps for " + std::to_string(expected_count) + " scans");
  }
  return times;
}

std::optional<Pose3> interpolatePose(const geometry::Trajectory& trajectory, double t) {
  if (trajectory.empty() || t < trajectory.front().t || t > trajectory.back().t) return std::nullopt;
  const auto upper = std::upper_bound(trajectory.begin(), trajectory.end(), t,
                                      [](double value, const geometry::StampedPose& p) { return value < p.t; });
  if (upper == trajectory.end()) return trajectory.back().pose;  // t == back().t
  const auto lower = upper - 1;
  const double alpha = (t - lower->t) / (upper->t - lower->t);
  const Eigen::Quaterniond qa(lower->pose.linear()), qb(upper->pose.linear());
  const Eigen::Vector3d translation =
      (1.0 - alpha) * lower->pose.translation() + alpha * upper->pose.translation();
  return geometry::makePose(qa.slerp(alpha, qb).normalized().toRotationMatrix(), translation);
}

ScanPoses posesFromTrajectory(const std::filesystem::path& trajectory_file, const std::vector<double>& times) {
  const io::TrajectoryFormat format = io::detectTrajectoryFormat(trajectory_file);
  if (format == io::TrajectoryFormat::Kitti) {
    io::fail(trajectory_file, "a KITTI trajectory has no timestamps to interpolate at; give it with --poses (one pose per scan)");
  }
  const geometry::Trajectory trajectory = io::readTrajectory(trajectory_file, format);
  if (trajectory.size() < 2) io::fail(trajectory_file, "needs at least 2 poses to interpolate");
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    if (!(trajectory[i].t > trajectory[i - 1].t)) {
      io::fail(trajectory_file, "times must increase: pose " + std::to_string(i) + " at t=" + timeText(trajectory[i].t) +
                                    " is not after t=" + timeText(trajectory[i - 1].t));
    }
  }
  ScanPoses out;
  out.poses_in_file = trajectory.size();
  out.rule = std::string("interpolated at the scan times (") + io::trajectoryFormatName(format) + ")";
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto pose = interpolatePose(trajectory, times[i]);
    if (!pose) {
      io::fail(trajectory_file, "scan " + std::to_string(i) + " at t=" + timeText(times[i]) + " is outside the trajectory [" +
                                    timeText(trajectory.front().t) + ", " + timeText(trajectory.back().t) + "]");
    }
    out.poses.push_back(*pose);
  }
  out.times = times;
  return out;
}

}  // namespace mapstation::session
