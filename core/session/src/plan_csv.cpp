#include "mapstation/session/plan_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "mapstation/io/error.hpp"

namespace mapstation::session {
namespace {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
  }
  return cells;
}

bool parseNumber(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

}  // namespace

PlanCsvRows parsePlanCsv(const std::string& text, const std::filesystem::path& file) {
  PlanCsvRows rows;
  int cx = 0, cy = 1, ct = -1, cz = -1;  // without a header: x, y first
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = splitCells(line);
    double v = 0;
    if (!header_seen && rows.xy.empty() && !parseNumber(cells[0], v)) {
      header_seen = true;
      cx = cy = ct = cz = -1;
      for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
        if (cells[i] == "x") cx = i;
        if (cells[i] == "y") cy = i;
        if (cells[i] == "t") ct = i;
        if (cells[i] == "z") cz = i;
      }
      if (cx < 0 || cy < 0) io::failAtLine(file, number, "the header names no x and y columns");
      continue;
    }
    Eigen::Vector2d p;
    double t = 0, z = 0;
    const int last = std::max({cx, cy, ct, cz});
    if (last >= static_cast<int>(cells.size()) || !parseNumber(cells[cx], p.x()) || !parseNumber(cells[cy], p.y()) ||
        (ct >= 0 && !parseNumber(cells[ct], t)) || (cz >= 0 && !parseNumber(cells[cz], z))) {
      io::failAtLine(file, number, ct >= 0 ? "expected numeric x, y, t columns" : "expected numeric x, y columns");
    }
    rows.xy.push_back(p);
    if (ct >= 0) rows.t.push_back(t);
    if (cz >= 0) rows.z.push_back(z);
  }
  return rows;
}

}  // namespace mapstation::session
