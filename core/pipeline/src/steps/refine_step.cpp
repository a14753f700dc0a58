#include "refine_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/geometry/sweep_deskew.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/refine/map_quality.hpp"
#include "mapstation/refine/multiview_ndt.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/point_deletions.hpp"
#include "sweep_fractions.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;
using session::Session;


// Which pose set to start from (see refine_step.hpp); throws naming the first scan without it.
PoseSet startingSet(const Session& s, const std::string& from) {
  auto complete = [&](PoseSet set) {
    return std::all_of(s.scans.begin(), s.scans.end(), [&](const session::Scan& scan) { return scan.pose(set).has_value(); });
  };
  if (from != "auto") {
    const PoseSet set = *session::poseSetFromName(from);
    for (const auto& scan : s.scans) {
      if (!scan.pose(set)) {
        throw std::runtime_error("refine from " + from + " poses: scan " + std::to_string(scan.id) + " (" + scan.file +
                                 ") has none");
      }
    }
    return set;
  }
  for (PoseSet set : {PoseSet::Optimized, PoseSet::Odometry, PoseSet::Initial, PoseSet::Refined}) {
    if (complete(set)) return set;
  }
  for (const auto& scan : s.scans) {
    if (!scan.bestPose()) {
      throw std::runtime_error("scan " + std::to_string(scan.id) + " (" + scan.file +
                               ") has no pose to refine from (run the odometry step, or give initial poses)");
    }
  }
  throw std::runtime_error("no pose set covers every scan (optimized, odometry, initial or refined); "
                           "set the refine option from to the one to use after completing it");
}

// The information of a "poses" prior: 1 / sigma^2 on each axis of the tangent.
geometry::Matrix6d poseInformation(const RefineStepOptions& o) {
  const double t = 1.0 / (o.prior_translation_sigma * o.prior_translation_sigma);
  const double r_sigma = o.prior_rotation_sigma_deg * M_PI / 180.0;
  const double r = 1.0 / (r_sigma * r_sigma);
  geometry::Vector6d d;
  d << t, t, t, r, r, r;
  return d.asDiagonal();
}

class RefineStep : public Step {
 public:
  explicit RefineStep(RefineStepOptions options) : options_(std::move(options)) {}

  std::string name() const override { return "refine"; }
  nlohmann::json options() const override { return refineStepOptionsToJson(options_); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    using Clock = std::chrono::steady_clock;
    const std::size_t n = snapshot.scans.size();
    if (n < 2) throw std::runtime_error("the refine step needs at least two scans; the session has " + std::to_string(n));
    const PoseSet from = startingSet(snapshot, options_.from);

    // Scans, downsampled, in session order.
    refine::RefineProblem problem;
    std::vector<std::size_t> index_of_id;
    const auto read_start = Clock::now();
    std::size_t points_read = 0, deskewed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      throwIfCancelled(progress);
      const session::Scan& scan = snapshot.scans[i];
      progress.report(0.2 * i / n, "reading scan " + std::to_string(i + 1) + " of " + std::to_string(n));
      geometry::PointCloud cloud = session::readScanCloud(snapshot, scan);  // less the crop edits
      points_read += cloud.size();
      geometry::PointCloud xyz;
      const session::Scan* previous = i > 0 ? &snapshot.scans[i - 1] : nullptr;
      const std::vector<float> fraction =
          options_.deskew ? sweepFractions(scan, previous, cloud) : std::vector<float>{};
      if (!fraction.empty()) {
        xyz.points = geometry::deskewToSweepEnd(cloud.points, fraction, *previous->pose(from), *scan.pose(from));
        ++deskewed;
      } else {
        xyz.points = std::move(cloud.points);
      }
      problem.scans.push_back(options_.scan_voxel_size > 0.0 ? geometry::voxelDownsample(xyz, options_.scan_voxel_size).points
                                                             : std::move(xyz.points));
      problem.poses.push_back(*scan.pose(from));
    }
    const double read_seconds = std::chrono::duration<double>(Clock::now() - read_start).count();
    auto indexOf = [&](session::ScanId id) -> std::ptrdiff_t {
      for (std::size_t i = 0; i < n; ++i) {
        if (snapshot.scans[i].id == id) return static_cast<std::ptrdiff_t>(i);
      }
      return -1;
    };

