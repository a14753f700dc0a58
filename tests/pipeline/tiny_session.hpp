#pragma once
// A small session on disk for the pipeline and export tests: a few PCD scans of a handful of
// points each, with known poses, written with the real writers so the real readers read them.
#include <filesystem>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::test {

// Points of scan k (in its own frame): two clusters of four points each, 2 cm across, one around
// (0.25, 0.25, 0.25) and one around (3.25, 0.25, 0.25), with intensity 10 * k + i.
geometry::PointCloud tinyScanCloud(std::size_t k);

// The initial pose of scan k: 1 m along x per scan and a small yaw.
geometry::Pose3 tinyInitialPose(std::size_t k);

// Writes `scan_count` scans as scans/scan_K.pcd under `folder` and a session.json with their
// initial poses and t_end = 10 + k, plus an odometry edge between consecutive scans. Returns the
// session as saved (folder set).
session::Session writeTinySession(const std::filesystem::path& folder, std::size_t scan_count = 3);

}  // namespace mapstation::test
