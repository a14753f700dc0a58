#pragma once
// Trajectories: TUM (`t x y z qx qy qz qw`), KITTI (12 numbers a line, row-major [R|t], no time:
// t = line index unless a times file is given), HDMapping `trajectory_lio_*.csv`.
#include <filesystem>
#include <optional>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::io {

enum class TrajectoryFormat { Tum, Kitti, HdmappingLio };

// From the content of the first data line (8 numbers: TUM, 12: KITTI, HDMapping header: LIO).
TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& file);
const char* trajectoryFormatName(TrajectoryFormat format);
std::optional<TrajectoryFormat> trajectoryFormatFromName(const std::string& name);

geometry::Trajectory readTrajectory(const std::filesystem::path& file,
                                    std::optional<TrajectoryFormat> format = std::nullopt);
// KITTI timestamps: one number a line (KITTI's times.txt); the count must match.
void applyTimestamps(geometry::Trajectory& trajectory, const std::filesystem::path& times_file);
// Full precision (17 significant digits); written through a temporary file and a rename.
void writeTrajectory(const std::filesystem::path& file, const geometry::Trajectory& trajectory,
                     TrajectoryFormat format);

}  // namespace mapstation::io
