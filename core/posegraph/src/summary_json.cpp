#include "mapstation/posegraph/summary_json.hpp"

#include <algorithm>

namespace mapstation::posegraph {

nlohmann::json summaryJson(const Summary& s, bool with_iterations, std::size_t max_suspects) {
  nlohmann::json j;
  j["termination"] = terminationName(s.termination);
  j["message"] = s.message;
  j["converged"] = s.converged();
  j["usable"] = s.usable();
  j["initial_cost"] = s.initial_cost;
  j["final_cost"] = s.final_cost;
  j["initial_chi2"] = s.initial_chi2;
  j["final_chi2"] = s.final_chi2;
  j["iterations"] = s.iterations;
  j["successful_steps"] = s.successful_steps;
  j["unsuccessful_steps"] = s.unsuccessful_steps;
  j["vertices"] = s.vertices;
  j["free_vertices"] = s.free_vertices;
  j["edges"] = s.edges;
  j["priors"] = s.priors;
  j["parameterization"] = parameterizationName(s.parameterization);
  j["robust_kernel"] = robustKernelName(s.robust.type);
  j["robust_scale"] = s.robust.scale;
  j["linear_solver_given"] = linearSolverName(s.linear_solver_given);
  j["linear_solver_used"] = linearSolverName(s.linear_solver_used);
  j["factor_flops_per_nonzero"] = s.factor_flops_per_nonzero;
  j["threads_given"] = s.threads_given;
  j["threads_used"] = s.threads_used;
  j["non_pd_information"] = s.non_pd_information;
  j["anchored_components"] = s.anchored_components;
  j["warnings"] = s.warnings;
  j["seconds"] = {{"preprocess", s.preprocess_seconds}, {"linearize", s.linearize_seconds},
                  {"assemble", s.assemble_seconds},     {"factorize", s.factorize_seconds},
                  {"evaluate", s.evaluate_seconds},     {"total", s.total_seconds}};
  j["suspect_count"] = s.suspects.size();
  nlohmann::json suspects = nlohmann::json::array();
  for (std::size_t k = 0; k < std::min(max_suspects, s.suspects.size()); ++k) {
    const Suspect& x = s.suspects[k];
    suspects.push_back({{"edge", x.edge}, {"from", x.from}, {"to", x.to}, {"chi2", x.chi2}});
  }
  j["suspects"] = suspects;
  if (with_iterations) {
    nlohmann::json log = nlohmann::json::array();
    for (const IterationSummary& it : s.iteration_log) {
      log.push_back({{"iteration", it.iteration}, {"cost", it.cost}, {"cost_change", it.cost_change},
                     {"gradient_max_norm", it.gradient_max_norm}, {"step_norm", it.step_norm},
                     {"lambda", it.lambda}, {"rho", it.relative_decrease}, {"accepted", it.step_accepted},
                     {"seconds", it.cumulative_seconds}});
    }
    j["iteration_log"] = log;
  }
  return j;
}

}  // namespace mapstation::posegraph
