#pragma once
// The Summary as JSON (for `mapstation posegraph --json` and the batch step's figures).
#include <nlohmann/json.hpp>

#include "mapstation/posegraph/summary.hpp"

namespace mapstation::posegraph {

// Every field; the per-iteration log when with_iterations; at most max_suspects suspects.
nlohmann::json summaryJson(const Summary& summary, bool with_iterations = true, std::size_t max_suspects = 100);

}  // namespace mapstation::posegraph
