#pragma once
// The on-demand step "align" (the GUI's Align button): re-registers the two scans of one loop
// closure with point-to-plane ICP (registration::registerClouds, default options), starting from
// the loop's current measurement. Its Command replaces that loop's measurement, fitness, inlier
// RMSE and method: one undo ("align loop N"). A registration that is not usable changes nothing
// and says why in the summary. It is not part of the batch order: it needs a loop to work on.
#include <memory>
#include <nlohmann/json.hpp>

#include "mapstation/pipeline/step.hpp"

namespace mapstation::pipeline {

// Options: "loop" (required, the id of the loop closure to re-register). Unknown keys, a missing
// or non-integer loop throw std::invalid_argument naming the key.
std::unique_ptr<Step> makeAlignStep(const nlohmann::json& options);

}  // namespace mapstation::pipeline
