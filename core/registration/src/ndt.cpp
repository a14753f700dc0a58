#include "mapstation/registration/ndt.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "mapstation/registration/icp.hpp"
#include "mapstation/registration/residuals.hpp"
#include "parallel.hpp"
#include "solver_support.hpp"
#include "voxel_key.hpp"

namespace mapstation::registration {

// One Gaussian per occupied cell (eq. 8-9): the mean and L^T with L L^T = Sigma^-1.
struct NdtCell {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Zero();
};

struct NdtLevel {
  double resolution = 1.0;
  std::size_t covered_points = 0;  // target points in the cells kept
  std::vector<NdtCell> cells;
  detail::VoxelTable table;
};

struct NdtTarget::Levels {
  std::vector<NdtLevel> levels;
  std::vector<double> requested;  // options.resolutions the target was built for
  int min_points_per_cell = 0;
  double eigenvalue_ratio = 0.0;
  double min_cell_coverage = 0.0;
};

namespace {

using detail::NormalEquations;
using geometry::Pose3;
using geometry::Vector6d;

NdtLevel buildLevel(const std::vector<Eigen::Vector3d>& points, double resolution, int min_points, double ratio,
                    detail::Parallel& parallel) {
  NdtLevel level;
  level.resolution = resolution;
  const double inverse = 1.0 / resolution;
  std::vector<std::uint64_t> keys(points.size());
  parallel.forRange(points.size(), 4096, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) keys[i] = detail::voxelOf(points[i], inverse);
  });
  // Per cell, the point count, sum and sum of outer products, accumulated in input order (so the
  // same for any thread count). Offsets from the cell's first point keep the sums small, so the
  // covariance loses no precision far from the origin.
  struct Moments {
    Eigen::Vector3d origin, sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::uint32_t count = 0;
    std::uint64_t key = 0;
  };
  detail::VoxelTable table;
  table.reserve(points.size());
  std::vector<Moments> moments;
  moments.reserve(points.size() / 4 + 16);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keys[i] == detail::kInvalidVoxel) continue;
    const auto slot = static_cast<std::size_t>(table.findOrInsert(keys[i], static_cast<std::int32_t>(moments.size())));
    if (slot == moments.size()) {
      moments.emplace_back();
      moments.back().origin = points[i];
      moments.back().key = keys[i];
    }
    Moments& m = moments[slot];
    const Eigen::Vector3d d = points[i] - m.origin;
    m.sum += d;
    m.outer.noalias() += d * d.transpose();
    ++m.count;
  }
  std::vector<NdtCell> cells(moments.size());
  std::vector<std::uint8_t> ok(moments.size(), 0);
  parallel.forRange(moments.size(), 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      const Moments& m = moments[c];
      if (m.count < static_cast<std::uint32_t>(min_points)) continue;
      const double n = m.count;
      const Eigen::Vector3d mean_offset = m.sum / n;
      const Eigen::Matrix3d cov = (m.outer - n * mean_offset * mean_offset.transpose()) / (n - 1.0);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::ComputeEigenvectors);
      const double largest = eig.eigenvalues()(2);
      if (!(largest > 1e-12)) continue;  // all points at one spot: no shape
      // Flat or linear cells: raise the small eigenvalues so Sigma^-1 stays bounded (Magnusson).
      const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(ratio * largest);
      cells[c].mean = m.origin + mean_offset;
      cells[c].sqrt_information = lambda.cwiseSqrt().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
      ok[c] = 1;
    }
  });
  std::size_t count = 0;
  for (auto f : ok) count += f;
  level.cells.reserve(count);
  level.table.reserve(count);
  for (std::size_t c = 0; c < moments.size(); ++c) {
    if (!ok[c]) continue;
    level.table.insert(moments[c].key, static_cast<std::int32_t>(level.cells.size()));
    level.covered_points += moments[c].count;
    level.cells.push_back(cells[c]);
  }
  return level;
}

