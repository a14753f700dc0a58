#include "mapstation/session/new_session.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/session/scan_files.hpp"

namespace mapstation::session {
namespace {

std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) io::fail(file, "cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) io::fail(file, "read failed");
  return bytes;
}

std::string extensionsSummary(const std::vector<Scan>& scans) {
  std::map<std::string, std::size_t> counts;
  for (const Scan& s : scans) ++counts[std::filesystem::path(s.file).extension().string()];
  std::string out;
  for (const auto& [ext, n] : counts) {
    if (!out.empty()) out += ", ";
    out += std::to_string(n) + " " + (ext.empty() ? std::string("(no extension)") : ext.substr(1));
  }
  return out;
}

}  // namespace

std::string NewSessionOptions::validate() const {
  if (session_dir.empty()) return "no session folder given";
  if (scans.empty()) return "no scans given";
  if (!poses.empty() && !trajectory.empty()) return "give initial poses either as a pose file or as a trajectory, not both";
  if (!trajectory.empty() && timestamps.empty()) return "a trajectory needs the scan timestamps to interpolate at";
  if (!odometry.empty() && !odometry_trajectory.empty()) {
    return "give the odometry either as a pose file or as a trajectory, not both";
  }
  if (!odometry_trajectory.empty() && timestamps.empty()) {
    return "an odometry trajectory needs the scan timestamps to interpolate at";
  }
  if ((pose_matching.first_pose || pose_matching.pose_index_from_name) && poses.empty() && odometry.empty()) {
    return "a pose pairing rule needs a pose file (--poses or --odometry)";
  }
  if (pose_matching.first_pose && pose_matching.pose_index_from_name) return "choose one pose pairing rule, not both";
  if (const std::string problem = drift.validate(); !problem.empty()) return problem;
  return "";
}

std::string NewSessionResult::summary() const {
  std::ostringstream s;
  s << (replaced_existing ? "replaced " : "created ") << session_file.string() << "\n";
  s << "  scans: " << session.scans.size() << " (" << extensionsSummary(session.scans) << ")";
  if (skipped_files) s << ", " << skipped_files << " non-cloud files skipped";
  s << "\n";
  std::size_t with_pose = 0, with_odometry = 0, with_time = 0;
  for (const Scan& scan : session.scans) {
    with_pose += scan.initial.has_value();
    with_odometry += scan.odometry.has_value();
    with_time += std::isfinite(scan.t_begin);
  }
  if (pose_rule.empty()) s << "  initial poses: none\n";
  else s << "  initial poses: " << with_pose << " of " << poses_in_file << " in the file, " << pose_rule << "\n";
  if (odometry_rule.empty()) {
    s << "  odometry: none\n";
  } else {
    s << "  odometry: " << with_odometry << " of " << odometry_poses_in_file << " in the file, " << odometry_rule
      << "; " << session.edges.size() << " odometry edges (drift " << drift_summary << ")\n";
  }
  s << "  scan times: " << (with_time ? std::to_string(with_time) : std::string("none")) << "\n";
  if (session.imu_file.empty()) s << "  IMU: none\n";
  else s << "  IMU: " << imu_samples << " samples copied to " << session.imu_file << "\n";
  return s.str();
}

NewSessionResult createNewSession(const NewSessionOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  namespace fs = std::filesystem;
  std::error_code ec;
  NewSessionResult result;
  result.session_file = options.session_dir / kSessionFileName;
  result.replaced_existing = existingSessionMayBeReplaced(options.session_dir, options.force);

  // Everything is read and checked before the first byte is written.
  const ScanFileMatch match = expandScanPattern(options.scans);
  result.skipped_files = match.skipped;
  std::vector<double> times;
  if (!options.timestamps.empty()) times = readScanTimestamps(options.timestamps, match.files.size());
  std::optional<ScanPoses> poses, odometry;
  if (!options.poses.empty()) poses = posesForScans(options.poses, match.files, options.pose_matching);
  if (!options.trajectory.empty()) poses = posesFromTrajectory(options.trajectory, times);
  if (!options.odometry.empty()) odometry = posesForScans(options.odometry, match.files, options.pose_matching);
  if (!options.odometry_trajectory.empty()) odometry = posesFromTrajectory(options.odometry_trajectory, times);
  // Timestamped pose files also date the scans (the initial poses' times first).
  if (poses && times.empty()) times = poses->times;
  if (odometry && times.empty()) times = odometry->times;
  std::string imu_bytes;
  if (!options.imu.empty()) {
    result.imu_samples = io::readImu(options.imu).size();
    imu_bytes = readBytes(options.imu);
  }

  Session& s = result.session;
  s.name = fs::absolute(options.session_dir).lexically_normal().filename().string();
  if (s.name.empty()) s.name = fs::absolute(options.session_dir).lexically_normal().parent_path().filename().string();
  for (std::size_t i = 0; i < match.files.size(); ++i) {
    Scan scan;
    scan.id = static_cast<ScanId>(i);
    scan.file = pathRelativeTo(match.files[i], options.session_dir);
    // A keyframe scan (deskewed to one instant) has a single time: begin and end coincide.
    if (!times.empty()) scan.t_begin = scan.t_end = times[i];
    if (poses) scan.initial = poses->poses[i];
    if (odometry) scan.odometry = odometry->poses[i];
    s.scans.push_back(std::move(scan));
  }
  if (poses) {
    result.poses_in_file = poses->poses_in_file;
    result.pose_rule = poses->rule;
  }
  if (odometry) {
    result.odometry_poses_in_file = odometry->poses_in_file;
    result.odometry_rule = odometry->rule;
    result.drift_summary = options.drift.summary();
    s.edges = odometryEdgeChain(s, PoseSet::Odometry, options.drift);
  }
  // Where the session came from, for the record (step parameters by step name).
  nlohmann::json origin = {{"scans", options.scans}};
  if (!options.poses.empty()) origin["poses"] = fs::absolute(options.poses).lexically_normal().string();
  if (!options.trajectory.empty()) origin["trajectory"] = fs::absolute(options.trajectory).lexically_normal().string();
  if (!options.timestamps.empty()) origin["timestamps"] = fs::absolute(options.timestamps).lexically_normal().string();
  if (!options.imu.empty()) origin["imu"] = fs::absolute(options.imu).lexically_normal().string();
  if (poses) origin["pose_rule"] = poses->rule;
  if (!options.odometry.empty()) origin["odometry"] = fs::absolute(options.odometry).lexically_normal().string();
  if (!options.odometry_trajectory.empty()) {
    origin["odometry_trajectory"] = fs::absolute(options.odometry_trajectory).lexically_normal().string();
  }
  if (odometry) {
    origin["odometry_rule"] = odometry->rule;
    origin["drift"] = {{"translation_per_metre", options.drift.translation_per_metre},
                       {"rotation_per_metre", options.drift.rotation_per_metre},
                       {"rotation_per_radian", options.drift.rotation_per_radian},
                       {"translation_floor", options.drift.translation_floor},
                       {"rotation_floor", options.drift.rotation_floor}};
  }
  s.settings["new"] = std::move(origin);

  fs::create_directories(options.session_dir, ec);
  if (ec) io::fail(options.session_dir, "cannot create the session folder: " + ec.message());
  if (!options.imu.empty()) {
    io::writeFileAtomically(options.session_dir / kSessionImuFileName, imu_bytes);
    s.imu_file = kSessionImuFileName;
  }
  saveSession(s, options.session_dir);
  return result;
}

}  // namespace mapstation::session
