#pragma once
// A session from a robot recording (what `mapstation new SESSION --bag FILE` does): one scan per
// LiDAR message, written into SESSION/scans/ as binary PCD, and the IMU messages as imu.csv.
//
// Conventions, the same as every other session (the odometry step and the sweep deskew rely on
// them): a scan's per-point `time` is the offset in seconds from its earliest point; t_begin and
// t_end are the absolute times (header.stamp + offset) of its earliest and latest points. A
// message without per-point time gives a scan with t_begin = t_end = its stamp. Scans are
// numbered in stamp order (not the order the recorder stored them).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mapstation/common/progress.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {

constexpr const char* kBagScanFolder = "scans";

struct BagSessionOptions {
  std::filesystem::path session_dir;  // created when missing
  std::filesystem::path bag;          // .bag, .db3, .mcap or a ROS 2 bag folder
  // Empty: the only PointCloud2 / Livox CustomMsg topic of the bag (an error lists them when
  // there are several). Likewise for the IMU, where none at all is fine (no imu.csv).
  std::string lidar_topic;
  std::string imu_topic;
  // Replace an existing session.json, its scans/ folder and its imu.csv; scans/ and imu.csv only
  // when that session was made from a bag too (they may be someone's own files otherwise). The old
  // session.json is kept as session.json.bak, but its scans/ and imu.csv are NOT kept: the .bak
  // then names files that were replaced.
  bool force = false;
  // A session without IMU even when the bag has an IMU topic.
  bool no_imu = false;
  // Reported to now and then with the share of LiDAR messages done and a line such as
  // "scan 120 of 900"; may be null. Not owned.
  common::Progress* progress = nullptr;

  std::string validate() const;  // "" when usable
};

struct BagSessionResult {
  Session session;
  std::filesystem::path session_file;
  std::string bag_format;  // recording::bagFormatName
  std::string lidar_topic, lidar_type;
  std::string imu_topic;   // "" without IMU
  std::size_t scans_with_point_time = 0;
  std::size_t points = 0;             // written, over every scan
  std::size_t dropped_non_finite = 0;  // NaN/Inf points left out
  std::size_t empty_messages = 0;      // LiDAR messages without a finite point (no scan written)
  std::size_t imu_samples = 0;
  std::size_t reordered = 0;           // messages stored out of stamp order
  std::size_t duplicate_stamps = 0;    // scans left out: their stamp repeats the one before (first kept)
  std::size_t dropped_imu_non_finite = 0;  // IMU samples with a NaN/Inf value left out
  bool imu_skipped = false;            // --no-imu
  bool replaced_existing = false;
  std::vector<std::string> warnings;   // what the reader tolerated (e.g. a recording cut off at the end)

  std::string summary() const;  // a few lines for the terminal
};

// Everything that can be checked before writing is checked first (the bag opens, the topics
// exist and have the right types), so such failures write nothing. Scans are written into a
// temporary folder beside scans/ that replaces it once every message decoded; a failure part way
// removes it. Fails with io::IoError naming the file and the problem; std::invalid_argument for
// options that do not validate().
BagSessionResult createSessionFromBag(const BagSessionOptions& options);

}  // namespace mapstation::session
