#include "posegraph_step.hpp"

#include <cstdio>
#include <map>
#include <vector>
#include <stdexcept>
#include <string>

#include "mapstation/pipeline/pose_export.hpp"
#include "mapstation/posegraph/initialization.hpp"
#include "mapstation/posegraph/optimizer.hpp"
#include "mapstation/posegraph/summary_json.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::pipeline {
namespace {

using session::PoseSet;
using session::Session;

class PosegraphStep : public Step {
 public:
  explicit PosegraphStep(PosegraphStepOptions options) : options_(std::move(options)) {}
  std::string name() const override { return "posegraph"; }
  nlohmann::json options() const override { return posegraphStepOptionTable().write(options_); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    posegraph::Graph graph;
    graph.dimension = 3;
    posegraph::Values poses;
    for (const session::Scan& scan : snapshot.scans) {
      const auto& pose = scan.odometry ? scan.odometry : scan.initial;
      if (!pose) continue;
      graph.addVertex(scan.id, poses.poses3.empty());  // the first scan is the gauge
      poses.poses3[scan.id] = *pose;
    }
    if (poses.poses3.empty()) throw std::runtime_error("no scan has an odometry or initial pose (run the odometry step)");
    std::size_t skipped = 0, loops = 0;
    std::map<std::size_t, std::size_t> loop_of_edge;  // graph edge index -> index into loop_closures
    const auto add = [&](session::ScanId from, session::ScanId to, const geometry::Pose3& z,
                         const geometry::Matrix6d& info, const std::string& kind) {
      if (!poses.poses3.count(from) || !poses.poses3.count(to) || from == to) {
        ++skipped;
        return false;
      }
      graph.addEdge(posegraph::Edge3{from, to, z, g2oInformationFromTangent(info), std::nullopt, kind});
      return true;
    };
    for (const auto& e : snapshot.edges) add(e.from, e.to, e.measurement, e.information, e.kind);
    for (std::size_t k = 0; k < snapshot.loop_closures.size(); ++k) {
      const auto& l = snapshot.loop_closures[k];
      if (l.status != session::LoopStatus::Accepted) continue;
      ++loops;
      if (add(l.from, l.to, l.measurement, l.information, "loop")) loop_of_edge[graph.edges3.size() - 1] = k;
    }
    if (graph.edges3.empty()) throw std::runtime_error("the session has no pose-graph edges (run the odometry step)");
    progress.report(0.0, "initializing (" + options_.init + ")");
    throwIfCancelled(progress);
    const posegraph::Initialization init = options_.init == "poses"      ? posegraph::Initialization::File
                                           : options_.init == "odometry" ? posegraph::Initialization::Odometry
                                                                         : posegraph::Initialization::Chordal;
    const posegraph::Values start = posegraph::initialValues(graph, poses, init);
    // Each iteration reaches the Progress as data (the GUI's cost plot) and as its text.
    const posegraph::OptimizationResult result = posegraph::optimize(graph, start, options_.solver, &progress);
    throwIfCancelled(progress);
    const posegraph::Summary& s = result.summary;
    if (!s.usable()) throw std::runtime_error("pose-graph optimization failed: " + s.message);

    session::SessionPatch patch;
    auto& optimized = patch.poses[PoseSet::Optimized];
    for (const auto& [id, pose] : result.values.poses3) optimized[id] = pose;
    // Accepted loops the solution disagrees with (suspects: chi2 beyond the 99.9 % quantile, where
    // the robust kernel down-weights them) are flagged for the operator: not verified any more,
    // the reason says why. Their status stays; rejecting is the operator's call.
    std::size_t flagged = 0;
    std::vector<session::LoopClosure> flagged_loops = snapshot.loop_closures;
    for (const posegraph::Suspect& suspect : s.suspects) {
      const auto it = loop_of_edge.find(suspect.edge);
      if (it == loop_of_edge.end()) continue;
      session::LoopClosure& loop = flagged_loops[it->second];
      char note[160];
      std::snprintf(note, sizeof note, "suspect after the pose graph (chi2 %.1f, down-weighted by the robust kernel)", suspect.chi2);
      loop.reason = loop.reason.empty() ? std::string(note) : std::string(note) + "; " + loop.reason;
      loop.verified = false;
      ++flagged;
    }
    if (flagged) patch.loop_closures = std::move(flagged_loops);
    StepResult out;
    out.command = session::makePatchCommand("posegraph", std::move(patch));
    char text[256];
    std::snprintf(text, sizeof text, "%zu poses, %zu edges (%zu accepted loops): chi2 %.6g -> %.6g, %d iterations, %s",
                  graph.vertices.size(), graph.edges3.size(), loops, s.initial_chi2, s.final_chi2, s.iterations,
                  posegraph::terminationName(s.termination));
    out.summary.text = text;
    if (!s.suspects.empty()) out.summary.text += "; " + std::to_string(s.suspects.size()) + " suspect edges";
    if (flagged) out.summary.text += " (" + std::to_string(flagged) + " accepted loops flagged)";
    if (skipped) out.summary.text += "; " + std::to_string(skipped) + " edges without poses at both ends skipped";
    for (const std::string& w : s.warnings) out.summary.text += "; " + w;
    out.summary.figures = posegraph::summaryJson(s, false, 50);
    out.summary.figures["init"] = options_.init;
    out.summary.figures["accepted_loops"] = loops;
    out.summary.figures["flagged_loops"] = flagged;
    out.summary.figures["skipped_edges"] = skipped;
    out.summary.timings = {{"preprocess", s.preprocess_seconds}, {"linearize", s.linearize_seconds + s.assemble_seconds},
                           {"factorize", s.factorize_seconds},   {"evaluate", s.evaluate_seconds}};
    return out;
  }

