#pragma once
// The plan CSV as the plan step writes it ("x,y,t", planning::planCsv) or as another planner gives
// it: a header naming the x and y columns (t and z when there), or no header (x, y first). The one
// reader of it: the GUI's plan layer and animation, the staleness check and the plan exports.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace mapstation::session {

struct PlanCsvRows {
  std::vector<Eigen::Vector2d> xy;  // one per row, map frame metres
  std::vector<double> t;            // s per row; empty when no column is named t
  std::vector<double> z;            // m per row; empty when no column is named z
};

// Blank lines and lines starting with '#' are skipped. Throws io::IoError naming `file` and the
// line when the header names no x and y columns or a row has a missing or non-finite value.
PlanCsvRows parsePlanCsv(const std::string& text, const std::filesystem::path& file);

}  // namespace mapstation::session
