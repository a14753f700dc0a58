#pragma once
// Trajectories: TUM (`t x y z qx qy qz qw`), KITTI (12 numbers a line, row-major [R|t], no time:
// t = line index unless a times file is given), HDMapping `trajectory_lio_*.csv`, and BALM's
// `alidarPose.csv`.
//  - HDMapping LIO: header `timestamp_nanoseconds pose00 pose01 ... pose23 timestampUnix_nanoseconds
//    [om_rad fi_rad ka_rad]`, blank separated, 13, 14 or 17 columns; t = timestamp_nanoseconds / 1e9,
//    the pose is the row-major 3x4 [R|t] (HDMapping writes it relative to the chunk's first pose).
//  - BALM: 4 comma-separated lines per pose, each with a trailing comma; rows 1-3 are [R | t] of
//    T_world_lidar, row 4 is `0,0,0,timestamp` (unix seconds).
// Rotations printed with few digits are re-orthonormalized; a matrix that is clearly not a
// rotation, a quaternion of norm ~0, a wrong column count or a NaN is an error naming the line.
#include <filesystem>
#include <optional>
#include <string>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::io {

enum class TrajectoryFormat { Tum, Kitti, HdmappingLio, Balm };

// From the content of the first data line (8 numbers: TUM, 12: KITTI, HDMapping header: LIO,
// 4 comma-separated numbers with a trailing comma: BALM).
TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& file);
// "tum", "kitti", "hdmapping-lio", "balm"; the parser also takes "lio" and "hdmapping".
const char* trajectoryFormatName(TrajectoryFormat format);
std::optional<TrajectoryFormat> trajectoryFormatFromName(const std::string& name);

geometry::Trajectory readTrajectory(const std::filesystem::path& file,
                                    std::optional<TrajectoryFormat> format = std::nullopt);
// BALM's alidarPose.csv (same as readTrajectory(file, TrajectoryFormat::Balm)).
geometry::Trajectory readBalmPoses(const std::filesystem::path& file);
// KITTI timestamps: one number a line (KITTI's times.txt); the count must match and the times
// must not go backwards.
void applyTimestamps(geometry::Trajectory& trajectory, const std::filesystem::path& times_file);
// Full precision (17 significant digits; LIO stamps as exact plain nanoseconds with
// timestampUnix_nanoseconds 0, meaning unknown). KITTI drops the time. Written through a
// temporary file and a rename; a non-finite pose is refused.
void writeTrajectory(const std::filesystem::path& file, const geometry::Trajectory& trajectory,
                     TrajectoryFormat format);

}  // namespace mapstation::io