    // Priors: the odometry shape, then accepted loops.
    std::size_t odometry_priors = 0, loop_priors = 0;
    if (options_.priors == "poses") {
      const geometry::Matrix6d information = poseInformation(options_);
      for (std::size_t i = 0; i + 1 < n; ++i) {
        problem.priors.push_back({i, i + 1, problem.poses[i].inverse() * problem.poses[i + 1], information});
        ++odometry_priors;
      }
    } else if (options_.priors == "edges") {
      for (const auto& e : snapshot.edges) {
        const auto a = indexOf(e.from), b = indexOf(e.to);
        if (e.kind != "odometry" || a < 0 || b < 0 || a == b) continue;
        problem.priors.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b), e.measurement,
                                  options_.edge_information_scale * e.information});
        ++odometry_priors;
      }
    }
    if (options_.loop_closures) {
      for (const auto& loop : snapshot.loop_closures) {
        const auto a = indexOf(loop.from), b = indexOf(loop.to);
        if (loop.status != session::LoopStatus::Accepted || a < 0 || b < 0 || a == b) continue;
        problem.priors.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b), loop.measurement,
                                  options_.loop_information_scale * loop.information});
        ++loop_priors;
      }
    }

    // Quality before, the refinement, quality after.
    const bool quality = options_.quality;
    SubProgress before_progress(progress, 0.2, 0.25);
    refine::MapQualityOptions quality_options;
    quality_options.threads = options_.refine.threads;
    refine::MapQuality before, after;
    if (quality) {
      before_progress.report(0.0, "map quality before");
      before = refine::measureMapQuality(problem.scans, problem.poses, quality_options);
    }
    SubProgress solve_progress(progress, quality ? 0.25 : 0.2, quality ? 0.95 : 1.0);
    // Each iteration reaches the Progress as data and as "iteration N of M"; a cancel stops it.
    const refine::RefineResult result = refine::refinePoses(problem, options_.refine, &solve_progress);
    if (result.termination == refine::RefineTermination::Cancelled) throw Cancelled();
    if (result.termination == refine::RefineTermination::NoTerms) {
      throw std::runtime_error("refine: " + result.message + " (bucket_size " + std::to_string(options_.refine.bucket_size) +
                               " m; are the starting poses in one frame?)");
    }
    if (quality) {
      progress.report(0.95, "map quality after");
      after = refine::measureMapQuality(problem.scans, result.poses, quality_options);
    }
    progress.report(1.0, "refine done");

    session::SessionPatch patch;
    auto& refined = patch.poses[PoseSet::Refined];
    nlohmann::json per_scan = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      refined[snapshot.scans[i].id] = result.poses[i];
      const double dt = (result.poses[i].translation() - problem.poses[i].translation()).norm();
      const double dr = geometry::rotationAngle(result.poses[i].linear() * problem.poses[i].linear().transpose());
      per_scan.push_back({{"id", snapshot.scans[i].id}, {"translation_m", dt}, {"rotation_deg", dr * 180.0 / M_PI}});
    }
    const refine::PoseChange change = refine::poseChange(problem.poses, result.poses);
    std::size_t points_used = 0;
    for (const auto& s : problem.scans) points_used += s.size();

    StepResult out;
    out.command = session::makePatchCommand("refine", std::move(patch));
    char text[400];
    std::snprintf(text, sizeof text, "multiview NDT from %s poses: %zu scans, %d iterations (%s), pose change mean %.1f mm max %.1f mm",
                  session::poseSetName(from), n, result.iterations, refine::refineTerminationName(result.termination),
                  1000.0 * change.mean_translation, 1000.0 * change.max_translation);
    out.summary.text = text;
    if (quality) {
      std::snprintf(text, sizeof text, "; MME %.3f -> %.3f, plane thickness %.3g -> %.3g m^2 (%+.0f %%)",
                    before.mean_map_entropy, after.mean_map_entropy, before.mean_plane_thickness,
                    after.mean_plane_thickness,
                    before.mean_plane_thickness > 0 ? 100.0 * (after.mean_plane_thickness / before.mean_plane_thickness - 1.0) : 0.0);
      out.summary.text += text;
    }
    out.summary.figures = {
        {"from", session::poseSetName(from)},
        {"scans", n},
        {"points_read", points_read},
        {"scans_deskewed", deskewed},
        {"points_used", points_used},
        {"iterations", result.iterations},
        {"converged", result.converged},
        {"termination", refine::refineTerminationName(result.termination)},
        {"message", result.message},
        {"initial_cost", result.initial_cost},
        {"final_cost", result.final_cost},
        {"odometry_priors", odometry_priors},
        {"loop_priors", loop_priors},
        {"threads_used", result.threads_used},
        {"mean_translation_change_m", change.mean_translation},
        {"max_translation_change_m", change.max_translation},
        {"mean_rotation_change_deg", change.mean_rotation * 180.0 / M_PI},
        {"max_rotation_change_deg", change.max_rotation * 180.0 / M_PI},
        {"pose_change_per_scan", per_scan},
    };
    if (quality) {
      out.summary.figures["mme_before"] = before.mean_map_entropy;
      out.summary.figures["mme_after"] = after.mean_map_entropy;
      out.summary.figures["plane_thickness_before_m2"] = before.mean_plane_thickness;
      out.summary.figures["plane_thickness_after_m2"] = after.mean_plane_thickness;
      out.summary.figures["plane_sigma_before_m"] = before.mean_plane_sigma;
      out.summary.figures["plane_sigma_after_m"] = after.mean_plane_sigma;
      out.summary.figures["planar_buckets_before"] = before.planar_buckets;
      out.summary.figures["planar_buckets_after"] = after.planar_buckets;
    }
    out.summary.timings = {{"read scans", read_seconds},
                           {"buckets", result.seconds_buckets},
                           {"normal equations", result.seconds_linearize},
                           {"solve", result.seconds_solve},
                           {"evaluate steps", result.seconds_evaluate}};
    if (quality) out.summary.timings.push_back({"map quality", before.seconds + after.seconds});
    return out;
  }

 private:
  RefineStepOptions options_;
};

}  // namespace

