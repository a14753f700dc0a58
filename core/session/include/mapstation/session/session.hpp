#pragma once
// The session model: everything an operator's mapping job keeps, under stable ids.
// Stored as `session.json` (format_version) in the session folder; paths inside are relative to it.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::session {

using ScanId = std::int64_t;
using LoopId = std::int64_t;
using geometry::Matrix6d;
using geometry::Pose3;

constexpr int kSessionFormatVersion = 1;
constexpr const char* kSessionFileName = "session.json";

// The pose sets a scan can have, in the order the pipeline produces them.
enum class PoseSet { Initial, Odometry, Optimized, Refined };
const char* poseSetName(PoseSet set);
std::optional<PoseSet> poseSetFromName(const std::string& name);

struct Scan {
  ScanId id = 0;
  std::string file;  // relative to the session folder (or absolute)
  double t_begin = std::numeric_limits<double>::quiet_NaN();  // seconds; NaN when unknown
  double t_end = std::numeric_limits<double>::quiet_NaN();
  std::string sensor_id;
  // T_world_scan per pose set; absent until the step that produces it has run.
  std::optional<Pose3> initial, odometry, optimized, refined;

  const std::optional<Pose3>& pose(PoseSet set) const;
  std::optional<Pose3>& pose(PoseSet set);
  // The most processed pose available: refined, optimized, odometry, then initial.
  std::optional<Pose3> bestPose() const;
};

// A relative-pose observation between two scans (odometry or a loop closure turned into an edge).
struct PoseGraphEdge {
  ScanId from = 0, to = 0;
  Pose3 measurement = Pose3::Identity();  // T_from_to
  Matrix6d information = Matrix6d::Identity();  // over (x, y, z, rx, ry, rz) of the tangent
  std::string kind = "odometry";
};

enum class LoopStatus { Proposed, Accepted, Rejected };
enum class LoopOrigin { Auto, Manual };
const char* loopStatusName(LoopStatus status);
const char* loopOriginName(LoopOrigin origin);

struct LoopClosure {
  LoopId id = 0;
  ScanId from = 0, to = 0;
  Pose3 measurement = Pose3::Identity();  // T_from_to from registration
  Matrix6d information = Matrix6d::Identity();
  LoopStatus status = LoopStatus::Proposed;
  LoopOrigin origin = LoopOrigin::Auto;
  double fitness = 0.0;      // inlier ratio in [0, 1]
  double inlier_rmse = 0.0;  // metres
  std::string method;        // e.g. "icp", "plane-icp", "ndt", "hdmapping"
};

// Bumped by Commands whenever a part changes, so views re-upload only what moved.
struct Revisions {
  std::uint64_t scans = 0, poses = 0, edges = 0, loops = 0, grid = 0, plan = 0, settings = 0;
};

struct Session {
  int format_version = kSessionFormatVersion;
  std::string name;
  std::vector<Scan> scans;
  std::string imu_file;       // relative path; empty when the session has no IMU
  std::string grid_map;       // ROS map_server YAML, relative; empty until flattened/imported
  std::string plan;           // path CSV, relative; empty until planned
  std::vector<PoseGraphEdge> edges;
  std::vector<LoopClosure> loop_closures;
  nlohmann::json settings = nlohmann::json::object();  // step parameters by step name

  // Not stored: the folder the session was loaded from or saved to, and the revisions.
  std::filesystem::path folder;
  Revisions revisions;

  const Scan* findScan(ScanId id) const;
  Scan* findScan(ScanId id);
  const LoopClosure* findLoop(LoopId id) const;
  LoopClosure* findLoop(LoopId id);
  ScanId nextScanId() const;
  LoopId nextLoopId() const;
  // `relative` resolved against `folder` (absolute paths are returned as they are).
  std::filesystem::path resolve(const std::string& relative) const;
  std::size_t countLoops(LoopStatus status) const;
};

// Reads `session.json` from a folder (or the json file itself). Fails with IoError naming the
// file and the problem: unknown format_version, missing keys, wrong types, NaN poses,
// duplicate ids, edges naming unknown scans.
Session loadSession(const std::filesystem::path& folder_or_file);

// Writes `<folder>/session.json` atomically: `session.json.tmp`, fsync, the old file kept as
// `session.json.bak`, rename. Throws IoError and leaves the previous file intact on failure.
// Sets session.folder when `folder` is given.
void saveSession(Session& session, const std::filesystem::path& folder);
void saveSession(Session& session);  // to session.folder

nlohmann::json toJson(const Session& session);
Session sessionFromJson(const nlohmann::json& json, const std::filesystem::path& source);

}  // namespace mapstation::session
