#include <nlohmann/json.hpp>

#include "mapstation/evaluation/evaluation_report.hpp"

namespace mapstation::evaluation {
namespace {

nlohmann::json statisticsJson(const ErrorStatistics& s, const std::string& unit) {
  return {{"rmse_" + unit, s.rmse},     {"mean_" + unit, s.mean}, {"median_" + unit, s.median},
          {"std_" + unit, s.std_dev},   {"min_" + unit, s.min},   {"max_" + unit, s.max},
          {"count", s.count}};
}

}  // namespace

std::string evaluationJson(const EvaluationResult& r) {
  nlohmann::json j;
  j["reference_poses"] = r.reference_poses;
  j["estimate_poses"] = r.estimate_poses;
  j["associated_pairs"] = r.associated_pairs;
  j["association"] = associationMethodName(r.association_method);
  j["max_time_difference_s"] = r.max_time_difference_s;
  j["reference_path_length_m"] = r.reference_path_length_m;

  const Eigen::Matrix3d R = r.alignment.transform.linear();
  const Eigen::Vector3d t = r.alignment.transform.translation();
  j["alignment"] = {
      {"mode", alignmentModeName(r.alignment.mode)},
      {"scale", r.alignment.scale},
      {"rotation", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
      {"translation_m", {t.x(), t.y(), t.z()}},
      {"degenerate", r.alignment.degenerate},
  };

  j["ate_rmse_m"] = r.ate.translation_m.rmse;
  j["ate"] = {{"translation", statisticsJson(r.ate.translation_m, "m")},
              {"rotation", statisticsJson(r.ate.rotation_deg, "deg")}};

  if (r.rpe.available()) {
    j["rpe"] = {
        {"delta", r.rpe.options.delta},
        {"delta_unit", deltaUnitName(r.rpe.options.unit)},
        {"pairs", pairSelectionName(r.rpe.options.pairs)},
        {"pair_count", r.rpe.pairs.size()},
        {"trans_rmse_m", r.rpe.translation_m.rmse},
        {"rot_rmse_deg", r.rpe.rotation_deg.rmse},
        {"translation", statisticsJson(r.rpe.translation_m, "m")},
        {"rotation", statisticsJson(r.rpe.rotation_deg, "deg")},
    };
  } else {
    j["rpe_unavailable"] = "no pose pair " + std::to_string(r.rpe.options.delta) + " " +
                           deltaUnitName(r.rpe.options.unit) + " apart on the reference";
  }

  if (r.kitti.available) {
    nlohmann::json per_length = nlohmann::json::array();
    for (const KittiLengthSummary& s : r.kitti.per_length) {
      per_length.push_back({{"length_m", s.length_m},
                            {"segments", s.segments},
                            {"t_rel_pct", s.t_rel_pct},
                            {"r_rel_deg_per_100m", s.r_rel_deg_per_100m}});
    }
    j["kitti"] = {{"t_rel_pct", r.kitti.t_rel_pct},
                  {"r_rel_deg_per_100m", r.kitti.r_rel_deg_per_100m},
                  {"segments", r.kitti.segments.size()},
                  {"per_length", per_length}};
  } else {
    j["kitti_unavailable"] = r.kitti.message;
  }
  return j.dump(2) + "\n";
}

}  // namespace mapstation::evaluation