// The cell holding the point and its six face neighbours (a point near a cell border also sees
// the Gaussian next door, which widens the basin of convergence).
constexpr int kNeighbours[7][3] = {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// `nearest_only`: of the cells looked up, only the one with the smallest Mahalanobis distance
// contributes (a wide basin without the neighbours' means pulling the point sideways).
NormalEquations linearize(const std::vector<Eigen::Vector3d>& source, const NdtLevel& level, const Pose3& T,
                          const RobustKernel& kernel, int neighbour_cells, bool nearest_only, detail::Parallel& parallel) {
  const double inverse = 1.0 / level.resolution;
  return parallel.reduce<NormalEquations>(
      source.size(), detail::kChunk, [&](std::size_t b, std::size_t e, NormalEquations& ne) {
        for (std::size_t i = b; i < e; ++i) {
          const Eigen::Vector3d& p = source[i];
          const Eigen::Vector3d q = T * p;
          const std::uint64_t key = detail::voxelOf(q, inverse);
          if (key == detail::kInvalidVoxel) continue;
          const Matrix36d Jq = transformedPointJacobian(T, p);  // d(Tp)/d delta, shared by its cells
          const auto add = [&](const NdtCell& cell, const Eigen::Vector3d& r, double s) {
            const Matrix36d J = cell.sqrt_information * Jq;
            const double w = kernel.weight(s);
            ne.H.noalias() += w * J.transpose() * J;
            ne.g.noalias() += w * J.transpose() * r;
            ne.cost += kernel.cost(s);
            ne.weighted_squares += w * s;
            ne.weighted_dimensions += 3.0 * w;
            ++ne.residuals;
          };
          const NdtCell* best = nullptr;
          Eigen::Vector3d best_r = Eigen::Vector3d::Zero();
          double best_s = INFINITY;
          for (int n = 0; n < neighbour_cells; ++n) {
            const int* o = kNeighbours[n];
            const std::int32_t c = level.table.find(o[0] == 0 && o[1] == 0 && o[2] == 0
                                                        ? key
                                                        : detail::neighbourVoxel(key, o[0], o[1], o[2]));
            if (c == detail::VoxelTable::kAbsent) continue;
            const NdtCell& cell = level.cells[static_cast<std::size_t>(c)];
            const Eigen::Vector3d r = cell.sqrt_information * (q - cell.mean);
            const double s = r.squaredNorm();
            if (!nearest_only) {
              add(cell, r, s);
            } else if (s < best_s) {
              best = &cell;
              best_r = r;
              best_s = s;
            }
            if (!nearest_only) best = &cell;  // marks the point as matched
          }
          if (nearest_only && best) add(*best, best_r, best_s);
          if (best) ++ne.matched;
        }
      });
}

}  // namespace

std::string NdtOptions::validate() const {
  if (resolutions.empty()) return "ndt.resolutions must list at least one cell size";
  for (double r : resolutions) {
    // 1 km cells are already far beyond any scan; the cap also keeps the coarsening's doubling finite.
    if (!(r > 0.0) || !(r <= 1000.0)) return "ndt.resolutions must be positive and at most 1000 m";
  }
  if (max_iterations_per_level < 1) return "ndt.max_iterations_per_level must be at least 1";
  if (min_points_per_cell < 3) return "ndt.min_points_per_cell must be at least 3 (a covariance needs them)";
  if (!(eigenvalue_ratio > 0.0 && eigenvalue_ratio <= 1.0)) return "ndt.eigenvalue_ratio must lie in (0, 1]";
  if (!(min_cell_coverage >= 0.0 && min_cell_coverage < 1.0)) return "ndt.min_cell_coverage must lie in [0, 1)";
  if (!(kernel.scale > 0.0)) return "ndt.kernel scale must be positive";
  if (!(translation_tolerance > 0.0) || !(rotation_tolerance > 0.0)) return "ndt tolerances must be positive";
  if (!(coarse_tolerance_factor >= 1.0)) return "ndt.coarse_tolerance_factor must be at least 1";
  if (neighbour_cells != 1 && neighbour_cells != 7) return "ndt.neighbour_cells must be 1 or 7";
  if (coarse_neighbour_cells != 1 && coarse_neighbour_cells != 7) return "ndt.coarse_neighbour_cells must be 1 or 7";
  if (min_points < 3) return "ndt.min_points must be at least 3";
  if (!(min_correspondence_ratio >= 0.0 && min_correspondence_ratio <= 1.0)) {
    return "ndt.min_correspondence_ratio must lie in [0, 1]";
  }
  if (!(min_thickness_ratio >= 0.0 && min_thickness_ratio < 1.0)) return "ndt.min_thickness_ratio must lie in [0, 1)";
  if (!(degeneracy_ratio >= 0.0 && degeneracy_ratio < 1.0)) return "ndt.degeneracy_ratio must lie in [0, 1)";
  if (!(inlier_distance > 0.0)) return "ndt.inlier_distance must be positive";
  if (!(target_voxel_size >= 0.0)) return "ndt.target_voxel_size must be 0 or positive";
  if (threads < 0) return "ndt.threads must be 0 (all cores) or positive";
  return {};
}

