#pragma once
// The pipeline step "posegraph": optimizes the session's pose graph and writes the Optimized
// pose of every scan in it. Vertices: the scans with an odometry pose (else an initial pose);
// edges: session.edges (any kind) plus the loop closures with status "accepted". The session
// keeps information over the tangent (x, y, z, rx, ry, rz); it is converted to g2o's error
// (pose_export.hpp). The first scan is fixed (the gauge) at its pose.
#include <memory>
#include <nlohmann/json.hpp>

#include "mapstation/pipeline/posegraph_options.hpp"
#include "mapstation/pipeline/step.hpp"

namespace mapstation::pipeline {

// Options (all optional): "param" (tait-bryan | quaternion | rodrigues), "init" (poses | odometry
// | chordal; poses = the session's current poses), "robust" (none | huber | cauchy),
// "robust_scale", "solver" (auto | cholmod | eigen-ldlt), "max_iterations", "threads". Unknown keys and
// bad values throw std::invalid_argument naming the key.
std::unique_ptr<Step> makePosegraphStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
