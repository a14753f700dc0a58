#pragma once
// The JSON report of one registration (`mapstation register --json`), built in core beside the
// pose graph's (posegraph::summaryJson) so every tool that registers writes the same fields.
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/registration/register_clouds.hpp"

namespace mapstation::pipeline {

// source, target, method, status, message, T_target_source (16 numbers, row by row), fitness,
// inlier_rmse_m, inliers, iterations, source_points, target_points, voxel_size, threads,
// preprocessing_ms, registration_ms, information (36 numbers).
nlohmann::json registrationReportJson(const registration::RegistrationResult& result, const std::string& source,
                                      const std::string& target, const registration::RegistrationOptions& options);

}  // namespace mapstation::pipeline
