#include "mapstation/odometry/scan_to_map_icp.hpp"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/geometry/normal_equations.hpp"
#include "mapstation/odometry/icp_residuals.hpp"

namespace mapstation::odometry {
namespace {

using geometry::Matrix6d;
using geometry::Pose3;
using geometry::Vector6d;

// One source point's match, found at the pose of the association round: a local plane, or the
// nearest map point when no plane fits there.
struct Correspondence {
  std::size_t source = 0;
  bool is_plane = false;
  LocalPlane plane;        // when is_plane
  Eigen::Vector3d target;  // the nearest map point otherwise
};

// Sums of one linearization (geometry's normal equations): H delta = -g of the robust least
// squares problem min sum rho(r_i), solved by iteratively reweighted least squares.
using NormalEquations = geometry::PoseNormalEquations;

// Runs body(begin, end) over [0, n), serially or in the arena.
template <typename Body>
void forRange(std::size_t n, tbb::task_arena* arena, const Body& body) {
  if (!arena) {
    body(std::size_t{0}, n);
    return;
  }
  arena->execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
  });
}

// Data association at pose T: for each source point, the k nearest map points within the 27
// voxels around it. Gate: the nearest must lie within the correspondence distance.
std::vector<Correspondence> associate(const std::vector<Eigen::Vector3d>& source, const VoxelHashMap& map,
                                      const Pose3& T, const ScanToMapIcpOptions& o, tbb::task_arena* arena) {
  const int k = std::clamp(o.plane_neighbours, 3, VoxelHashMap::kMaxNeighbours);
  const double gate_squared = o.max_correspondence_distance * o.max_correspondence_distance;
  // The plane may draw on neighbours up to a map voxel away, so a tight gate does not starve it.
  const double support = std::max(o.max_correspondence_distance, map.voxelSize());
  // A point-to-point residual measures the sampling gap between map points as well as the
  // misalignment; only near points keep the gap small enough to be worth the bias.
  const double p2p_squared = o.max_point_to_point_distance * o.max_point_to_point_distance;

  std::vector<std::optional<Correspondence>> slots(source.size());
  forRange(source.size(), arena, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d q = T * source[i];
      const MapNeighbourhood n = lookupNeighbourhood(map, q, k, support, o.planarity_ratio);
      if (n.found == 0 || n.nearest_squared > gate_squared) continue;
      Correspondence c;
      c.source = i;
      if (n.found >= 3 && n.shape.shape == NeighbourhoodShape::Plane) {
        c.is_plane = true;
        c.plane = n.shape.plane;
      } else {
        // Point-to-point only where the map is scattered (vegetation, clutter) or too thin to
        // classify, and near: on a line of map points (one sparse scan line, an edge) the nearest
        // point mostly measures the sampling gap along the surface, a bias, not an alignment.
        if (n.shape.shape == NeighbourhoodShape::Line && n.found >= 3) continue;
        if (n.nearest_squared > p2p_squared) continue;
        c.target = n.nearest;
      }
      slots[i] = c;
    }
  });
  std::vector<Correspondence> matches;
  matches.reserve(source.size());
  for (auto& s : slots) {
    if (s) matches.push_back(*s);
  }
  return matches;
}

