#pragma once
// A step's options drawn from its field table (core/options): one widget per option, labelled
// with its name and unit, its description and default as the tooltip, and every value kept within
// the option's bounds whatever is typed (Ctrl+click typing 150000 into a 1..6 slider ends at 6).
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mapstation/options/option_table.hpp"

namespace mapstation::gui {

// Where the widgets record their hit boxes (the GUI test driver clicks by name): `prefix` + the
// option's name for its value widget, + "/reset" for its reset-to-default button, + "/name" for
// its label. No map: nothing recorded.
struct OptionWidgetBoxes {
  std::map<std::string, std::array<float, 4>>* boxes = nullptr;
  std::string prefix;
};

// Draws the widgets over `values`, the step's settings object (a missing key shows, and starts
// from, the option's default; dotted names are nested objects), as a table of three columns: the
// name with its unit (the description, range and default as its tooltip), the value's widget, and
// a reset-to-default button (disabled at the default). Returns true when a value changed;
// `values` then holds it, within the bounds. Call between ImGui::Begin and End.
bool drawOptionWidgets(const std::vector<options::OptionSpec>& specs, nlohmann::json& values,
                       const OptionWidgetBoxes& record = {});

// What a widget keeps of a typed value: numbers clamped to the bounds (integers whole), a choice
// one of the choices (else the default). Values of other kinds come back as given.
nlohmann::json keepWithinSpec(const options::OptionSpec& spec, const nlohmann::json& typed);

}  // namespace mapstation::gui
