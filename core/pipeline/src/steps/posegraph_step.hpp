#pragma once
// The pipeline step "posegraph": optimizes the session's pose graph and writes the Optimized
// pose of every scan in it. Vertices: the scans with an odometry pose (else an initial pose);
// edges: session.edges (any kind) plus the loop closures with status "accepted". The session
// keeps information over the tangent (x, y, z, rx, ry, rz); it is converted to g2o's error
// (pose_export.hpp). The first scan is fixed (the gauge) at its pose.
#include <memory>
#include <nlohmann/json.hpp>

#include <string>

#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/step.hpp"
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

// Options (all optional): "param" (tait-bryan | quaternion | rodrigues), "init" (poses | odometry
// | chordal; poses = the session's current poses), "robust" (none | huber | cauchy),
// "robust_scale", "solver" (auto | cholmod | eigen-ldlt), "max_iterations", "threads". Unknown keys and
// bad values throw std::invalid_argument naming the key.
std::unique_ptr<Step> makePosegraphStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
