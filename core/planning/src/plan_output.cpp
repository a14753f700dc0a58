#include "mapstation/planning/plan_output.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <stdexcept>

#include "mapstation/io/png_writer.hpp"

namespace mapstation::planning {

double asWrittenInCsv(double metres) {
  char text[64];
  std::snprintf(text, sizeof text, "%.4f", metres);
  return std::strtod(text, nullptr);
}

std::string planCsv(const CoveragePlan& plan) {
  std::string out = "x,y,t\n";
  char line[96];
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    std::snprintf(line, sizeof line, "%.4f,%.4f,%.3f\n", plan.path[i].x(), plan.path[i].y(), plan.t[i]);
    out += line;
  }
  return out;
}

namespace {

// Heading per vertex: the next segment's direction (zero-length segments skipped), the last
// vertex keeps the previous heading.
std::vector<double> headings(const std::vector<Eigen::Vector2d>& path) {
  std::vector<double> yaw(path.size(), 0.0);
  double last = 0.0;
  bool have = false;
  for (std::size_t i = path.size(); i-- > 0;) {
    std::size_t j = i + 1;
    while (j < path.size() && (path[j] - path[i]).norm() < 1e-9) ++j;
    if (j < path.size()) {
      const Eigen::Vector2d d = path[j] - path[i];
      yaw[i] = std::atan2(d.y(), d.x());
      if (!have) last = yaw[i], have = true;
    } else {
      yaw[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  // Trailing vertices (no segment after them) take the heading they arrived with.
  for (std::size_t i = 0; i < yaw.size(); ++i) {
    if (std::isnan(yaw[i])) yaw[i] = i > 0 ? yaw[i - 1] : last;
  }
  return yaw;
}

double speedAt(const CoveragePlan& plan, std::size_t i) { return i < plan.speed.size() ? plan.speed[i] : 0.0; }

}  // namespace

std::string planRobotPathYaml(const CoveragePlan& plan, const std::string& frame_id) {
  const std::vector<double> yaw = headings(plan.path);
  std::string out = "header:\n  frame_id: " + frame_id + "\nposes:\n";
  char buf[512];
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    const double t = plan.t[i];
    const auto secs = static_cast<long long>(std::floor(t));
    const auto nsecs = static_cast<long long>(std::llround((t - static_cast<double>(secs)) * 1e9));
    std::snprintf(buf, sizeof buf,
                  "  - header: {frame_id: %s, stamp: {secs: %lld, nsecs: %lld}}\n"
                  "    pose:\n      position: {x: %.4f, y: %.4f, z: 0.0}\n"
                  "      orientation: {x: 0.0, y: 0.0, z: %.6f, w: %.6f}\n"
                  "    yaw: %.6f\n    speed: %.4f\n",
                  frame_id.c_str(), secs, std::min<long long>(nsecs, 999999999), plan.path[i].x(), plan.path[i].y(),
                  std::sin(yaw[i] / 2.0), std::cos(yaw[i] / 2.0), yaw[i], speedAt(plan, i));
    out += buf;
  }
  return out;
}

std::string planRobotPathCsv(const CoveragePlan& plan) {
  const std::vector<double> yaw = headings(plan.path);
  std::string out = "x,y,yaw,speed,t\n";
  char line[160];
  for (std::size_t i = 0; i < plan.path.size(); ++i) {
    std::snprintf(line, sizeof line, "%.4f,%.4f,%.6f,%.4f,%.3f\n", plan.path[i].x(), plan.path[i].y(), yaw[i],
                  speedAt(plan, i), plan.t[i]);
    out += line;
  }
  return out;
}

nlohmann::json planReport(const CoveragePlan& plan, const CoveragePlanOptions& options) {
  nlohmann::json j;
  j["planner"] = plan.variant;
  j["coverage_time_s"] = plan.coverage_time_s;
  j["length_m"] = plan.length_m;
  j["turns"] = plan.turns;
  j["covered_fraction"] = plan.covered_fraction;
  j["covered_fraction_before_fill_in"] = plan.covered_before_fill_in;
  j["collisions"] = plan.collisions;
  j["min_clearance_m"] = plan.min_clearance_m;
  j["runtime_s"] = plan.runtime_s;
  j["cpu_s"] = plan.cpu_s;
  j["termination"] = plan.termination;
  j["reachable_area_m2"] = plan.reachable_area_m2;
  j["free_area_m2"] = plan.free_area_m2;
  j["cspace_area_m2"] = plan.cspace_area_m2;
  // Working grid (issue 21): the grid the plan was made on.
  j["working_resolution_m"] = plan.working_resolution > 0.0 ? plan.working_resolution : plan.resolution;
  // The free area left uncovered, by reason (categories in uncovered_area.hpp; they sum to total).
  j["uncovered_m2"] = {{"total", plan.uncovered.total_m2()},
                       {"missed_reachable", plan.uncovered.missed_reachable_m2},
                       {"missed_within_reach", plan.uncovered.missed_within_reach_m2},
                       {"not_connected", plan.uncovered.disconnected_m2},
                       {"too_narrow", plan.uncovered.too_narrow_m2}};
  j["cells"] = plan.decomposition.cell_count;
  j["reeb_edges"] = plan.decomposition.reeb_edges.size();
  j["critical_points"] = plan.decomposition.critical_points;
  j["decomposition_direction_deg"] = plan.decomposition.angle * 180.0 / M_PI;
  nlohmann::json dirs = nlohmann::json::array();
  for (double a : plan.directions) dirs.push_back(a * 180.0 / M_PI);
  j["candidate_directions_deg"] = dirs;
  j["sweep_candidates"] = plan.sweep_candidates;
  j["sweeps_built"] = plan.sweeps_built;
  j["sweep_directions_prescreened"] = plan.sweep_directions_prescreened;
  j["decompositions_tried"] = plan.decompositions_tried;
  j["decompositions_completed"] = plan.decompositions_completed;
  j["polygon_vertices"] = plan.polygon_vertices;
  j["fill_in_runs"] = plan.fill_in_runs;
  j["vertices"] = plan.path.size();
  j["start_snapped"] = plan.start_snapped;
  j["tour"] = {{"cost_s", plan.tour.cost},
               {"initial_cost_s", plan.tour.initial_cost},
               {"generations", plan.tour.generations},
               {"converged", plan.tour.converged},
               {"termination", plan.tour.termination},
               {"seconds", plan.tour.seconds}};
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [name, s] : plan.timings) timings[name] = s;
  j["timings_s"] = timings;
  j["options"] = {{"radius", options.radius},
                  {"v_max", options.limits.v_max},
                  {"a_max", options.limits.a_max},
                  {"sharp_turn_deg", options.limits.sharp_turn_deg},
                  {"overlap", options.overlap},
                  {"seed", options.seed},
                  {"tour_generations", options.tour_generations},
                  {"time_limit_s", options.time_limit_s},
                  {"coverage_target", options.coverage_target}};
  if (options.start) j["options"]["start"] = {options.start->x(), options.start->y()};
  return j;
}

void writePlanImage(const std::filesystem::path& png, const geometry::OccupancyGrid& grid,
                    const std::vector<std::uint8_t>& nogo, const CoveragePlan& plan) {
  const int w = grid.width, h = grid.height;
  const int scale = std::max(1, 1200 / std::max(w, h));
  cv::Mat img(h, w, CV_8UC3);
  const auto& labels = plan.decomposition.label;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      cv::Vec3b c;
      switch (grid.cells[i]) {
        case geometry::Occupancy::Free: c = {255, 255, 255}; break;
        case geometry::Occupancy::Occupied: c = {0, 0, 0}; break;
        default: c = {180, 180, 180}; break;
      }
      if (!labels.empty() && labels[i] >= 0) {
        // A pastel colour per cell from a cheap integer hash.
        const unsigned k = static_cast<unsigned>(labels[i]) * 2654435761u;
        c = {static_cast<std::uint8_t>(150 + (k >> 8) % 100), static_cast<std::uint8_t>(150 + (k >> 16) % 100),
             static_cast<std::uint8_t>(150 + (k >> 24) % 100)};
      }
      if (!nogo.empty() && nogo[i]) c = {static_cast<std::uint8_t>(c[0] / 2), static_cast<std::uint8_t>(c[1] / 2), static_cast<std::uint8_t>(128 + c[2] / 2)};
      img.at<cv::Vec3b>(h - 1 - y, x) = c;
    }
  }
  if (scale > 1) cv::resize(img, img, cv::Size(w * scale, h * scale), 0, 0, cv::INTER_NEAREST);
  const double c = std::cos(plan.origin_yaw), s = std::sin(plan.origin_yaw);
  const auto toImage = [&](const Eigen::Vector2d& p) {
    const double dx = p.x() - plan.origin_x, dy = p.y() - plan.origin_y;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    return cv::Point(static_cast<int>(std::lround(lx / plan.resolution * scale)),
                     static_cast<int>(std::lround((h - ly / plan.resolution) * scale)));
  };
  std::vector<std::uint8_t> in_sweep(plan.path.size(), 0);
  for (const auto& cell : plan.cell_sweeps)
    for (std::size_t v = cell.first_vertex; v < cell.last_vertex && v < in_sweep.size(); ++v) in_sweep[v] = 1;
  const int thick = std::max(1, scale / 2);
  for (std::size_t i = 1; i < plan.path.size(); ++i) {
    const cv::Scalar colour = in_sweep[i - 1] ? cv::Scalar(200, 60, 0) : cv::Scalar(0, 140, 255);
    cv::line(img, toImage(plan.path[i - 1]), toImage(plan.path[i]), colour, thick, cv::LINE_AA);
  }
  if (!plan.path.empty()) cv::circle(img, toImage(plan.path.front()), 4 * thick + 2, cv::Scalar(0, 180, 0), cv::FILLED);
  io::writePng(png, img.cols, img.rows, 3, std::vector<std::uint8_t>(img.datastart, img.dataend), io::ChannelOrder::Bgr);
}

}  // namespace mapstation::planning
