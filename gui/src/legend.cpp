// The 3D view's legend (see legend.hpp): what the scene's colours mean, read off the scene.
#include "legend.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mapstation::gui {
namespace {

ImU32 imColor(const Rgba& c) { return IM_COL32(c[0], c[1], c[2], 255); }

bool hasColor(const LineLayer& layer, const Rgba& color) {
  return std::any_of(layer.vertices.begin(), layer.vertices.end(), [&](const LineVertex& v) { return v.color == color; });
}

void add(Legend& legend, const std::string& name, const Rgba& color) {
  for (const auto& s : legend.swatches) {
    if (s.first == name) return;
  }
  legend.swatches.emplace_back(name, color);
}

std::string number(float v) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(v) >= 100.f ? "%.0f" : "%.2f", static_cast<double>(v));
  return text;
}

}  // namespace

Rgba rampColor(float t) {
  t = std::clamp(t, 0.f, 1.f);
  static const float stops[5][3] = {{0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  const float s = t * 4.f;
  const int i = std::min(3, static_cast<int>(s));
  const float f = s - static_cast<float>(i);
  Rgba c{0, 0, 0, 255};
  for (int k = 0; k < 3; ++k) {
    c[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(255.f * (stops[i][k] + f * (stops[i + 1][k] - stops[i][k]))));
  }
  return c;
}

std::string Legend::text() const {
  std::string names;
  for (const auto& s : swatches) names += (names.empty() ? "" : ", ") + s.first;
  if (!ramp) return names;
  const std::string bar = title + " " + number(min) + " .. " + number(max) + (units.empty() ? "" : " " + units);
  return names.empty() ? bar : bar + "; " + names;
}

Legend legendFor(const Scene& scene, View view) {
  Legend legend;
  // The point colouring: a value ramp, or one hue per scan.
  std::vector<const PointLayer*> coloured;
  for (const auto& layer : scene.points) {
    if (!layer.override_color && layer.points && !layer.points->empty()) coloured.push_back(&layer);
  }
  if (!coloured.empty()) {
    switch (scene.coloring) {
      case PointColoring::Height:
        legend.ramp = true, legend.title = "height", legend.units = "m";
        legend.min = scene.height_range.x(), legend.max = scene.height_range.y();
        break;
      case PointColoring::Intensity:
        legend.ramp = true, legend.title = "intensity", legend.units = "sensor units";
        legend.min = scene.intensity_range.x(), legend.max = scene.intensity_range.y();
        break;
      case PointColoring::Correction:
        legend.ramp = true, legend.title = "correction size", legend.units = "m";
        legend.min = scene.value_range.x(), legend.max = scene.value_range.y();
        break;
      case PointColoring::Scan: {
        const std::size_t shown = std::min<std::size_t>(coloured.size(), 4);
        for (std::size_t i = 0; i < shown; ++i) add(legend, "scan " + std::to_string(coloured[i]->key), coloured[i]->color);
        if (coloured.size() > shown) add(legend, "... one hue per scan (" + std::to_string(coloured.size()) + ")", coloured[shown]->color);
        break;
      }
    }
  }
  for (const auto& layer : scene.points) {
    if (!layer.override_color) continue;
    if (layer.color == palette::kSelectionFrom || layer.color == palette::kSelectionTo) add(legend, "selected scans", palette::kSelectionFrom);
  }
  // The grid's cells.
  if (scene.grid && view != View::Map) {
    add(legend, "free", palette::kFree);
    add(legend, "occupied", palette::kOccupied);
    add(legend, "unknown", palette::kUnknown);
  } else if (scene.grid) {
    add(legend, "grid: occupied", palette::kOccupied);
  }
  // The lines, by the layer keys session_scene.cpp gives them.
  for (const auto& layer : scene.lines) {
    if (layer.vertices.empty()) continue;
    switch (layer.key) {
      case 1: add(legend, "trajectory", palette::kTrajectory); break;
      case 2:
        add(legend, "odometry edges", palette::kOdometryEdge);
        if (hasColor(layer, palette::kSuspectEdge)) add(legend, "suspect edges", palette::kSuspectEdge);
        break;
      case 4:
        if (hasColor(layer, palette::kAcceptedLoop)) add(legend, "accepted loops", palette::kAcceptedLoop);
        if (hasColor(layer, palette::kProposedLoop)) add(legend, "proposed loops", palette::kProposedLoop);
        if (hasColor(layer, palette::kRejectedLoop)) add(legend, "rejected loops", palette::kRejectedLoop);
        break;
      case 5: add(legend, "trajectory", palette::kOdometryEdge); break;
      case 6: case 21: add(legend, "plan path", palette::kPlan); break;
      case 7: add(legend, "before the last optimisation", palette::kBeforeTrajectory); break;
      case 23: add(legend, "robot", palette::kRobot); break;
      default: break;
    }
  }
  return legend;
}

std::array<float, 4> drawLegend(const Legend& legend, const std::array<float, 4>& viewport) {
  if (legend.empty()) return {0.f, 0.f, 0.f, 0.f};
  const ImGuiIO& io = ImGui::GetIO();
  std::array<float, 4> r = viewport;
  if (r[2] <= r[0] || r[3] <= r[1]) r = {0.f, 0.f, io.DisplaySize.x, io.DisplaySize.y};
  const float line = ImGui::GetTextLineHeight(), pad = 8.f, bar_w = 200.f, bar_h = 12.f, swatch = line * 0.8f;
  // Size first: the widest line sets the width.
  const std::string title = legend.title + (legend.units.empty() ? "" : " (" + legend.units + ")");
  float width = legend.ramp ? std::max(bar_w, ImGui::CalcTextSize(title.c_str()).x) : 0.f;
  for (const auto& s : legend.swatches) width = std::max(width, swatch + 6.f + ImGui::CalcTextSize(s.first.c_str()).x);
  float height = legend.ramp ? line + 4.f + bar_h + 2.f + line : 0.f;
  if (legend.ramp && !legend.swatches.empty()) height += 6.f;
  height += static_cast<float>(legend.swatches.size()) * (line + 2.f);
  const ImVec2 b(r[2] - 12.f, r[3] - 12.f), a(b.x - width - 2.f * pad, b.y - height - 2.f * pad);
  ImDrawList* list = ImGui::GetBackgroundDrawList();  // over the 3D view, under the panels
  list->AddRectFilled(a, b, IM_COL32(0, 0, 0, 180), 4.f);
  float y = a.y + pad;
  const float x = a.x + pad;
  if (legend.ramp) {
    list->AddText(ImVec2(x, y), IM_COL32(235, 235, 235, 255), title.c_str());
    y += line + 4.f;
    // Four linear pieces, exactly the shader's five stops.
    for (int i = 0; i < 4; ++i) {
      const ImU32 c0 = imColor(rampColor(i / 4.f)), c1 = imColor(rampColor((i + 1) / 4.f));
      const float x0 = x + bar_w * i / 4.f, x1 = x + bar_w * (i + 1) / 4.f;
      list->AddRectFilledMultiColor(ImVec2(x0, y), ImVec2(x1, y + bar_h), c0, c1, c1, c0);
    }
    y += bar_h + 2.f;
    const std::string lo = number(legend.min), hi = number(legend.max), mid = number(0.5f * (legend.min + legend.max));
    list->AddText(ImVec2(x, y), IM_COL32(235, 235, 235, 255), lo.c_str());
    list->AddText(ImVec2(x + 0.5f * (bar_w - ImGui::CalcTextSize(mid.c_str()).x), y), IM_COL32(235, 235, 235, 255), mid.c_str());
    list->AddText(ImVec2(x + bar_w - ImGui::CalcTextSize(hi.c_str()).x, y), IM_COL32(235, 235, 235, 255), hi.c_str());
    y += line + (legend.swatches.empty() ? 0.f : 6.f);
  }
  for (const auto& [name, color] : legend.swatches) {
    const float top = y + 0.5f * (line - swatch);
    list->AddRectFilled(ImVec2(x, top), ImVec2(x + swatch, top + swatch), imColor(color));
    list->AddRect(ImVec2(x, top), ImVec2(x + swatch, top + swatch), IM_COL32(150, 150, 150, 255));
    list->AddText(ImVec2(x + swatch + 6.f, y), IM_COL32(235, 235, 235, 255), name.c_str());
    y += line + 2.f;
  }
  return {a.x, a.y, b.x, b.y};
}

}  // namespace mapstation::gui
