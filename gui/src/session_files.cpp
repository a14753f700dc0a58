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
#include "mapstation/session/session_parts.hpp"

namespace mapstation::gui {
namespace {

using session::Session;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  return out;
}

bool parseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace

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
  std::istringstream in(text);
  std::vector<Eigen::Vector3d> points;
  int cx = 0, cy = 1, cz = -1;
  std::string line;
  int number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = splitCsv(line);
    double v = 0;
    if (!header_seen && points.empty() && !parseDouble(cells[0], v)) {
      // A header: find the coordinate columns by name.
      header_seen = true;
      cx = cy = cz = -1;
      for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
        if (cells[i] == "x") cx = i;
        if (cells[i] == "y") cy = i;
        if (cells[i] == "z") cz = i;
      }
      if (cx < 0 || cy < 0) throw io::IoError(file, "line " + std::to_string(number), "the header names no x and y columns");
      continue;
    }
    Eigen::Vector3d p(0, 0, 0);
    if (std::max(cx, std::max(cy, cz)) >= static_cast<int>(cells.size()) || !parseDouble(cells[cx], p.x()) ||
        !parseDouble(cells[cy], p.y()) || (cz >= 0 && !parseDouble(cells[cz], p.z()))) {
      throw io::IoError(file, "line " + std::to_string(number), "expected numeric x, y columns");
    }
    points.push_back(p);
  }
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
