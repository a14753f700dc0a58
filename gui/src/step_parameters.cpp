#include "step_parameters.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <stdexcept>

#include "mapstation/gui/option_widgets.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

nlohmann::json parseObject(const std::string& text) {
  nlohmann::json parsed = nlohmann::json::parse(text.empty() ? "{}" : text, nullptr, false);
  return parsed.is_object() ? parsed : nlohmann::json();  // null: not an object
}

// The settings as text, dumped once per settings revision (not every frame). When they changed
// (applied, undone, another session) and the text still showed the settings before, the text
// follows them; text edited and not applied stays as typed.
const std::string& settingsText(const std::string& step, const PanelContext& c, PanelState& state) {
  auto& text = state.options_text[step];
  auto& dumped = state.settings_dump[step];
  const std::string revision = c.session.folder.string() + "#" + std::to_string(c.session.revisions.settings);
  if (dumped.first != revision || dumped.second.empty()) {
    const auto it = c.session.settings.find(step);
    const std::string now = it == c.session.settings.end() ? "{}" : it->dump(2);
    const bool followed = text.empty() || (!dumped.second.empty() && parseObject(text) == parseObject(dumped.second));
    dumped = {revision, now};
    if (followed) text = now;
  }
  if (text.empty()) text = dumped.second;
  return dumped.second;
}

void apply(const std::string& step, const PanelContext& c, PanelState& state, UiCommands& commands) {
  const std::string& text = state.options_text[step];
  try {
    nlohmann::json parsed = text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
    if (!parsed.is_object()) throw std::invalid_argument("parameters must be a JSON object");
    // Validate by building the step, so a typo is refused here rather than at Run.
    if (c.registry.isImplemented(step)) c.registry.create(step, parsed);
    const auto it = c.session.settings.find(step);
    const bool unchanged = it == c.session.settings.end() ? parsed.empty() : *it == parsed;
    if (unchanged) {
      state.addLog(LogLevel::Info, "parameters of " + step + " unchanged: nothing to apply");
    } else {
      session::SessionPatch patch;
      patch.settings[step] = parsed;
      commands.edits.push_back(session::makePatchCommand("parameters of " + step, std::move(patch)));
    }
    state.options_error.erase(step);
  } catch (const std::exception& e) {
    state.options_error[step] = e.what();
  }
}

}  // namespace

float stepParameterBoxHeight(const std::string& step) { return ImGui::GetTextLineHeight() * (step == "loops" ? 5.f : 10.f); }

void drawStepParameters(const std::string& step, const PanelContext& c, PanelState& state, UiCommands& commands) {
  const std::string& current = settingsText(step, c, state);
  std::string& text = state.options_text[step];
  nlohmann::json edited = parseObject(text);

  // The widgets: one row per option of the step's table, in a box that scrolls.
  ImGui::BeginChild("options", ImVec2(-1, stepParameterBoxHeight(step)), true);
  if (edited.is_object()) {
    if (drawOptionWidgets(c.registry.optionSpecs(step), edited, {&state.hit_boxes, step + "/option/"})) text = edited.dump(2);
  } else {
    ImGui::TextWrapped("the JSON under \"advanced\" is not a JSON object: fix it there (or Revert) to edit with the widgets");
  }
  ImGui::EndChild();
  record(state, step + "/options");

  const bool advanced = ImGui::TreeNode("advanced (JSON)");
  record(state, step + "/advanced");
  if (advanced) {
    ImGui::InputTextMultiline("##json", &text, ImVec2(-1, ImGui::GetTextLineHeight() * 8));
    record(state, step + "/json");
    ImGui::TreePop();
  }

  // A settings change while a job runs would make its result stale: Apply waits for it.
  ImGui::BeginDisabled(c.job.running);
  if (ImGui::Button("Apply parameters")) apply(step, c, state, commands);
  record(state, step + "/apply");
  ImGui::EndDisabled();
  if (c.job.running) tooltip("a job is running: parameters apply when it has ended");
  ImGui::SameLine();
  if (ImGui::Button("Revert")) text = current;
  record(state, step + "/revert");
  tooltip("back to the session's parameters");
  // Edited and not applied yet: said on the buttons' line (no new line, the layout stays).
  if (edited.is_object() && edited != parseObject(current)) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "not applied");
    record(state, step + "/pending");
  }
  if (state.options_error.count(step)) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", state.options_error[step].c_str());
}

}  // namespace mapstation::gui
