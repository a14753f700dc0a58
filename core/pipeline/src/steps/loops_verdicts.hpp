#pragma once
// The loops step's verification of new candidates: the acceptance fitness gate, then the
// consistency check (registration::verifyLoopConsistency) over the gated new candidates and the
// session's accepted loops together. Only new candidates get a decision; accepted loops (auto or
// manual) are context and never change here.
#include <string>
#include <vector>

#include "loops_step.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

struct LoopDecision {
  bool verified = false;
  std::string kind;    // "fitness" (below accept_min_fitness) or a LoopVerdict kind
  std::string reason;  // for the operator, stored in LoopClosure::reason
};

// One decision per candidate. `scans` are the scans the candidates' indices refer to.
std::vector<LoopDecision> decideLoops(const session::Session& snapshot, const std::vector<registration::LoopScan>& scans,
                                      const std::vector<registration::LoopCandidate>& candidates,
                                      const LoopsStepOptions& options);

}  // namespace mapstation::pipeline
