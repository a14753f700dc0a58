#pragma once
// The KITTI odometry benchmark's drift metric (Geiger et al. 2012, devkit evaluate_odometry):
// relative errors over sub-sequences of 100, 200, ..., 800 m of ground-truth path, averaged over
// every segment, as translation % and rotation deg per 100 m.
#include <cstddef>
#include <string>
#include <vector>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation {

struct KittiDriftOptions {
  // Segment lengths along the reference path, metres (the devkit's).
  std::vector<double> segment_lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  // A segment starts at every step-th frame (the devkit's 10: enough samples, 10x less work).
  std::size_t first_frame_step = 10;

  // Empty when valid: at least one length, all finite and > 0, step >= 1.
  std::string validate() const;
};

// One sub-sequence from `first` to `last` (the first frame more than length_m further along the
// reference path).
struct KittiSegment {
  std::size_t first = 0;
  std::size_t last = 0;
  double length_m = 0.0;
  double translation_error = 0.0;        // |t of the error pose| / length, metres per metre
  double rotation_error_rad_per_m = 0.0;  // angle of the error pose / length
};

struct KittiLengthSummary {
  double length_m = 0.0;
  std::size_t segments = 0;
  double t_rel_pct = 0.0;
  double r_rel_deg_per_100m = 0.0;
};

struct KittiDriftResult {
  // False when no segment fits (the reference path is shorter than the shortest length);
  // `message` then says so and the averages are zero.
  bool available = false;
  std::string message;
  double reference_path_length_m = 0.0;
  double t_rel_pct = 0.0;           // mean translation_error over all segments x 100
  double r_rel_deg_per_100m = 0.0;  // mean rotation error x 180/pi x 100
  std::vector<KittiLengthSummary> per_length;  // lengths with at least one segment
  std::vector<KittiSegment> segments;
};

// Frames are associated by index (equal sizes); the estimate is used as given (the devkit does
// not align). Per segment the error pose is (P_first^-1 P_last)^-1 (Q_first^-1 Q_last), with Q on
// the reference. Throws EvaluationError for invalid options or different sizes.
KittiDriftResult kittiDrift(const geometry::Trajectory& reference,
                            const geometry::Trajectory& estimate,
                            const KittiDriftOptions& options = {});

}  // namespace mapstation::evaluation
