#pragma once
// The session model: everything an operator's mapping job keeps, under stable ids.
// Stored as `session.json` (format_version) in the session folder; paths inside are relative to it.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"
#include "mapstation/session/point_deletion.hpp"

namespace mapstation::mapping {
struct GridLayers;  // mapping/grid_diff.hpp: the occupancy grid and its no-go mask
}

namespace mapstation::session {

using ScanId = std::int64_t;
using LoopId = std::int64_t;
using geometry::Matrix6d;
using geometry::Pose3;

constexpr int kSessionFormatVersion = 1;
constexpr const char* kSessionFileName = "session.json";
constexpr const char* kSessionBackupFileName = "session.json.bak";  // the previous save

// The pose sets a scan can have, in the order the pipeline produces them.
enum class PoseSet { Initial, Odometry, Optimized, Refined };
constexpr PoseSet kAllPoseSets[] = {PoseSet::Initial, PoseSet::Odometry, PoseSet::Optimized, PoseSet::Refined};
const char* poseSetName(PoseSet set);  // "initial", "odometry", "optimized", "refined"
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
const char* loopStatusName(LoopStatus status);  // "proposed", "accepted", "rejected"
const char* loopOriginName(LoopOrigin origin);  // "auto", "manual"
std::optional<LoopStatus> loopStatusFromName(const std::string& name);
std::optional<LoopOrigin> loopOriginFromName(const std::string& name);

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
  // The loops step's ranking score in [0, 1] (fitness weighted by the inlier RMSE; 0 for loops
  // added by hand or by older versions).
  double score = 0.0;
  // True when the automatic verification (gates, consistency with the other loops and the
  // odometry) passed; `reason` says why it passed or failed, or why the pose graph flagged it.
  bool verified = false;
  std::string reason;
};

// Bumped by Commands whenever a part changes, so views re-upload only what moved.
struct Revisions {
  std::uint64_t scans = 0, poses = 0, edges = 0, loops = 0, grid = 0, plan = 0, settings = 0;
  std::uint64_t deletions = 0;  // point_deletions (crop edits)
};

// The plan's content as the plan step made it: the path CSV and the JSON report written beside it
// (`<plan stem>.json`; null when the plan has none).
struct PlanData {
  std::string csv;
  nlohmann::json report;
};

// Which content of the parts kept in their own files is already on disk, so a save writes only
// what changed: the revision (Session::revisions) and the path last written or read. nullopt
// revision: never written from memory (e.g. recovered from an autosave), written on the next save.
struct PartsOnDisk {
  std::optional<std::uint64_t> grid_revision = 0, plan_revision = 0;
  std::string grid_map, plan;  // as named when written or read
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
  // Crop edits: points deleted by the operator, as removal volumes in each scan's own frame
  // (session/point_deletions.hpp); every step and the map export leave them out.
  std::vector<PointDeletion> point_deletions;

  // The content of grid_map (grid + no-go mask) and of plan, owned by the session and changed
  // only by Commands (a step's patch, a grid edit), like everything above. Null: not read yet,
  // the files named on disk are the content (session/session_parts.hpp reads them on demand).
  // Shared and immutable once shared, so a snapshot for a step or an autosave costs no copy; a
  // grid edit copies a grid still shared with a snapshot before changing it. saveSession writes
  // them with session.json.
  std::shared_ptr<const mapping::GridLayers> grid_data;
  std::shared_ptr<const PlanData> plan_data;

  // Not stored: the folder the session was loaded from or saved to, the revisions and what of
  // grid_data / plan_data is on disk already.
  std::filesystem::path folder;
  Revisions revisions;
  PartsOnDisk on_disk;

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

// `file` written relative to `folder`, as session.json stores paths. Computed lexically from the
// absolute forms, so symbolic links in the path are kept as given.
std::string pathRelativeTo(const std::filesystem::path& file, const std::filesystem::path& folder);

// Reads `session.json` from a folder (or the json file itself) and sets `folder`; the grid and
// plan files it names are read on demand (session_parts.hpp). Fails with
// IoError naming the file, a JSON path (e.g. "scans[3].odometry") and the problem: not JSON (with
// the byte offset), nesting deeper than kMaxJsonDepth, duplicate object keys, unknown or newer
// format_version, missing or unknown keys, wrong types, NaN/Inf, non-rotation poses, information
// matrices that are not symmetric positive semi-definite, duplicate scan/loop ids, edges and loops
// naming unknown scans.
Session loadSession(const std::filesystem::path& folder_or_file);

// Writes `<folder>/session.json` atomically: `session.json.tmp` is written and fsynced, the old
// file is kept as `session.json.bak`, then the temporary is renamed over `session.json`. The grid
// (YAML, PGM, no-go mask) and plan (CSV, JSON) held in memory and not on disk yet are written with
// it: every file is staged (temporary + fsync) before any is renamed, session.json last, so a
// failure leaves every previous file intact. Throws IoError naming the file. The folder must
// exist. When the session already has a different folder ("save as"), the parts in memory are
// written into the new folder under their relative names, and the other relative paths are
// rebased onto the new folder so they keep naming the same files. Sets session.folder and
// session.on_disk on success.
void saveSession(Session& session, const std::filesystem::path& folder);
void saveSession(Session& session);  // to session.folder

// For the commands that make a new session in `folder` (`new`, `new --bag`, `new --hdmapping`):
// whether `<folder>/session.json` exists; when it does and `force` is false, fails with IoError
// "a session already exists here (use --force to replace it)" naming that file.
bool existingSessionMayBeReplaced(const std::filesystem::path& folder, bool force);

// The session.json layout (format_version 1); every key below is written, the marked ones may be
// left out of a hand-written file:
//   format_version  integer, required
//   name            string (optional, default "")
//   scans           array, required; each {id (integer >= 0), file (non-empty string),
//                   t_begin, t_end (seconds or null; optional), sensor_id (string, optional),
//                   initial, odometry, optimized, refined (a pose or null; optional)}
//   imu_file, grid_map, plan   strings, relative to the session folder (optional, default "")
//   edges           array (optional); each {from, to (scan ids), kind (string, optional, default
//                   "odometry"), measurement (pose), information}
//   loop_closures   array (optional); each {id (integer >= 0), from, to, measurement, information,
//                   status ("proposed"/"accepted"/"rejected"), origin ("auto"/"manual"),
//                   fitness (in [0, 1]), inlier_rmse (>= 0), method (string)}; origin, fitness,
//                   inlier_rmse and method are optional
//   settings        object (optional): step parameters by step name
//   point_deletions array (optional, written only when not empty): the crop edits; each {scan,
//                   projection (16 numbers), outline ([u, v] pairs), depth ([min, max]),
//                   ceiling (4 numbers, a plane; optional)}
//                   (src/point_deletions_json.hpp)
// A pose is 16 numbers, the 4x4 matrix T_world_scan (or T_from_to) row by row; the last row must
// be 0 0 0 1 and the rotation orthonormal within 1e-5 (it is re-orthonormalized when not exact).
// An information matrix is the 21 numbers of its upper triangle row by row ((0,0) (0,1) .. (0,5)
// (1,1) .. (5,5)); the full 36 row-major numbers are accepted on reading. Unknown keys are errors,
// so typos in hand-edited files do not go unnoticed.
constexpr int kMaxJsonDepth = 64;
nlohmann::json toJson(const Session& session);
// `source` names the file in errors; `folder` and `revisions` are left at their defaults.
Session sessionFromJson(const nlohmann::json& json, const std::filesystem::path& source);

}  // namespace mapstation::session
