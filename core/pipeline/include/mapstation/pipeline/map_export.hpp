#pragma once
// The merged map of a session: every scan read (less the points its crop edits deleted,
// session/point_deletions.hpp), moved into the world by its best pose (refined, optimized,
// odometry, then initial), optionally voxel-downsampled, written by the output's extension
// (.pcd, .ply, .las, .bin).
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/export_error.hpp"
#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

struct MapExportOptions {
  // Voxel edge in metres; 0 keeps every point. One point per voxel (the centroid) keeps a map of
  // many overlapping scans to a size viewers can open.
  double voxel_size = 0.0;
  io::CloudWriteOptions write;

  std::string validate() const;  // empty when valid
};

struct MapExportReport {
  std::size_t scans = 0;
  std::size_t points_read = 0;          // finite points of all scans, less the deleted ones
  std::size_t points_deleted = 0;       // left out: inside the session's crop edits
  std::size_t points_written = 0;
  std::size_t dropped_non_finite = 0;   // by the readers
  std::vector<std::string> warnings;    // the readers' warnings, prefixed with the scan
  std::string summary() const;          // one line
};

// Fails with ExportError before reading anything when the session has no scans or a scan has
// no pose at all (naming it); reading errors are io::IoError naming the scan file. Honors
// progress.cancelled() between scans (throws Cancelled).
geometry::PointCloud buildMergedMap(const session::Session& session, const MapExportOptions& options,
                                    Progress& progress, MapExportReport* report = nullptr);

// buildMergedMap, then io::writePointCloud (atomic). The output's extension is checked first.
MapExportReport exportMap(const session::Session& session, const std::filesystem::path& output,
                          const MapExportOptions& options, Progress& progress);

}  // namespace mapstation::pipeline
