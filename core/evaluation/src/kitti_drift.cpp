#include "mapstation/evaluation/kitti_drift.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/path_length.hpp"

namespace mapstation::evaluation {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The first frame strictly more than `length` further along the path than `first`, or `count`
// when the path ends before (the devkit's lastFrameFromSegmentLength).
std::size_t lastFrameOfSegment(const std::vector<double>& distance, std::size_t first, double length) {
  const auto begin = distance.begin() + static_cast<std::ptrdiff_t>(first);
  return static_cast<std::size_t>(std::upper_bound(begin, distance.end(), distance[first] + length) -
                                  distance.begin());
}

}  // namespace

std::string KittiDriftOptions::validate() const {
  if (segment_lengths_m.empty()) return "segment_lengths_m must not be empty";
  for (const double length : segment_lengths_m) {
    if (!std::isfinite(length) || length <= 0.0) return "segment lengths must be finite and > 0";
  }
  if (first_frame_step == 0) return "first_frame_step must be >= 1";
  return {};
}

KittiDriftResult kittiDrift(const geometry::Trajectory& reference,
                            const geometry::Trajectory& estimate, const KittiDriftOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw EvaluationError("invalid KITTI drift options: " + problem);
  }
  if (reference.size() != estimate.size()) {
    throw EvaluationError("KITTI drift needs trajectories of equal size (" +
                          std::to_string(reference.size()) + " vs " + std::to_string(estimate.size()) + ")");
  }
  KittiDriftResult r;
  const std::vector<double> distance = cumulativePathLength(reference);
  r.reference_path_length_m = distance.empty() ? 0.0 : distance.back();

  std::vector<KittiLengthSummary> by_length(options.segment_lengths_m.size());
  for (std::size_t first = 0; first < reference.size(); first += options.first_frame_step) {
    for (std::size_t k = 0; k < options.segment_lengths_m.size(); ++k) {
      const double length = options.segment_lengths_m[k];
      const std::size_t last = lastFrameOfSegment(distance, first, length);
      if (last >= reference.size()) continue;
      const geometry::Pose3 reference_motion =
          geometry::relativePose(reference[first].pose, reference[last].pose);
      const geometry::Pose3 estimated_motion =
          geometry::relativePose(estimate[first].pose, estimate[last].pose);
      const geometry::Pose3 error = geometry::relativePose(estimated_motion, reference_motion);
      KittiSegment segment;
      segment.first = first;
      segment.last = last;
      segment.length_m = length;
      segment.translation_error = error.translation().norm() / length;
      segment.rotation_error_rad_per_m = geometry::rotationAngle(error.linear()) / length;
      r.segments.push_back(segment);
      by_length[k].segments += 1;
      by_length[k].t_rel_pct += segment.translation_error;
      by_length[k].r_rel_deg_per_100m += segment.rotation_error_rad_per_m;
    }
  }

  if (r.segments.empty()) {
    std::ostringstream message;
    message << "reference path " << r.reference_path_length_m << " m is too short for the shortest "
            << "KITTI segment of "
            << *std::min_element(options.segment_lengths_m.begin(), options.segment_lengths_m.end())
            << " m";
    r.message = message.str();
    return r;
  }
  r.available = true;
  double t_sum = 0.0, r_sum = 0.0;
  for (const KittiSegment& s : r.segments) {
    t_sum += s.translation_error;
    r_sum += s.rotation_error_rad_per_m;
  }
  const double n = static_cast<double>(r.segments.size());
  r.t_rel_pct = t_sum / n * 100.0;
  r.r_rel_deg_per_100m = r_sum / n * kRadToDeg * 100.0;
  for (std::size_t k = 0; k < by_length.size(); ++k) {
    KittiLengthSummary s = by_length[k];
    if (s.segments == 0) continue;
    s.length_m = options.segment_lengths_m[k];
    s.t_rel_pct = s.t_rel_pct / static_cast<double>(s.segments) * 100.0;
    s.r_rel_deg_per_100m = s.r_rel_deg_per_100m / static_cast<double>(s.segments) * kRadToDeg * 100.0;
    r.per_length.push_back(s);
  }
  return r;
}

}  // namespace mapstation::evaluation
