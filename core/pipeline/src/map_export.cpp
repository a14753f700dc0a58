#include "mapstation/pipeline/map_export.hpp"

#include <cmath>
#include <optional>

#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/session/point_deletions.hpp"

namespace mapstation::pipeline {
namespace {

using session::Scan;
using session::Session;

std::string scanLabel(const Scan& scan) { return "scan " + std::to_string(scan.id) + " (" + scan.file + ")"; }

void transformInPlace(geometry::PointCloud& cloud, const geometry::Pose3& T_world_scan) {
  for (auto& p : cloud.points) p = T_world_scan * p;
}

}  // namespace

std::string MapExportOptions::validate() const {
  if (!std::isfinite(voxel_size) || voxel_size < 0.0) {
    return "the voxel size must be 0 (keep every point) or a positive number of metres";
  }
  return {};
}

std::string MapExportReport::summary() const {
  std::string text = std::to_string(points_written) + " points from " + std::to_string(scans) + " scans";
  if (points_written != points_read) text += " (" + std::to_string(points_read) + " read)";
  if (points_deleted > 0) text += "; " + std::to_string(points_deleted) + " points deleted by crop edits left out";
  if (dropped_non_finite > 0) text += "; " + std::to_string(dropped_non_finite) + " NaN/Inf points dropped";
  return text;
}

geometry::PointCloud buildMergedMap(const Session& session, const MapExportOptions& options,
                                    Progress& progress, MapExportReport* report) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  if (session.scans.empty()) throw ExportError("the session has no scans");
  // Check every pose before reading any file: reading is the slow part.
  for (const Scan& scan : session.scans) {
    if (!scan.bestPose()) {
      throw ExportError(scanLabel(scan) + " has no pose in any pose set, so it cannot be placed in the map");
    }
  }

  MapExportReport local;
  MapExportReport& r = report ? *report : local;
  std::optional<geometry::VoxelAccumulator> voxels;
  if (options.voxel_size > 0.0) voxels.emplace(options.voxel_size);
  geometry::PointCloud merged;

  const std::size_t n = session.scans.size();
  for (std::size_t i = 0; i < n; ++i) {
    throwIfCancelled(progress);
    const Scan& scan = session.scans[i];
    progress.report(static_cast<double>(i) / static_cast<double>(n),
                    "scan " + std::to_string(i + 1) + " of " + std::to_string(n));
    io::ReadReport read;
    std::size_t deleted = 0;  // the operator's crop edits of this scan
    geometry::PointCloud cloud = session::readScanCloud(session, scan, &read, &deleted);
    r.points_deleted += deleted;
    r.dropped_non_finite += read.dropped_non_finite;
    for (const auto& w : read.warnings) r.warnings.push_back(scanLabel(scan) + ": " + w);
    r.points_read += cloud.size();
    ++r.scans;
    transformInPlace(cloud, *scan.bestPose());
    if (voxels) {
      voxels->add(cloud);
    } else {
      merged.append(cloud);
    }
  }
  if (voxels) merged = voxels->centroids();
  r.points_written = merged.size();
  progress.report(1.0, "merged " + std::to_string(merged.size()) + " points");
  return merged;
}

MapExportReport exportMap(const Session& session, const std::filesystem::path& output,
                          const MapExportOptions& options, Progress& progress) {
  io::cloudFormatFromPath(output);  // an unsupported extension fails before any scan is read
  MapExportReport report;
  SubProgress reading(progress, 0.0, 0.9);
  const geometry::PointCloud map = buildMergedMap(session, options, reading, &report);
  throwIfCancelled(progress);
  progress.report(0.9, "writing " + output.filename().string());
  io::writePointCloud(output, map, options.write);
  progress.report(1.0, "wrote " + output.filename().string());
  return report;
}

}  // namespace mapstation::pipeline