void linearizeRange(const std::vector<Eigen::Vector3d>& source, const std::vector<Correspondence>& matches,
                    std::size_t begin, std::size_t end, const Pose3& T, double c, NormalEquations& ne) {
  for (std::size_t m = begin; m < end; ++m) {
    const Correspondence& corr = matches[m];
    const Eigen::Vector3d& p = source[corr.source];
    if (corr.is_plane) {
      RowJacobian J;
      const double r = pointToPlaneResidual(T, p, corr.plane, &J);
      const double w = geometry::robustWeight(geometry::RobustKernelType::GemanMcClure, c, r * r);
      // Summed as it always was ((w r) r, not w (r r)), so not through ne.add.
      ne.H.noalias() += w * J.transpose() * J;
      ne.g.noalias() += (w * r) * J.transpose();
      ne.cost += 0.5 * geometry::robustRho(geometry::RobustKernelType::GemanMcClure, c, r * r);
      ne.weighted_squares += w * r * r;
      ne.weighted_dimensions += w;
      ne.squares += r * r;
      ne.dimensions += 1;
      ++ne.count;
    } else {
      // No plane (an edge, a pole, clutter): pull towards the nearest point instead.
      PointJacobian J;
      const Eigen::Vector3d r = pointToPointResidual(T, p, corr.target, &J);
      const double r2 = r.squaredNorm();
      const double w = geometry::robustWeight(geometry::RobustKernelType::GemanMcClure, c, r2);
      ne.add(J, r, r2, w, 0.5 * geometry::robustRho(geometry::RobustKernelType::GemanMcClure, c, r2));
    }
  }
}

// The sums run over fixed blocks of matches, added in block order, whether the blocks are filled
// serially or by the arena's threads (geometry::sumInFixedBlocks says why).
constexpr std::size_t kLinearizeBlock = 1024;

NormalEquations linearize(const std::vector<Eigen::Vector3d>& source, const std::vector<Correspondence>& matches,
                          const Pose3& T, double c, tbb::task_arena* arena) {
  const auto run = [&](std::size_t blocks, const auto& job) {
    if (!arena || blocks < 2) {
      for (std::size_t b = 0; b < blocks; ++b) job(b);
      return;
    }
    arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t b = r.begin(); b < r.end(); ++b) job(b);
      });
    });
  };
  return geometry::sumInFixedBlocks<NormalEquations>(
      matches.size(), kLinearizeBlock, run, [&](std::size_t begin, std::size_t end, NormalEquations& ne) {
        linearizeRange(source, matches, begin, end, T, c, ne);
      });
}

double meanRange(const std::vector<Eigen::Vector3d>& points) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) sum += p.norm();
  return points.empty() ? 1.0 : std::max(1.0, sum / static_cast<double>(points.size()));
}

}  // namespace

Vector6d constrainedStep(const Matrix6d& H, const Vector6d& g, double lever, double ratio, int* degenerate,
                         double* min_ratio) {
  if (degenerate) *degenerate = 0;
  if (min_ratio) *min_ratio = 1.0;
  const Vector6d nan = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (!H.allFinite() || !g.allFinite()) return nan;
  // Scaled unknowns y = D^-1 x, D = diag(1, 1, 1, 1/L, 1/L, 1/L): y's rotation part is the
  // displacement at the lever L, so translation and rotation eigenvalues compare in one unit.
  Vector6d d;
  d << 1.0, 1.0, 1.0, 1.0 / lever, 1.0 / lever, 1.0 / lever;
  const Matrix6d Hy = d.asDiagonal() * H * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(Hy);
  if (eigen.info() != Eigen::Success) return nan;
  const Vector6d lambda = eigen.eigenvalues();  // ascending
  const double largest = lambda(5);
  if (!(largest > 0.0)) return nan;
  int left_out = 0;
  for (int i = 0; i < 6; ++i) left_out += lambda(i) < ratio * largest ? 1 : 0;
  if (min_ratio) *min_ratio = std::max(0.0, lambda(0) / largest);
  if (degenerate) *degenerate = left_out;
  if (left_out == 0) {
    // Well constrained: the plain solve (identical to the unconstrained Gauss-Newton step).
    const Eigen::LDLT<Matrix6d> ldlt(H);
    const Vector6d delta = -ldlt.solve(g);
    return ldlt.info() == Eigen::Success ? delta : nan;
  }
  if (left_out == 6) return nan;
  const Vector6d gy = d.asDiagonal() * g;
  Vector6d y = Vector6d::Zero();
  for (int i = left_out; i < 6; ++i) {
    const Vector6d v = eigen.eigenvectors().col(i);
    y -= v * (v.dot(gy) / lambda(i));
  }
  return d.asDiagonal() * y;
}

