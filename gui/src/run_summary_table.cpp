#include "mapstation/gui/run_summary_table.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

constexpr std::size_t kLongText = 48;   // longer values are cut, the whole in the tooltip
constexpr std::size_t kShortList = 3;   // up to this many entries are listed, more summarised
constexpr int kVisibleRows = 10;        // the table scrolls beyond

// The suffixes the steps give their figures' names ("free_area_m2"), longest first where one
// ends another ("_ms" before "_s").
const std::pair<const char*, const char*> kSuffixes[] = {
    {"_m2", "m2"}, {"_m3", "m3"}, {"_deg", "deg"}, {"_rad", "rad"}, {"_ms", "ms"},
    {"_mps", "m/s"}, {"_mb", "MB"}, {"_pct", "%"}, {"_percent", "%"}, {"_m", "m"}, {"_s", "s"},
};

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string scalarText(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return v.dump();
  if (v.is_number()) return formatFigure(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "none";
  return v.dump();
}

void cutLong(SummaryRow& row) {
  if (row.value.size() <= kLongText) return;
  row.detail = row.value;
  row.value = row.value.substr(0, kLongText - 3) + "...";
}

void arrayRow(const nlohmann::json& array, SummaryRow& row) {
  if (array.empty()) {
    row.value = "none";
    return;
  }
  const bool numbers = std::all_of(array.begin(), array.end(), [](const nlohmann::json& v) { return v.is_number(); });
  if (array.size() <= kShortList && std::none_of(array.begin(), array.end(), [](const nlohmann::json& v) { return v.is_structured(); })) {
    for (const auto& v : array) row.value += (row.value.empty() ? "" : ", ") + scalarText(v);
    cutLong(row);
    return;
  }
  if (numbers) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& v : array) {
      const double x = v.get<double>();
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      row.series.push_back(static_cast<float>(x));
    }
    row.value = std::to_string(array.size()) + " values, " + formatFigure(lo) + ".." + formatFigure(hi);
    return;
  }
  row.value = std::to_string(array.size()) + (array.front().is_object() ? " entries" : " items");
  row.detail = array.dump().substr(0, 400);
}

void collect(const nlohmann::json& object, const std::string& prefix, std::vector<SummaryRow>& rows) {
  for (const auto& [key, value] : object.items()) {
    const std::string dotted = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object() && !value.empty()) {
      collect(value, dotted, rows);
      continue;
    }
    SummaryRow row;
    row.key = dotted;
    auto [name, unit] = splitUnit(key);
    row.name = prefix.empty() ? name : prefix + "." + name;
    row.unit = unit;
    if (value.is_array()) {
      arrayRow(value, row);
    } else if (value.is_object()) {
      row.value = "none";
    } else {
      row.value = scalarText(value);
      cutLong(row);
    }
    rows.push_back(std::move(row));
  }
}

}  // namespace

std::string formatFigure(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";
  const double a = std::fabs(value);
  char buffer[48];
  if (a >= 1e9 || a < 1e-3) {
    std::snprintf(buffer, sizeof buffer, "%.3e", value);
  } else if (a >= 1e4) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.4g", value);
  }
  return buffer;
}

std::pair<std::string, std::string> splitUnit(const std::string& key) {
  if (key == "seconds") return {key, "s"};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (endsWith(key, suffix)) return {key.substr(0, key.size() - std::string(suffix).size()), unit};
  }
  return {key, ""};
}

std::vector<SummaryRow> summaryRows(const nlohmann::json& figures) {
  std::vector<SummaryRow> rows;
  if (figures.is_object()) collect(figures, "", rows);
  return rows;
}

void drawRunSummary(const std::string& step, const std::string& text, const nlohmann::json& figures, PanelState& state) {
  ImGui::TextWrapped("last run: %s", text.c_str());
  drawSummaryTable(step, figures, state);
}

void drawSummaryTable(const std::string& step, const nlohmann::json& figures, PanelState& state) {
  const std::vector<SummaryRow> rows = summaryRows(figures);
  if (rows.empty()) return;
  const float row_height = ImGui::GetTextLineHeightWithSpacing() + 2.f;
  const float height = row_height * static_cast<float>(std::min<int>(kVisibleRows, static_cast<int>(rows.size()) + 1)) + 4.f;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_BordersOuter |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp;
  if (!ImGui::BeginTable("run_summary", 3, flags, ImVec2(0, height))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("figure", ImGuiTableColumnFlags_WidthStretch, 0.6f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.4f);
  ImGui::TableSetupColumn("unit", ImGuiTableColumnFlags_WidthFixed);
  ImGui::TableHeadersRow();
  for (const SummaryRow& row : rows) {
    ImGui::PushID(row.key.c_str());
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextUnformatted(row.name.c_str());
    const ImVec2 top_left = ImGui::GetItemRectMin();
    float bottom = ImGui::GetItemRectMax().y;
    ImGui::TableSetColumnIndex(1);
    ImGui::TextUnformatted(row.value.c_str());
    if (!row.detail.empty()) tooltip(row.detail.c_str());
    bottom = std::max(bottom, ImGui::GetItemRectMax().y);
    if (!row.series.empty()) {
      ImGui::PlotLines("##series", row.series.data(), static_cast<int>(row.series.size()), 0, nullptr, FLT_MAX, FLT_MAX,
                       ImVec2(-FLT_MIN, 28.f));
      bottom = std::max(bottom, ImGui::GetItemRectMax().y);
    }
    ImGui::TableSetColumnIndex(2);
    ImGui::TextUnformatted(row.unit.c_str());
    const float right = ImGui::GetItemRectMin().x + std::max(ImGui::GetItemRectSize().x, 1.f);
    state.hit_boxes[step + "/summary/" + row.key] = {top_left.x, top_left.y, right, bottom};
    ImGui::PopID();
  }
  ImGui::EndTable();
  record(state, step + "/summary");
}

}  // namespace mapstation::gui
