#pragma once
// The last run of a step as a readable table (#18): its summary line, then one row per figure of
// StepSummary::figures: name, value, unit. Nested objects are flattened with dotted names
// ("kept_proposed_reasons.low_fitness"); numbers get sensible digits; a number array is
// "n values, min..max" with a small plot of them; the unit comes from the name's suffix (the
// steps' convention: free_area_m2, mean_rotation_change_deg, seconds).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/gui/panel_state.hpp"

namespace mapstation::gui {

struct SummaryRow {
  std::string key;     // the dotted JSON path ("kept_proposed_reasons.low_fitness")
  std::string name;    // what the table shows: the key without its unit suffix
  std::string value;   // formatted
  std::string unit;    // "m", "m2", "deg", "s", ...; empty for none
  std::vector<float> series;  // a number array: plotted under its value
  std::string detail;         // the whole value when `value` is cut short (a tooltip); else empty
};

// Four significant digits, no exponent between 0.001 and 1e9: 3.14159 -> "3.142", 1234.56 ->
// "1235", 12345678.9 -> "12345679", 0.000162164 -> "1.622e-04"; non-finite "nan", "inf".
std::string formatFigure(double value);
// The unit a figure's name ends with and the name without it: {"free_area", "m2"}; {name, ""}.
std::pair<std::string, std::string> splitUnit(const std::string& key);
// The rows of `figures` (an object; anything else gives none), in its key order.
std::vector<SummaryRow> summaryRows(const nlohmann::json& figures);

// "last run: <text>" and the table. Hit boxes: "<step>/summary" (the table),
// "<step>/summary/<key>" (a row, name cell to unit cell).
void drawRunSummary(const std::string& step, const std::string& text, const nlohmann::json& figures, PanelState& state);
// The table alone, for panels that write their own headline above it (Pose graph, Plan).
void drawSummaryTable(const std::string& step, const nlohmann::json& figures, PanelState& state);

}  // namespace mapstation::gui
