#include "mapstation/posegraph/options.hpp"

#include <cmath>

namespace mapstation::posegraph {

const char* linearSolverName(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::Auto: return "auto";
    case LinearSolverType::Cholmod: return "cholmod";
    case LinearSolverType::EigenLDLT: return "eigen-ldlt";
  }
  return "auto";
}

std::optional<LinearSolverType> linearSolverFromName(const std::string& name) {
  if (name == "auto") return LinearSolverType::Auto;
  if (name == "cholmod") return LinearSolverType::Cholmod;
  if (name == "eigen-ldlt" || name == "eigen") return LinearSolverType::EigenLDLT;
  return std::nullopt;
}

const char* fillOrderingName(FillOrdering ordering) {
  switch (ordering) {
    case FillOrdering::BlockAmd: return "block-amd";
    case FillOrdering::BlockNestedDissection: return "block-nesdis";
    case FillOrdering::CholmodDefault: return "cholmod";
  }
  return "block-amd";
}

std::optional<FillOrdering> fillOrderingFromName(const std::string& name) {
  if (name == "block-amd") return FillOrdering::BlockAmd;
  if (name == "block-nesdis") return FillOrdering::BlockNestedDissection;
  if (name == "cholmod") return FillOrdering::CholmodDefault;
  return std::nullopt;
}

const char* initializationName(Initialization init) {
  switch (init) {
    case Initialization::File: return "file";
    case Initialization::Odometry: return "odometry";
    case Initialization::Chordal: return "chordal";
  }
  return "file";
}

std::optional<Initialization> initializationFromName(const std::string& name) {
  if (name == "file") return Initialization::File;
  if (name == "odometry") return Initialization::Odometry;
  if (name == "chordal") return Initialization::Chordal;
  return std::nullopt;
}

std::string OptimizerOptions::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (max_iterations < 0) return "max_iterations must be >= 0";
  if (!non_negative(function_tolerance)) return "function_tolerance must be >= 0";
  if (!non_negative(gradient_tolerance)) return "gradient_tolerance must be >= 0";
  if (!non_negative(step_tolerance)) return "step_tolerance must be >= 0";
  if (!positive(initial_lambda)) return "initial_lambda must be > 0";
  if (!positive(min_diagonal) || !positive(max_diagonal) || min_diagonal > max_diagonal) {
    return "min_diagonal and max_diagonal must be > 0 with min_diagonal <= max_diagonal";
  }
  if (!positive(max_lambda) || max_lambda < initial_lambda) return "max_lambda must be >= initial_lambda";
  if (max_consecutive_rejections < 1) return "max_consecutive_rejections must be >= 1";
  if (threads < 0) return "threads must be >= 0 (0 = all hardware threads)";
  if (!positive(robust.scale)) return "robust.scale must be > 0";
  if (!(min_information_eigen_ratio > 0.0 && min_information_eigen_ratio < 1.0)) {
    return "min_information_eigen_ratio must be in (0, 1)";
  }
  if (!std::isfinite(suspect_chi2)) return "suspect_chi2 must be finite";
  return {};
}

}  // namespace mapstation::posegraph
