#include "mapstation/evaluation/association.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mapstation/evaluation/evaluation_error.hpp"

namespace mapstation::evaluation {
namespace {

void checkStampsSorted(const geometry::Trajectory& trajectory, const std::string& what) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (!std::isfinite(trajectory[i].t)) {
      throw EvaluationError(what + ": timestamp of pose " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && trajectory[i].t < trajectory[i - 1].t) {
      std::ostringstream message;
      message.precision(17);
      message << what << ": timestamps decrease at pose " << i << " (" << trajectory[i - 1].t
              << " then " << trajectory[i].t << "); association by timestamp needs sorted stamps";
      throw EvaluationError(message.str());
    }
  }
}

// Index of the stamp in `sorted` (non-empty, non-decreasing) nearest to t. Ties and repeated
// stamps resolve to the earliest index, as numpy.argmin does in evo.
std::size_t nearestStamp(const std::vector<double>& sorted, double t) {
  const auto at_or_after = std::lower_bound(sorted.begin(), sorted.end(), t);  // first of its run
  if (at_or_after == sorted.begin()) return 0;
  const double before = *std::prev(at_or_after);
  if (at_or_after == sorted.end() || t - before <= *at_or_after - t) {
    return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), before) - sorted.begin());
  }
  return static_cast<std::size_t>(at_or_after - sorted.begin());
}

Association associateByIndex(const geometry::Trajectory& reference,
                             const geometry::Trajectory& estimate) {
  if (reference.size() != estimate.size()) {
    throw EvaluationError("association by index needs equal pose counts, but the reference has " +
                          std::to_string(reference.size()) + " poses and the estimate " +
                          std::to_string(estimate.size()));
  }
  Association a;
  a.reference = reference;
  a.estimate = estimate;
  a.reference_indices.resize(reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) a.reference_indices[i] = i;
  a.estimate_indices = a.reference_indices;
  return a;
}

Association associateByTimestamp(const geometry::Trajectory& reference,
                                 const geometry::Trajectory& estimate,
                                 const AssociationOptions& options) {
  checkStampsSorted(reference, "reference");
  checkStampsSorted(estimate, "estimate");
  // evo walks the shorter trajectory and looks up the longer one; doing the same keeps the pair
  // set (and so every metric) identical to evo's when a stamp lies between two others.
  const bool estimate_longer = estimate.size() > reference.size();
  const geometry::Trajectory& shorter = estimate_longer ? reference : estimate;
  const geometry::Trajectory& longer = estimate_longer ? estimate : reference;
  // Shift into the reference's clock: estimate stamps + offset.
  const double shorter_shift = estimate_longer ? 0.0 : options.estimate_time_offset_s;
  const double longer_shift = estimate_longer ? options.estimate_time_offset_s : 0.0;
  std::vector<double> longer_stamps(longer.size());
  for (std::size_t i = 0; i < longer.size(); ++i) longer_stamps[i] = longer[i].t + longer_shift;

  Association a;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const double t = shorter[i].t + shorter_shift;
    const std::size_t j = nearestStamp(longer_stamps, t);
    const double dt = std::abs(longer_stamps[j] - t);
    if (dt > options.max_time_difference_s) continue;
    const std::size_t ref_index = estimate_longer ? i : j;
    const std::size_t est_index = estimate_longer ? j : i;
    a.reference.push_back(reference[ref_index]);
    a.estimate.push_back(estimate[est_index]);
    a.reference_indices.push_back(ref_index);
    a.estimate_indices.push_back(est_index);
    a.max_time_difference_s = std::max(a.max_time_difference_s, dt);
  }
  if (a.size() == 0) {
    std::ostringstream message;
    message << "no timestamps match between the reference (" << reference.size()
            << " poses, " << reference.front().t << " .. " << reference.back().t
            << " s) and the estimate (" << estimate.size() << " poses, " << estimate.front().t
            << " .. " << estimate.back().t << " s) within " << options.max_time_difference_s
            << " s (estimate offset " << options.estimate_time_offset_s << " s)";
    throw EvaluationError(message.str());
  }
  return a;
}

}  // namespace

const char* associationMethodName(AssociationMethod method) {
  switch (method) {
    case AssociationMethod::ByTimestamp: return "timestamp";
    case AssociationMethod::ByIndex: return "index";
  }
  return "?";
}

std::string AssociationOptions::validate() const {
  if (!std::isfinite(max_time_difference_s) || max_time_difference_s < 0.0) {
    return "max_time_difference_s must be finite and >= 0";
  }
  if (!std::isfinite(estimate_time_offset_s)) return "estimate_time_offset_s must be finite";
  return {};
}

void checkPosesValid(const geometry::Trajectory& trajectory, const std::string& what) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto& T = trajectory[i].pose;
    if (!T.matrix().allFinite()) {
      throw EvaluationError(what + ": pose " + std::to_string(i) + " has a non-finite entry");
    }
    if (!geometry::isRotation(T.linear(), 1e-3)) {
      throw EvaluationError(what + ": pose " + std::to_string(i) +
                            " has a rotation block that is not a rotation matrix");
    }
  }
}

Association associate(const geometry::Trajectory& reference, const geometry::Trajectory& estimate,
                      const AssociationOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw EvaluationError("invalid association options: " + problem);
  }
  if (reference.empty()) throw EvaluationError("the reference trajectory is empty");
  if (estimate.empty()) throw EvaluationError("the estimated trajectory is empty");
  Association a = options.method == AssociationMethod::ByIndex
                      ? associateByIndex(reference, estimate)
                      : associateByTimestamp(reference, estimate, options);
  a.reference_input_size = reference.size();
  a.estimate_input_size = estimate.size();
  return a;
}

}  // namespace mapstation::evaluation
