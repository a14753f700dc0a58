#pragma once
// Pairs the poses of a reference and an estimated trajectory before any metric is computed:
// by timestamp (TUM-style files, the way evo associates them) or by index (KITTI files, which
// carry no time).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation {

enum class AssociationMethod { ByTimestamp, ByIndex };
const char* associationMethodName(AssociationMethod method);

struct AssociationOptions {
  AssociationMethod method = AssociationMethod::ByTimestamp;
  // Largest |t_reference - t_estimate| accepted for a match, seconds (evo's --t_max_diff default).
  double max_time_difference_s = 0.01;
  // Added to the estimate's timestamps before matching, for a known clock offset, seconds.
  double estimate_time_offset_s = 0.0;

  // Empty when valid, otherwise what is wrong.
  std::string validate() const;
};

// Matched poses: reference[k] and estimate[k] belong together.
struct Association {
  geometry::Trajectory reference;
  geometry::Trajectory estimate;
  std::vector<std::size_t> reference_indices;  // where each pair came from in the inputs
  std::vector<std::size_t> estimate_indices;
  std::size_t reference_input_size = 0;
  std::size_t estimate_input_size = 0;
  double max_time_difference_s = 0.0;  // largest |dt| among the matches (0 when by index)

  std::size_t size() const { return reference.size(); }
};

// By timestamp, like evo: each pose of the shorter trajectory is matched to the nearest stamp of
// the longer one and kept when the difference is within the limit (a pose of the longer one can
// thus be used twice). Timestamps must be finite and non-decreasing. By index, the counts must
// be equal. Throws EvaluationError for invalid options, non-finite or unsorted stamps, an empty
// input, a count mismatch (by index) or no match at all (by timestamp).
Association associate(const geometry::Trajectory& reference, const geometry::Trajectory& estimate,
                      const AssociationOptions& options = {});

// Throws EvaluationError naming `what` and the index of the first pose with a non-finite entry
// or a rotation block that is not a rotation (tolerance 1e-3, for files printed with few digits).
void checkPosesValid(const geometry::Trajectory& trajectory, const std::string& what);

}  // namespace mapstation::evaluation
