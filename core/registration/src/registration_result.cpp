#include "mapstation/registration/registration_result.hpp"

#include <cmath>
#include <cstdio>

namespace mapstation::registration {

const char* registrationStatusName(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::NotRun: return "not-run";
    case RegistrationStatus::Converged: return "converged";
    case RegistrationStatus::MaxIterations: return "max-iterations";
    case RegistrationStatus::EmptyInput: return "empty-input";
    case RegistrationStatus::TooFewPoints: return "too-few-points";
    case RegistrationStatus::Degenerate: return "degenerate";
    case RegistrationStatus::TooFewCorrespondences: return "too-few-correspondences";
    case RegistrationStatus::NumericalFailure: return "numerical-failure";
    case RegistrationStatus::InvalidOptions: return "invalid-options";
  }
  return "?";
}

common::RunSummary RegistrationResult::run() const {
  common::RunSummary out;
  switch (status) {
    case RegistrationStatus::NotRun: out.status = common::RunStatus::NotRun; break;
    case RegistrationStatus::Converged: out.status = common::RunStatus::Converged; break;
    case RegistrationStatus::MaxIterations: out.status = common::RunStatus::Stopped; break;
    default: out.status = common::RunStatus::Failed; break;
  }
  out.termination = registrationStatusName(status);
  out.message = message;
  out.iterations_given = max_iterations;
  out.iterations_used = iterations;
  out.threads_given = threads_given;
  out.threads_used = threads_used;
  out.seconds = (preprocessing_ms + registration_ms) / 1000.0;
  out.phases = {{"preprocessing", preprocessing_ms / 1000.0}, {"registration", registration_ms / 1000.0}};
  return out;
}

std::string RegistrationResult::summary() const {
  const Eigen::Vector3d t = T_target_source.translation();
  const double angle = Eigen::AngleAxisd(T_target_source.linear()).angle() * 180.0 / M_PI;
  char line[400];
  std::snprintf(line, sizeof line,
                "%s %s: %d iterations, fitness %.3f, inlier rmse %.4f m, t = (%.4f, %.4f, %.4f) m, rotation %.3f deg, "
                "%zu/%zu points, %.1f + %.1f ms, %d thread%s",
                method.empty() ? "registration" : method.c_str(), registrationStatusName(status), iterations, fitness,
                inlier_rmse, t.x(), t.y(), t.z(), angle, source_points, target_points, preprocessing_ms,
                registration_ms, threads_used, threads_used == 1 ? "" : "s");
  std::string text = line;
  if (!usable()) text += " (" + message + ")";
  return text;
}

}  // namespace mapstation::registration