const options::OptionTable<RefineStepOptions>& refineStepOptionTable() {
  using options::option;
  using options::Range;
  using O = RefineStepOptions;
  static const options::OptionTable<O> table = [] {
    options::OptionTable<O> t("refine", O{});
#define MS_AT(member) [](O& o) -> auto& { return o.member; }
    t.add(option("deskew", "move each point to the scan-end frame by constant velocity first"), MS_AT(deskew));
    t.add(option("bucket_size", "edge of the cubic NDT buckets", "m", Range::positive()), MS_AT(refine.bucket_size));
    t.add(option("partition_size", "buckets are built one partition (a cube of this edge) at a time", "m",
                 Range::positive()),
          MS_AT(refine.partition_size));
    t.add(option("min_points_per_bucket", "points a bucket needs for a covariance", "", Range::atLeast(4)),
          MS_AT(refine.min_points_per_bucket));
    t.add(option("min_scans_per_bucket", "scans that must see a bucket for it to be a term", "", Range::atLeast(1)),
          MS_AT(refine.min_scans_per_bucket));
    t.add(option("eigenvalue_ratio", "covariance eigenvalues are raised to this share of the largest", "",
                 Range::between(0, 1)),
          MS_AT(refine.eigenvalue_ratio));
    t.add(option("min_variance", "least covariance eigenvalue", "m^2", Range::atLeast(0)), MS_AT(refine.min_variance));
    t.add(option("cauchy_scale", "Cauchy kernel on the Mahalanobis distance (0 = least squares)", "", Range::atLeast(0)),
          MS_AT(refine.cauchy_scale));
    t.add(option("max_iterations", "outer iterations (bucket rebuilds)", "", Range::atLeast(1)),
          MS_AT(refine.max_iterations));
    t.add(option("initial_lambda", "Levenberg-Marquardt's first damping", "", Range::positive()),
          MS_AT(refine.initial_lambda));
    t.add(option("max_lambda_retries", "retries of a step that raised the cost", "", Range::atLeast(0)),
          MS_AT(refine.max_lambda_retries));
    t.add(option("convergence_translation", "converged when no scan moves more in one iteration", "m",
                 Range::atLeast(0)),
          MS_AT(refine.convergence_translation));
    t.add(option("convergence_rotation", "converged when no scan turns more in one iteration", "rad",
                 Range::atLeast(0)),
          MS_AT(refine.convergence_rotation));
    t.add(option("threads", "worker threads (0 = all cores)", "", Range::atLeast(0)), MS_AT(refine.threads));
    t.add(option("scan_voxel_size", "voxel downsampling of each scan (0 = every point)", "m", Range::atLeast(0)),
          MS_AT(scan_voxel_size));
    t.add(options::choice("from", "the pose set to start from (auto: optimized, else odometry, else initial)",
                          {"auto", "optimized", "odometry", "initial", "refined"}),
          MS_AT(from));
    t.add(options::choice("priors", "relative-pose priors between consecutive scans", {"poses", "edges", "none"}),
          MS_AT(priors));
    t.add(option("prior_translation_sigma", "sigma of the \"poses\" priors' translation", "m", Range::positive()),
          MS_AT(prior_translation_sigma));
    t.add(option("prior_rotation_sigma_deg", "sigma of the \"poses\" priors' rotation", "deg", Range::positive()),
          MS_AT(prior_rotation_sigma_deg));
    t.add(option("edge_information_scale", "scale of the odometry edges' information for \"edges\"", "",
                 Range::atLeast(0)),
          MS_AT(edge_information_scale));
    t.add(option("loop_closures", "accepted loop closures as priors"), MS_AT(loop_closures));
    t.add(option("loop_information_scale", "scale of the loops' information", "", Range::atLeast(0)),
          MS_AT(loop_information_scale));
    t.add(option("quality", "measure the map's sharpness (MME, plane thickness) before and after"), MS_AT(quality));
#undef MS_AT
    return t;
  }();
  return table;
}

std::string RefineStepOptions::validate() const {
  if (std::string p = refineStepOptionTable().check(*this); !p.empty()) return p;
  return refine.validate();
}

RefineStepOptions refineStepOptionsFromJson(const nlohmann::json& options) {
  RefineStepOptions o = refineStepOptionTable().read(options);
  if (const std::string problem = o.validate(); !problem.empty()) throw std::invalid_argument("refine option " + problem);
  return o;
}

nlohmann::json refineStepOptionsToJson(const RefineStepOptions& options) {
  return refineStepOptionTable().write(options);
}

std::unique_ptr<Step> makeRefineStep(const nlohmann::json& options) {
  return std::make_unique<RefineStep>(refineStepOptionsFromJson(options));
}

}  // namespace mapstation::pipeline