MapNeighbourhood lookupNeighbourhood(const VoxelHashMap& map, const Eigen::Vector3d& q, int k, double support,
                                     double planarity_ratio) {
  MapNeighbourhood n;
  Eigen::Vector3d neighbours[VoxelHashMap::kMaxNeighbours];
  double squared[VoxelHashMap::kMaxNeighbours];
  k = std::clamp(k, 1, VoxelHashMap::kMaxNeighbours);
  n.found = map.nearestNeighbours(q, k, support, neighbours, squared);
  if (n.found == 0) return n;
  n.nearest = neighbours[0];
  n.nearest_squared = squared[0];
  n.shape = classifyNeighbourhood(neighbours, n.found, planarity_ratio);
  if (n.shape.shape != NeighbourhoodShape::Plane && n.found == k) {
    const int wide = std::min(4 * k, VoxelHashMap::kMaxNeighbours);
    n.found = map.nearestNeighbours(q, wide, support, neighbours, squared);
    n.shape = classifyNeighbourhood(neighbours, n.found, planarity_ratio);
  }
  return n;
}

ScanToMapIcpResult alignScanToMap(const std::vector<Eigen::Vector3d>& source, const VoxelHashMap& map,
                                  const Pose3& initial_guess, const ScanToMapIcpOptions& options) {
  ScanToMapIcpResult result;
  result.pose = initial_guess;
  result.source_points = source.size();
  const int threads = options.threads == 0 ? tbb::info::default_concurrency() : std::max(1, options.threads);
  result.threads_used = threads;
  // The arena is local to this call: the thread count never leaks into the rest of the process.
  std::optional<tbb::task_arena> arena;
  if (threads > 1) arena.emplace(threads);
  tbb::task_arena* pool = arena ? &*arena : nullptr;

  Pose3 T = initial_guess;
  NormalEquations ne;
  std::vector<Correspondence> matches;
  // Graduated kernel (graduated non-convexity): start with a scale as wide as the gate, so a
  // guess that is far off (a sudden turn between sparse keyframes) still sees its residuals, and
  // shrink it threefold each time the pose settles at the current scale, down to kernel_scale.
  // Only a round at the final scale can declare convergence.
  double scale = std::max(options.kernel_scale, options.max_correspondence_distance);
  // The wide-scale rounds only bring the pose into the final basin, and may need many rounds when
  // the guess is poor: they run on an even subset of the source, enough for six unknowns.
  constexpr std::size_t kCoarsePoints = 512;
  const std::size_t stride = std::max<std::size_t>(1, source.size() / kCoarsePoints);
  std::vector<Eigen::Vector3d> coarse;
  for (std::size_t i = 0; i < source.size(); i += stride) coarse.push_back(source[i]);

  const double lever = meanRange(source);
  bool used_full = false;
  int small_rounds = 0, rounds_at_scale = 0;
  for (int round = 0; round < options.max_iterations; ++round) {
    const bool final_scale = scale <= options.kernel_scale;
    const std::vector<Eigen::Vector3d>& points = final_scale ? source : coarse;
    used_full = final_scale;
    matches = associate(points, map, T, options, pool);
    result.iterations = round + 1;
    const std::size_t needed = final_scale ? options.min_correspondences
                                           : std::min(options.min_correspondences, points.size() / 2 + 1);
    if (matches.size() < needed) {
      result.message = "only " + std::to_string(matches.size()) + " of " + std::to_string(points.size()) +
                       " points have a map point within " + std::to_string(options.max_correspondence_distance) +
                       " m (too few correspondences)";
      result.correspondences = matches.size();
      return result;
    }
    // Gauss-Newton on the fixed association: H delta = -g, then T <- T exp(delta) (right
    // perturbation). A few steps per round; the planes stay valid while the pose moves a little.
    const Pose3 round_start = T;
    for (int inner = 0; inner < options.steps_per_association; ++inner) {
      ne = linearize(points, matches, T, scale, pool);
      const Vector6d delta = constrainedStep(ne.H, ne.g, lever, options.degeneracy_ratio);
      if (!delta.allFinite()) {
        result.message = "singular normal equations (the scan does not constrain all six degrees of freedom)";
        result.correspondences = matches.size();
        return result;
      }
      T = T * geometry::se3Exp(delta);
      if (delta.norm() < options.convergence) break;
    }
    const double moved = geometry::se3Log(geometry::relativePose(round_start, T)).norm();
    if (final_scale) {
      // Converged when the pose stops moving, or when it only wanders within ten times the
      // tolerance for three rounds: the association then flips between a few sets (a classic ICP
      // limit cycle) and more rounds would not change the estimate by more than that.
      small_rounds = moved < 10.0 * options.convergence ? small_rounds + 1 : 0;
      if (moved < options.convergence || small_rounds >= 3) {
        result.converged = true;
        break;
      }
    } else if (moved < 10.0 * options.convergence || ++rounds_at_scale >= options.max_rounds_per_scale) {
      // Intermediate scales only need to bring the pose into the next one's basin; on sparse
      // scans the pose can keep wandering there (the association flips between far matches), so
      // a scale also ends after a few rounds instead of spending the whole budget on it.
      scale = std::max(options.kernel_scale, scale / 3.0);
      rounds_at_scale = 0;
    }
  }
  if (!used_full) {
    // Stopped at the iteration limit before the final scale: match the whole scan once more.
    matches = associate(source, map, T, options, pool);
    if (matches.size() < options.min_correspondences) {
      result.message = "only " + std::to_string(matches.size()) + " correspondences after the iteration limit";
      result.correspondences = matches.size();
      return result;
    }
  }

  // The reported figures come from one more linearization at the final pose and the final scale,
  // so that runs which stopped at different scales compare fairly (the retry in LidarOdometry).
  const NormalEquations final_ne = linearize(source, matches, T, options.kernel_scale, pool);
  const double plateau = 0.5 * options.kernel_scale * options.kernel_scale;
  auto scoreOf = [&](const NormalEquations& e, std::size_t matched) {
    return source.empty() ? 0.0 : (e.cost + plateau * static_cast<double>(source.size() - matched)) / source.size();
  };
  {
    const std::vector<Correspondence> at_guess = associate(source, map, initial_guess, options, pool);
    result.initial_score = scoreOf(linearize(source, at_guess, initial_guess, options.kernel_scale, pool), at_guess.size());
  }
  result.score = scoreOf(final_ne, matches.size());
  result.ok = true;
  result.pose = geometry::orthonormalized(T);
  result.correspondences = matches.size();
  result.plane_correspondences = static_cast<std::size_t>(
      std::count_if(matches.begin(), matches.end(), [](const Correspondence& c) { return c.is_plane; }));
  result.fitness = source.empty() ? 0.0 : static_cast<double>(matches.size()) / source.size();
  result.rmse = final_ne.dimensions ? std::sqrt(final_ne.squares / final_ne.dimensions) : 0.0;
  result.hessian = final_ne.H;
  constrainedStep(final_ne.H, final_ne.g, lever, options.degeneracy_ratio, &result.degenerate_directions,
                  &result.min_eigenvalue_ratio);
  constexpr double kMinVariance = 1e-6;  // (1 mm)^2: noise below this is not credible for LiDAR
  const double variance =
      final_ne.weighted_dimensions > 0.0 ? final_ne.weighted_squares / final_ne.weighted_dimensions : 0.0;
  result.residual_variance = std::max(variance, kMinVariance);
  result.information = final_ne.H / result.residual_variance;
  result.message = result.converged ? "converged" : "stopped at the iteration limit";
  return result;
}

}  // namespace mapstation::odometry