 private:
  PosegraphStepOptions options_;
};

}  // namespace

const options::OptionTable<PosegraphStepOptions>& posegraphStepOptionTable() {
  using options::option;
  using options::Range;
  using O = PosegraphStepOptions;
  static const options::OptionTable<O> table = [] {
    options::OptionTable<O> t("posegraph", O{});
#define MS_AT(member) [](O& o) -> auto& { return o.member; }
    t.addNamed(options::choice("param", "rotation parameterization", {"tait-bryan", "quaternion", "rodrigues"}),
               MS_AT(solver.parameterization), posegraph::parameterizationName, posegraph::parameterizationFromName);
    t.add(options::choice("init", "start: the session's current poses, the odometry chain, or the chordal relaxation",
                          {"poses", "odometry", "chordal"}),
          MS_AT(init));
    t.addNamed(options::choice("robust", "kernel on every edge", {"none", "huber", "cauchy"}), MS_AT(solver.robust.type),
               posegraph::robustKernelName, posegraph::robustKernelFromName);
    t.add(option("robust_scale", "the kernel's scale", "sigmas", Range::positive()), MS_AT(solver.robust.scale));
    t.addNamed(options::choice("solver", "sparse Cholesky (auto: CHOLMOD when the factor is dense, else Eigen's LDL')",
                               {"auto", "cholmod", "eigen-ldlt"}),
               MS_AT(solver.linear_solver), posegraph::linearSolverName, posegraph::linearSolverFromName);
    t.add(option("max_iterations", "Levenberg-Marquardt iterations", "", Range::atLeast(0)), MS_AT(solver.max_iterations));
    t.add(option("threads", "worker threads (0 = all cores)", "", Range::atLeast(0)), MS_AT(solver.threads));
#undef MS_AT
    return t;
  }();
  return table;
}

PosegraphStepOptions posegraphStepOptionsFromJson(const nlohmann::json& options) {
  PosegraphStepOptions o = posegraphStepOptionTable().read(options);
  if (const std::string problem = o.solver.validate(); !problem.empty()) {
    throw std::invalid_argument("posegraph options: " + problem);
  }
  return o;
}

std::unique_ptr<Step> makePosegraphStep(const nlohmann::json& options) {
  return std::make_unique<PosegraphStep>(posegraphStepOptionsFromJson(options));
}

}  // namespace mapstation::pipeline
