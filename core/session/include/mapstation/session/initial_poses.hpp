#pragma once
// Initial poses for the scans of a new session, from a per-scan pose file or from a timestamped
// trajectory interpolated at the scan times. The rule that pairs poses with scans is explicit and
// reported, because a wrong pairing silently produces a smeared map.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::session {

// How the poses of a file are paired with the scans (in natural order).
//  - .reg/.mri/.mrp files name their scans: each scan takes the entry with its file name.
//  - Other pose lists (TUM, KITTI, HDMapping LIO, BALM alidarPose.csv) are paired by position:
//    scan i takes pose i when the counts are equal; a file with more poses than scans needs one
//    of the two rules below (e.g. BALM keeps all 177 poses for full30..full59.pcd).
struct PoseMatchingOptions {
  // Scan i takes pose first_pose + i (0-based).
  std::optional<std::size_t> first_pose;
  // Scan "full30.pcd" takes pose 30: the last run of digits in the file stem is the 0-based pose
  // index (BALM's convention: pose k <-> full{k}.pcd).
  bool pose_index_from_name = false;
};

struct ScanPoses {
  std::vector<geometry::Pose3> poses;  // one per scan
  std::vector<double> times;           // one per scan when the source has real times; else empty
  std::size_t poses_in_file = 0;
  std::string rule;                    // e.g. "by file name", "pose index = number in the file name"
};

// The last run of digits in the file stem ("full30.pcd" -> 30, "scan_0007_b.ply" -> 7).
std::optional<std::int64_t> numberInFileName(const std::filesystem::path& file);

// Reads `pose_file` (format from the extension, then from the content) and pairs it with `scans`.
// Fails with IoError naming the file: a count mismatch without a rule, a scan without a pose, a
// pose index beyond the file, both rules at once.
ScanPoses posesForScans(const std::filesystem::path& pose_file, const std::vector<std::filesystem::path>& scans,
                        const PoseMatchingOptions& options = {});

// One timestamp (seconds) per scan, one number a line; blank lines and '#' comments skipped. The
// count must equal `expected_count`.
std::vector<double> readScanTimestamps(const std::filesystem::path& file, std::size_t expected_count);

// T_world at time t between the two bracketing samples: translation linearly, rotation by slerp.
// nullopt outside [front().t, back().t] (no extrapolation). Times must increase strictly.
std::optional<geometry::Pose3> interpolatePose(const geometry::Trajectory& trajectory, double t);

// Reads a timestamped trajectory (TUM, HDMapping LIO, BALM; KITTI has no times and is refused)
// and interpolates it at `times`. A time outside the trajectory is an error naming it.
ScanPoses posesFromTrajectory(const std::filesystem::path& trajectory_file, const std::vector<double>& times);

}  // namespace mapstation::session
