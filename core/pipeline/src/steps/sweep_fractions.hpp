#pragma once
// Which share of its sweep each point of a raw scan was taken at, for the steps that deskew raw
// scans with the poses of consecutive scans (flatten, refine): the sweep runs from the previous
// scan's pose (at t_begin, where the previous scan ended) to this scan's pose (at t_end).
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

// True when `scan` starts where `previous` ended (within half a sweep), so the previous pose is
// the pose at this sweep's start. False without timestamps or without a previous scan.
bool sweepFollows(const session::Scan& scan, const session::Scan* previous);

// Per point, (time - earliest time) / (t_end - t_begin): PCD/PLY times are offsets already, LAS
// times absolute, so the offset from the earliest point serves both. Empty when the scan cannot
// be deskewed: no per-point time, no sweep span, or not following `previous`.
std::vector<float> sweepFractions(const session::Scan& scan, const session::Scan* previous,
                                  const geometry::PointCloud& cloud);

}  // namespace mapstation::pipeline
