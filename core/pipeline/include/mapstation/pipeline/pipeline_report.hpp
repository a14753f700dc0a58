#pragma once
// What a pipeline run did, for people (an aligned table) and for scripts (JSON).
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/pipeline/pipeline.hpp"

namespace mapstation::pipeline {

// {"ok", "total_seconds", "steps": [{"name", "status", "seconds", "message", "summary",
//  "figures", "timings": [{"phase", "seconds"}], "options"}]}
nlohmann::json reportJson(const PipelineResult& result);

// step | status | time | summary (the message for a step that did not succeed), then a total line.
std::string summaryTable(const PipelineResult& result);

}  // namespace mapstation::pipeline
