#pragma once
// A step's parameters in its panel (#18): the option widgets (option_widgets.hpp) are the editor,
// the session's settings as JSON are folded away under "advanced (JSON)"; both edit the same text,
// so either shows what the other changed. "Apply parameters" turns the text into one undoable
// patch of session.settings[step], and nothing at all when it equals the settings.
#include <string>

#include "mapstation/gui/panels.hpp"

namespace mapstation::gui {

// The height of the widgets' scrolling box. Loops (its section open from the start, the loop
// table under it): that of the five-line JSON box it replaced, so the table and the sections below
// keep their place (operators, tests and the soak click where they were). The other steps'
// sections open on demand: ten lines.
float stepParameterBoxHeight(const std::string& step);

// Hit boxes: "<step>/options" (the widgets' box), "<step>/option/<name>" (+ "/reset", "/name"),
// "<step>/advanced" (the JSON node), "<step>/json" (its text, when open), "<step>/apply",
// "<step>/revert", "<step>/pending" (the "not applied" note, when shown).
void drawStepParameters(const std::string& step, const PanelContext& context, PanelState& state, UiCommands& commands);

}  // namespace mapstation::gui
