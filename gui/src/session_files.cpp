// The session's grid and plan as the scene draws them (SessionFiles), the plan CSV reader, and
// the one numbering of grid layer revisions.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mapstation/gui/session_scene.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/plan_csv.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::gui {
using session::Session;

std::uint64_t nextGridLayerRevision() {
  static std::atomic<std::uint64_t> next{1};
  return next++;
}

std::vector<Eigen::Vector3d> readPlanCsv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::IoError(file, "", "cannot open the plan file");
  std::stringstream text;
  text << in.rdbuf();
  return parsePlanCsv(text.str(), file);
}

std::vector<Eigen::Vector3d> parsePlanCsv(const std::string& text, const std::filesystem::path& file) {
  const session::PlanCsvRows rows = session::parsePlanCsv(text, file);
  std::vector<Eigen::Vector3d> points;
  points.reserve(rows.xy.size());
  for (std::size_t i = 0; i < rows.xy.size(); ++i) points.emplace_back(rows.xy[i].x(), rows.xy[i].y(), rows.z.empty() ? 0.0 : rows.z[i]);
  return points;
}

void SessionFiles::refresh(const Session& session) {
  const void* source = session.grid_data.get();
  const bool other_grid = grid_file != session.grid_map || source != grid_source ||
                          (!source && grid_source_revision != session.revisions.grid);
  if (other_grid) {
    grid_file = session.grid_map;
    grid_source = source;
    grid_source_revision = session.revisions.grid;
    grid_revision = nextGridLayerRevision();
    grid.reset();
    grid_error.clear();
    if (!session.grid_map.empty()) {
      try {
        // A grid the session does not hold is read for display only (the editor reads it into
        // the session when it edits).
        if (session.grid_data) {
          grid = session.grid_data->grid;
        } else {
          grid = session::gridOf(session)->grid;
        }
      } catch (const std::exception& e) {
        grid_error = e.what();
      }
    }
  }
  if (plan_revision != session.revisions.plan || plan_file != session.plan) {
    plan_revision = session.revisions.plan;
    plan_file = session.plan;
    plan.clear();
    plan_error.clear();
    plan_report = nullptr;
    if (!session.plan.empty()) {
      try {
        const auto data = session::planOf(session);
        plan = parsePlanCsv(data->csv, session.resolve(session.plan));
        plan_report = data->report;
      } catch (const std::exception& e) {
        plan_error = e.what();
      }
    }
  }
}

}  // namespace mapstation::gui