NdtTarget::NdtTarget() : levels_(std::make_unique<Levels>()) {}
NdtTarget::~NdtTarget() = default;
NdtTarget::NdtTarget(NdtTarget&&) noexcept = default;
NdtTarget& NdtTarget::operator=(NdtTarget&&) noexcept = default;

NdtTarget::NdtTarget(std::vector<Eigen::Vector3d> points, const NdtOptions& options)
    : tree_(std::move(points)), levels_(std::make_unique<Levels>()) {
  levels_->requested = options.resolutions;
  levels_->min_points_per_cell = options.min_points_per_cell;
  levels_->eigenvalue_ratio = options.eigenvalue_ratio;
  levels_->min_cell_coverage = options.min_cell_coverage;
  detail::Parallel parallel(options.threads);
  const double total = static_cast<double>(tree_.points().size());
  for (double r : options.resolutions) {
    NdtLevel level = buildLevel(tree_.points(), r, options.min_points_per_cell, options.eigenvalue_ratio, parallel);
    // Too sparse for these cells: twice as large, up to the previous level's size (the first
    // level up to 8 times its own: a cloud that sparse is left to fail on its correspondences).
    const double ceiling = levels_->levels.empty() ? 16.0 * r : levels_->levels.back().resolution;
    while (static_cast<double>(level.covered_points) < options.min_cell_coverage * total &&
           2.0 * level.resolution <= ceiling * (1.0 - 1e-9)) {
      level = buildLevel(tree_.points(), 2.0 * level.resolution, options.min_points_per_cell, options.eigenvalue_ratio,
                         parallel);
    }
    if (static_cast<double>(level.covered_points) < options.min_cell_coverage * total && !levels_->levels.empty()) {
      continue;  // no size between this and the previous level is dense enough: the previous one is the finest
    }
    levels_->levels.push_back(std::move(level));
  }
}

std::size_t NdtTarget::levels() const { return levels_->levels.size(); }
std::size_t NdtTarget::cellCount(std::size_t level) const { return levels_->levels.at(level).cells.size(); }
std::vector<double> NdtTarget::resolutions() const {
  std::vector<double> out;
  for (const NdtLevel& level : levels_->levels) out.push_back(level.resolution);
  return out;
}

namespace {
// When the target was too sparse for some asked cell sizes, the stages run are not those asked: a
// failure says which were run, so "stage 2 of 2" is not read against a schedule of three.
std::string coarsenedNote(const NdtTarget::Levels& storage) {
  std::vector<double> used;
  for (const NdtLevel& level : storage.levels) used.push_back(level.resolution);
  if (used == storage.requested) return {};
  const auto list = [](const std::vector<double>& v) {
    std::string out;
    char number[32];
    for (double r : v) {
      std::snprintf(number, sizeof number, "%s%g", out.empty() ? "" : ", ", r);
      out += number;
    }
    return out;
  };
  return "; the target was too sparse for some cells asked (" + list(storage.requested) + " m), so the stages ran " +
         list(used) + " m";
}
}  // namespace

