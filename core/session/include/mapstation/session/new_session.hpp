#pragma once
// Creating a session folder from scan files (what `mapstation new` does): the scans are
// referenced by paths relative to the session folder, not copied; an IMU file is validated and
// copied in as imu.csv; initial poses come from a pose file or an interpolated trajectory, and an
// odometry trajectory from another tool (FAST-LIO2, GLIM, HDMapping...) the same two ways, which
// becomes the odometry pose set plus a chain of odometry edges weighted by a drift model.
#include <filesystem>
#include <string>

#include "mapstation/session/initial_poses.hpp"
#include "mapstation/session/odometry_edges.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {

constexpr const char* kSessionImuFileName = "imu.csv";

struct NewSessionOptions {
  std::filesystem::path session_dir;  // created when missing
  std::string scans;                  // pattern, folder or file (see expandScanPattern)
  std::filesystem::path imu;          // optional: validated with io::readImu, copied as imu.csv
  std::filesystem::path poses;        // optional: one pose per scan (see posesForScans)
  PoseMatchingOptions pose_matching;  // how `poses` and `odometry` pair with the scans
  std::filesystem::path trajectory;   // optional: timestamped, interpolated at `timestamps`
  // Optional odometry, read and paired like `poses` (one pose per scan) or, as
  // `odometry_trajectory`, interpolated at `timestamps` like `trajectory`. It becomes the
  // Odometry pose set and an "odometry" edge between consecutive scans, weighted by `drift`.
  std::filesystem::path odometry;
  std::filesystem::path odometry_trajectory;
  OdometryDriftModel drift;
  std::filesystem::path timestamps;   // optional: one time per scan; sets the scans' t_begin/t_end
  bool force = false;                 // replace an existing session.json (kept as .bak)

  // "" when usable; otherwise what is wrong (e.g. both --poses and --trajectory).
  std::string validate() const;
};

struct NewSessionResult {
  Session session;
  std::filesystem::path session_file;
  std::size_t skipped_files = 0;  // matches of the pattern that were not cloud files
  std::size_t imu_samples = 0;
  std::size_t poses_in_file = 0;
  std::string pose_rule;          // how poses were paired, "" without poses
  std::size_t odometry_poses_in_file = 0;
  std::string odometry_rule;      // how the odometry was paired, "" without odometry
  std::string drift_summary;      // the drift model of the odometry edges (OdometryDriftModel::summary)
  bool replaced_existing = false;

  // A few lines for the terminal: scans, poses, odometry and its edges, IMU, where it was written.
  std::string summary() const;
};

// Fails with IoError naming the file and the problem, before writing anything when the inputs are
// bad; refuses to replace an existing session.json unless `force`. Throws std::invalid_argument
// for options that do not validate().
NewSessionResult createNewSession(const NewSessionOptions& options);

}  // namespace mapstation::session
