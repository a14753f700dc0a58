#include "mapstation/pipeline/registration_report.hpp"

#include <vector>

namespace mapstation::pipeline {

nlohmann::json registrationReportJson(const registration::RegistrationResult& r, const std::string& source,
                                      const std::string& target, const registration::RegistrationOptions& options) {
  std::vector<double> matrix, information;
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) matrix.push_back(r.T_target_source.matrix()(row, col));
  }
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 6; ++col) information.push_back(r.information(row, col));
  }
  return {{"source", source},
          {"target", target},
          {"method", r.method},
          {"status", registration::registrationStatusName(r.status)},
          {"message", r.message},
          {"T_target_source", matrix},
          {"fitness", r.fitness},
          {"inlier_rmse_m", r.inlier_rmse},
          {"inliers", r.inliers},
          {"iterations", r.iterations},
          {"source_points", r.source_points},
          {"target_points", r.target_points},
          {"voxel_size", options.voxel_size},
          {"threads", r.threads_used},
          {"preprocessing_ms", r.preprocessing_ms},
          {"registration_ms", r.registration_ms},
          {"information", information}};
}

}  // namespace mapstation::pipeline
