#pragma once
// The adaptive correspondence threshold of KISS-ICP (Vizzo et al., "KISS-ICP", RA-L 2023): how far
// a correct correspondence can be is bounded by how wrong the constant-velocity prediction was on
// earlier scans. The deviation of a prediction is measured as the largest displacement it causes
// on a point at max_range, and the threshold is three times its RMS over the scans seen so far.
#include "mapstation/geometry/se3.hpp"

namespace mapstation::odometry {

struct AdaptiveThresholdOptions {
  double initial_threshold = 2.0;  // until a sample exists (metres)
  double min_motion = 0.1;         // motion needed for a scan to become a sample (metres)
  double min_threshold = 0.3;      // floor of the correspondence distance (metres)
  // Ceiling of the correspondence distance (metres): the voxel map's search reach. With sparse
  // keyframes the model deviation can be metres; a gate that wide would gate nothing and the
  // kernel scale derived from it would stop being robust.
  double max_threshold = 1.0;
  double max_range = 60.0;         // radius at which rotation errors are measured (metres)
};

class AdaptiveThreshold {
 public:
  explicit AdaptiveThreshold(AdaptiveThresholdOptions options = {});

  // Displacement that `delta` causes at max_range: |t| + 2 r sin(theta / 2), the chord a point at
  // distance r travels under a rotation theta, plus the translation (an upper bound).
  double displacementAtRange(const geometry::Pose3& delta) const;

  // After a scan is registered: `model_deviation` = prediction^-1 * estimate, `motion` = previous
  // pose^-1 * estimate. Scans that barely moved carry no information about model errors.
  void update(const geometry::Pose3& model_deviation, const geometry::Pose3& motion);

  // sigma: RMS model deviation (the initial threshold / 3 before any sample), kept within
  // [min_threshold, max_threshold] / 3.
  double sigma() const;
  // Largest distance of a correspondence, 3 sigma (the 3-sigma bound of the deviation).
  double correspondenceDistance() const { return 3.0 * sigma(); }
  // Scale of the robust kernel, sigma / 3, as in KISS-ICP's registration.
  double kernelScale() const { return sigma() / 3.0; }
  int samples() const { return samples_; }

 private:
  AdaptiveThresholdOptions options_;
  double sum_squared_ = 0.0;
  int samples_ = 0;
};

}  // namespace mapstation::odometry
