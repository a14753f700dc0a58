#include "mapstation/gui/option_widgets.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace mapstation::gui {
namespace {

using options::Kind;
using options::OptionSpec;

// The value at a dotted name, or nullptr.
nlohmann::json* find(nlohmann::json& values, const std::string& name) {
  nlohmann::json* at = &values;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = name.find('.', start);
    const std::string key = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
    if (dot == std::string::npos) return at;
    start = dot + 1;
  }
}

void store(nlohmann::json& values, const std::string& name, nlohmann::json value) {
  nlohmann::json* at = &values;
  std::string rest = name;
  for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
    at = &(*at)[rest.substr(0, dot)];
  }
  (*at)[rest] = std::move(value);
}

std::string label(const OptionSpec& spec) {
  return spec.unit.empty() ? spec.name : spec.name + " [" + spec.unit + "]";
}

void tooltipFor(const OptionSpec& spec) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", spec.helpText().c_str());
}

// Lists and points as the text a user types ("1.5,0.5"); a problem keeps the last good value.
bool textWidget(const OptionSpec& spec, nlohmann::json& value) {
  std::string text = value.is_string() ? value.get<std::string>() : OptionSpec::valueText(value);
  if (!ImGui::InputText("##value", &text, ImGuiInputTextFlags_EnterReturnsTrue)) return false;
  nlohmann::json parsed;
  if (!spec.parse(text, &parsed).empty()) return false;
  value = parsed;
  return true;
}

}  // namespace

nlohmann::json keepWithinSpec(const OptionSpec& spec, const nlohmann::json& typed) {
  switch (spec.kind) {
    case Kind::Integer: {
      double v = typed.is_number() ? typed.get<double>() : spec.default_value.get<double>();
      v = spec.range.clamp(std::round(v));
      // An exclusive bound clamps to just inside it: the nearest whole number inside.
      if (spec.range.min && v <= *spec.range.min && spec.range.min_exclusive) v = std::floor(*spec.range.min) + 1.0;
      if (spec.range.max && v >= *spec.range.max && spec.range.max_exclusive) v = std::ceil(*spec.range.max) - 1.0;
      return static_cast<long long>(v);
    }
    case Kind::Number:
      return spec.range.clamp(typed.is_number() ? typed.get<double>() : spec.default_value.get<double>());
    case Kind::Choice:
      if (typed.is_string() && std::find(spec.choices.begin(), spec.choices.end(), typed.get<std::string>()) != spec.choices.end()) {
        return typed;
      }
      return spec.default_value;
    case Kind::Bool:
      return typed.is_boolean() ? typed : spec.default_value;
    default:
      return typed;
  }
}

bool drawOptionWidgets(const std::vector<OptionSpec>& specs, nlohmann::json& values, const OptionWidgetBoxes& record) {
  if (!values.is_object()) values = nlohmann::json::object();
  auto recordItem = [&record](const std::string& name) {
    if (!record.boxes) return;
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    (*record.boxes)[record.prefix + name] = {a.x, a.y, b.x, b.y};
  };
  // The names take what the values leave: a 400 px panel shows "max_floor_slope_deg [deg]" and a
  // slider beside it; the reset button keeps its own width.
  if (!ImGui::BeginTable("option_widgets", 3, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) return false;
  ImGui::TableSetupColumn("option", ImGuiTableColumnFlags_WidthStretch, 0.48f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.52f);
  ImGui::TableSetupColumn("reset", ImGuiTableColumnFlags_WidthFixed);
  bool changed = false;
  for (const OptionSpec& spec : specs) {
    if (spec.ignored) continue;
    ImGui::PushID(spec.name.c_str());
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(label(spec).c_str());
    tooltipFor(spec);
    recordItem(spec.name + "/name");
    ImGui::TableSetColumnIndex(1);
    ImGui::SetNextItemWidth(-FLT_MIN);
    const nlohmann::json* stored = find(values, spec.name);
    nlohmann::json value = stored ? *stored : spec.default_value;
    // A value out of bounds (a hand-edited file) is shown, and kept, within them.
    const nlohmann::json kept = keepWithinSpec(spec, value);
    bool edited = stored && kept != value;
    value = kept;
    const bool both_ends = spec.range.min && spec.range.max;
    switch (spec.kind) {
      case Kind::Bool: {
        bool v = value.get<bool>();
        if (ImGui::Checkbox("##value", &v)) {
          value = v;
          edited = true;
        }
        break;
      }
      case Kind::Integer: {
        int v = static_cast<int>(value.get<long long>());
        const bool used = both_ends ? ImGui::SliderInt("##value", &v, static_cast<int>(*spec.range.min),
                                                       static_cast<int>(*spec.range.max), "%d", ImGuiSliderFlags_AlwaysClamp)
                                    : ImGui::InputInt("##value", &v);
        if (used) {
          value = keepWithinSpec(spec, v);
          edited = true;
        }
        break;
      }
      case Kind::Number: {
        double v = value.get<double>();
        bool used = false;
        if (both_ends) {
          const double lo = *spec.range.min, hi = *spec.range.max;
          used = ImGui::SliderScalar("##value", ImGuiDataType_Double, &v, &lo, &hi, "%.4g", ImGuiSliderFlags_AlwaysClamp);
        } else {
          used = ImGui::InputDouble("##value", &v, 0.0, 0.0, "%.6g");
        }
        if (used) {
          value = keepWithinSpec(spec, v);
          edited = true;
        }
        break;
      }
      case Kind::Choice: {
        const std::string current = value.get<std::string>();
        if (ImGui::BeginCombo("##value", current.c_str())) {
          for (const std::string& option : spec.choices) {
            if (ImGui::Selectable(option.c_str(), option == current) && option != current) {
              value = option;
              edited = true;
            }
          }
          ImGui::EndCombo();
        }
        break;
      }
      case Kind::Text: {
        std::string v = value.is_string() ? value.get<std::string>() : std::string();
        if (ImGui::InputText("##value", &v)) {
          value = v;
          edited = true;
        }
        break;
      }
      case Kind::NumberList:
      case Kind::Point2:
        edited = textWidget(spec, value) || edited;
        break;
    }
    tooltipFor(spec);
    recordItem(spec.name);
    // Reset to the default: stored as the default value itself, so the JSON shows what runs.
    ImGui::TableSetColumnIndex(2);
    const bool at_default = value == spec.default_value;
    ImGui::BeginDisabled(at_default);
    if (ImGui::SmallButton("reset")) {
      value = spec.default_value;
      edited = true;
    }
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
      const std::string tip = (at_default ? "at the default, " : "back to the default, ") + OptionSpec::valueText(spec.default_value);
      ImGui::SetTooltip("%s", tip.c_str());
    }
    recordItem(spec.name + "/reset");
    if (edited) {
      store(values, spec.name, value);
      changed = true;
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
  return changed;
}

}  // namespace mapstation::gui
