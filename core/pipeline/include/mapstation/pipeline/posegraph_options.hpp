#pragma once
// The pose-graph step's options and their field table, public so `mapstation posegraph` (a
// file-level tool over the same solver) takes its flags from the same table.
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/options/option_table.hpp"
#include "mapstation/posegraph/optimizer.hpp"

namespace mapstation::pipeline {

struct PosegraphStepOptions {
  posegraph::OptimizerOptions solver = withStepKernelScale();
  std::string init = "chordal";  // poses | odometry | chordal

  // The step's (and `mapstation posegraph`'s) kernel scale is 3 sigmas, not the library's 1: it
  // was set so since the first build; declared here so help and the JSON settings show it.
  static posegraph::OptimizerOptions withStepKernelScale() {
    posegraph::OptimizerOptions o;
    o.robust.scale = 3.0;
    return o;
  }
};
// The field table (param, init, robust, robust_scale, solver, max_iterations, threads); the
// command `mapstation posegraph` takes its flags from it too.
const options::OptionTable<PosegraphStepOptions>& posegraphStepOptionTable();
PosegraphStepOptions posegraphStepOptionsFromJson(const nlohmann::json& options);

}  // namespace mapstation::pipeline
