#pragma once
// Relative pose error (RPE): how wrong the estimated motion between two poses a fixed distance
// apart is, E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) (Sturm et al. 2012, TUM RGB-D benchmark), with the
// pose pairs chosen on the reference path as current evo does.
#include <cstddef>
#include <string>
#include <vector>

#include "mapstation/evaluation/error_statistics.hpp"
#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::evaluation {

enum class DeltaUnit { Metres, Frames };
const char* deltaUnitName(DeltaUnit unit);  // "m", "frames"

enum class PairSelection {
  // evo's default ("consecutive pairs"): walk the path and cut it each time `delta` is reached
  // (in frames: every delta-th index); each cut pairs with the next one.
  Consecutive,
  // evo --all_pairs: from every index i, the j > i whose distance from i is nearest to delta and
  // within delta * relative_tolerance (in frames: every (i, i + delta)).
  AllPairs,
};
const char* pairSelectionName(PairSelection selection);  // "consecutive", "all"

struct RelativeErrorOptions {
  double delta = 10.0;
  DeltaUnit unit = DeltaUnit::Metres;
  PairSelection pairs = PairSelection::Consecutive;
  // AllPairs in metres only: the accepted |path distance - delta| as a fraction of delta
  // (evo's rel_delta_tol default).
  double relative_tolerance = 0.1;
  // Choose the pairs on the estimate's path instead of the reference's, as evo did until 2019
  // (its stored 2018 results, e.g. evo_kitti00/res_files/orb_rpe.zip, were made that way).
  bool pairs_on_estimate = false;

  // Empty when valid: delta finite and > 0 (a whole number for frames), tolerance in [0, 1].
  std::string validate() const;
};

struct PosePair {
  std::size_t first = 0;
  std::size_t second = 0;
};

struct RelativeErrorResult {
  RelativeErrorOptions options;
  std::vector<PosePair> pairs;
  ErrorStatistics translation_m;  // |translation of E|, metres
  ErrorStatistics rotation_deg;   // rotation angle of E, degrees
  std::vector<double> translation_errors_m;  // one per pair
  std::vector<double> rotation_errors_deg;
  bool available() const { return !pairs.empty(); }
};

// The index pairs chosen on `path` (the reference, or the estimate when pairs_on_estimate). Empty
// when the path is shorter than delta. Throws EvaluationError for invalid options.
std::vector<PosePair> selectPosePairs(const geometry::Trajectory& path,
                                      const RelativeErrorOptions& options);

// `estimate` must be associated with `reference` (equal sizes). No pair (path too short) is not
// an error: the result then has available() == false. Throws EvaluationError for invalid options
// or different sizes.
RelativeErrorResult relativeError(const geometry::Trajectory& reference,
                                  const geometry::Trajectory& estimate,
                                  const RelativeErrorOptions& options = {});

}  // namespace mapstation::evaluation
