#pragma once
// Crop edits: the points operators deleted (moving objects, people), as removal volumes per scan
// (point_deletion.hpp), the Command that adds them to the one undo history, and the reading of a
// scan's cloud with them taken out: the one read of a scan's points for processing, which every
// step (odometry, loops, align, refine, flatten) and the map export go through.
#include <memory>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {

// "" when the deletion is well formed (finite projection, an outline of at least 3 finite
// vertices, finite depth_min <= depth_max), else what is wrong.
std::string pointDeletionProblem(const PointDeletion& deletion);

// The deletions of one scan, in the order they were made.
std::vector<const PointDeletion*> deletionsOf(const Session& session, ScanId scan);

// Removes from `cloud` (the scan's points in its own frame, with their optional fields) every
// point inside one of `deletions`; returns how many went.
std::size_t removeDeletedPoints(const std::vector<const PointDeletion*>& deletions, geometry::PointCloud& cloud);

// What every step and the map export read for a scan: io::readPointCloud of its file, then the
// session's deletions of that scan removed, before anything else (deskew, downsampling) touches
// the points: the volumes are in the file's own frame, as the view draws it, so they name the
// same points whatever the processing does after. Per-point fields (time, intensity, rgb) stay
// with their points. `removed` (optional) receives how many were deleted. IoError as
// io::readPointCloud.
geometry::PointCloud readScanCloud(const Session& session, const Scan& scan, io::ReadReport* report = nullptr,
                                   std::size_t* removed = nullptr);

// Adds the deletions (one operator action: its volume in every scan it touched) to
// session.point_deletions; revert removes exactly them. Both bump revisions.deletions. apply()
// throws std::invalid_argument, changing nothing, when a deletion names an unknown scan, is
// malformed, or the list is empty.
std::unique_ptr<Command> makeDeletePointsCommand(std::vector<PointDeletion> deletions, std::string label);

}  // namespace mapstation::session