RegistrationResult alignNdt(const std::vector<Eigen::Vector3d>& source, const NdtTarget& target,
                            const Pose3& initial_guess, const NdtOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RegistrationResult result;
  result.method = "ndt";
  result.T_target_source = initial_guess;
  result.max_iterations = options.max_iterations_per_level * static_cast<int>(options.resolutions.size());
  result.threads_given = options.threads;
  const auto finish = [&](RegistrationResult& r) -> RegistrationResult& {
    r.registration_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  if (std::string problem = options.validate(); !problem.empty()) {
    result.status = RegistrationStatus::InvalidOptions;
    result.message = problem;
    return finish(result);
  }
  const NdtTarget::Levels& storage = target.storage();
  const bool same = storage.requested == options.resolutions &&
                    storage.min_points_per_cell == options.min_points_per_cell &&
                    storage.eigenvalue_ratio == options.eigenvalue_ratio &&
                    storage.min_cell_coverage == options.min_cell_coverage;
  if (!same && !target.tree().empty()) {
    result.status = RegistrationStatus::InvalidOptions;
    result.message = "the NDT target was built with other resolutions or cell settings than these options";
    return finish(result);
  }
  if (!detail::checkInputs(source, target.tree().points(), options.min_points, options.min_thickness_ratio, result)) {
    return finish(result);
  }
  detail::Parallel parallel(options.threads);
  result.threads_used = parallel.threads();
  const double radius = detail::cloudRadius(source);
  const std::size_t needed = detail::neededMatches(source.size(), options.min_points, options.min_correspondence_ratio);

  const std::vector<Eigen::Vector3d> coarse = detail::evenSubset(source, options.coarse_points);

  Pose3 T = initial_guess;
  bool converged = false, first = true;
  NormalEquations last;
  for (std::size_t l = 0; l < storage.levels.size(); ++l) {
    const NdtLevel& level = storage.levels[l];
    const bool finest = l + 1 == storage.levels.size();
    const std::vector<Eigen::Vector3d>& points = finest ? source : coarse;
    const std::size_t level_needed =
        finest ? needed : detail::neededMatches(points.size(), std::min(options.min_points, points.size()),
                                                options.min_correspondence_ratio);
    const double factor = finest ? 1.0 : options.coarse_tolerance_factor;
    const int neighbours = finest ? options.neighbour_cells : options.coarse_neighbour_cells;
    converged = false;
    const detail::IterationGate gate{level_needed, radius, options.degeneracy_ratio,
                                     factor * options.translation_tolerance, factor * options.rotation_tolerance};
    for (int it = 0; it < options.max_iterations_per_level; ++it) {
      const NormalEquations ne = linearize(points, level, T, options.kernel, neighbours, !finest, parallel);
      const auto step = detail::iterate(ne, points.size(), gate, "fall in an occupied cell", T, result, first);
      if (step == detail::Iteration::Failed) {
        // Which stage failed (and after how many steps) tells a far guess from a sparse target.
        char stage[160];
        std::snprintf(stage, sizeof stage, "NDT stage %zu of %zu (%.2f m cells, iteration %d of the stage", l + 1,
                      storage.levels.size(), level.resolution, it + 1);
        result.message = stage + coarsenedNote(storage) + "): " + result.message;
        result.T_target_source = initial_guess;
        return finish(result);
      }
      if (step == detail::Iteration::Converged) {
        converged = true;
        break;
      }
    }
  }
  T = geometry::orthonormalized(T);
  last = linearize(source, storage.levels.back(), T, options.kernel, options.neighbour_cells, false, parallel);
  // The last step moved the pose after its checks: the solution must pass them too, or a pose
  // that slid off the overlap would be reported as converged.
  if (last.matched < needed) {
    result.status = RegistrationStatus::TooFewCorrespondences;
    char text[200];
    std::snprintf(text, sizeof text,
                  "NDT at the solution (%.2f m cells): only %zu of %zu source points fall in an occupied cell (at least "
                  "%zu needed)",
                  storage.levels.back().resolution, last.matched, source.size(), needed);
    result.message = text;
    result.T_target_source = initial_guess;
    return finish(result);
  }
  result.final_cost = last.residuals ? last.cost / static_cast<double>(last.residuals) : 0.0;
  // Sigma^-1 already weighs each residual in m^-2: J^T W J is the information as it stands.
  result.information = last.H;
  evaluateFitness(source, target.tree(), T, options.inlier_distance, options.threads, result);
  result.T_target_source = T;
  result.status = converged ? RegistrationStatus::Converged : RegistrationStatus::MaxIterations;
  result.message = converged ? "converged" : "stopped at the iteration limit of the finest level";
  return finish(result);
}

}  // namespace mapstation::registration
