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
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", spec.helpText().c_str());
}

// Lists and points as the text a user types ("1.5,0.5"); a problem keeps the last good value.
bool textWidget(const OptionSpec& spec, nlohmann::json& value) {
  std::string text = value.is_string() ? value.get<std::string>() : OptionSpec::valueText(value);
  if (!ImGui::InputText(label(spec).c_str(), &text, ImGuiInputTextFlags_EnterReturnsTrue)) return false;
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

bool drawOptionWidgets(const std::vector<OptionSpec>& specs, nlohmann::json& values) {
  if (!values.is_object()) values = nlohmann::json::object();
  bool changed = false;
  for (const OptionSpec& spec : specs) {
    if (spec.ignored) continue;
    ImGui::PushID(spec.name.c_str());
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
        if (ImGui::Checkbox(label(spec).c_str(), &v)) {
          value = v;
          edited = true;
        }
        break;
      }
      case Kind::Integer: {
        int v = static_cast<int>(value.get<long long>());
        const bool used = both_ends ? ImGui::SliderInt(label(spec).c_str(), &v, static_cast<int>(*spec.range.min),
                                                       static_cast<int>(*spec.range.max), "%d", ImGuiSliderFlags_AlwaysClamp)
                                    : ImGui::InputInt(label(spec).c_str(), &v);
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
          used = ImGui::SliderScalar(label(spec).c_str(), ImGuiDataType_Double, &v, &lo, &hi, "%.4g",
                                     ImGuiSliderFlags_AlwaysClamp);
        } else {
          used = ImGui::InputDouble(label(spec).c_str(), &v, 0.0, 0.0, "%.6g");
        }
        if (used) {
          value = keepWithinSpec(spec, v);
          edited = true;
        }
        break;
      }
      case Kind::Choice: {
        const std::string current = value.get<std::string>();
        if (ImGui::BeginCombo(label(spec).c_str(), current.c_str())) {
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
        if (ImGui::InputText(label(spec).c_str(), &v)) {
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
    if (edited) {
      store(values, spec.name, value);
      changed = true;
    }
    ImGui::PopID();
  }
  return changed;
}

}  // namespace mapstation::gui
