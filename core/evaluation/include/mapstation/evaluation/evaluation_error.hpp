#pragma once
// The one error type of the evaluation library: inputs that cannot be compared (counts that
// differ, no matching timestamps, non-finite poses, degenerate alignments) throw it with a
// message that names the problem, so the CLI can print it as a single line.
#include <stdexcept>
#include <string>

namespace mapstation::evaluation {

class EvaluationError : public std::runtime_error {
 public:
  explicit EvaluationError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace mapstation::evaluation
