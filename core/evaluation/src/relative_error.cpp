#include "mapstation/evaluation/relative_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapstation/evaluation/evaluation_error.hpp"
#include "mapstation/evaluation/path_length.hpp"

namespace mapstation::evaluation {
namespace {

// Cuts the path each time the distance walked since the last cut reaches delta; the first cut is
// the first pose at delta from the start (evo puts no cut at index 0 either).
std::vector<PosePair> consecutivePairsByPath(const geometry::Trajectory& reference, double delta) {
  std::vector<std::size_t> cuts;
  double walked = 0.0;
  for (std::size_t i = 1; i < reference.size(); ++i) {
    walked += (reference[i].pose.translation() - reference[i - 1].pose.translation()).norm();
    if (walked >= delta) {
      cuts.push_back(i);
      walked = 0.0;
    }
  }
  std::vector<PosePair> pairs;
  for (std::size_t k = 1; k < cuts.size(); ++k) pairs.push_back({cuts[k - 1], cuts[k]});
  return pairs;
}

std::vector<PosePair> allPairsByPath(const geometry::Trajectory& reference, double delta,
                                     double tolerance) {
  const std::vector<double> distance = cumulativePathLength(reference);
  std::vector<PosePair> pairs;
  for (std::size_t i = 0; i + 1 < reference.size(); ++i) {
    const double target = distance[i] + delta;
    const auto begin = distance.begin() + static_cast<std::ptrdiff_t>(i + 1);
    // Distances never decrease, so the nearest is the first at or past the target or the last one
    // before it; ties and runs of equal distances (a standstill) keep the earliest index, as
    // numpy.argmin does in evo.
    const auto at_or_past = std::lower_bound(begin, distance.end(), target);
    auto best = at_or_past;
    if (at_or_past == distance.end() ||
        (at_or_past != begin && target - *std::prev(at_or_past) <= *at_or_past - target)) {
      best = std::lower_bound(begin, distance.end(), *std::prev(at_or_past));
    }
    if (std::abs(*best - target) <= tolerance) {
      pairs.push_back({i, static_cast<std::size_t>(best - distance.begin())});
    }
  }
  return pairs;
}

std::vector<PosePair> pairsByFrames(std::size_t count, std::size_t delta, PairSelection selection) {
  std::vector<PosePair> pairs;
  if (selection == PairSelection::AllPairs) {
    for (std::size_t i = 0; i + delta < count; ++i) pairs.push_back({i, i + delta});
  } else {
    for (std::size_t i = 0; i + delta < count; i += delta) pairs.push_back({i, i + delta});
  }
  return pairs;
}

}  // namespace

const char* deltaUnitName(DeltaUnit unit) { return unit == DeltaUnit::Metres ? "m" : "frames"; }

const char* pairSelectionName(PairSelection selection) {
  return selection == PairSelection::Consecutive ? "consecutive" : "all";
}

std::string RelativeErrorOptions::validate() const {
  if (!std::isfinite(delta) || delta <= 0.0) return "delta must be finite and > 0";
  if (unit == DeltaUnit::Frames &&
      (delta != std::floor(delta) || delta > static_cast<double>(std::numeric_limits<int>::max()))) {
    return "delta in frames must be a whole number";
  }
  if (!std::isfinite(relative_tolerance) || relative_tolerance < 0.0 || relative_tolerance > 1.0) {
    return "relative_tolerance must be within [0, 1]";
  }
  return {};
}

std::vector<PosePair> selectPosePairs(const geometry::Trajectory& path,
                                      const RelativeErrorOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw EvaluationError("invalid relative error options: " + problem);
  }
  if (options.unit == DeltaUnit::Frames) {
    return pairsByFrames(path.size(), static_cast<std::size_t>(options.delta), options.pairs);
  }
  if (options.pairs == PairSelection::AllPairs) {
    return allPairsByPath(path, options.delta, options.delta * options.relative_tolerance);
  }
  return consecutivePairsByPath(path, options.delta);
}

RelativeErrorResult relativeError(const geometry::Trajectory& reference,
                                  const geometry::Trajectory& estimate,
                                  const RelativeErrorOptions& options) {
  if (reference.size() != estimate.size()) {
    throw EvaluationError("relative error needs associated trajectories of equal size (" +
                          std::to_string(reference.size()) + " vs " + std::to_string(estimate.size()) + ")");
  }
  RelativeErrorResult r;
  r.options = options;
  r.pairs = selectPosePairs(options.pairs_on_estimate ? estimate : reference, options);
  r.translation_errors_m.reserve(r.pairs.size());
  r.rotation_errors_deg.reserve(r.pairs.size());
  for (const PosePair& p : r.pairs) {
    const geometry::Pose3 reference_motion =
        geometry::relativePose(reference[p.first].pose, reference[p.second].pose);
    const geometry::Pose3 estimated_motion =
        geometry::relativePose(estimate[p.first].pose, estimate[p.second].pose);
    const geometry::Pose3 error = geometry::relativePose(reference_motion, estimated_motion);
    r.translation_errors_m.push_back(error.translation().norm());
    r.rotation_errors_deg.push_back(geometry::rotationAngle(error.linear()) * 180.0 / M_PI);
  }
  r.translation_m = ErrorStatistics::of(r.translation_errors_m);
  r.rotation_deg = ErrorStatistics::of(r.rotation_errors_deg);
  return r;
}

}  // namespace mapstation::evaluation
