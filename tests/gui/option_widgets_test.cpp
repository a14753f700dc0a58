// The option widgets (gui/src/option_widgets.cpp) on a headless ImGui context: names and units
// as labels, values kept within the table's bounds whatever is typed, edits written back.
#include <gtest/gtest.h>
#include <imgui.h>

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "mapstation/gui/option_widgets.hpp"
#include "mapstation/pipeline/step_registry.hpp"

namespace ms = mapstation;
using ms::options::OptionSpec;
using ms::options::Range;

namespace {

constexpr int kEnter = 13;

class Imgui : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(800, 600);
    io.DeltaTime = 1.0f / 60.0f;
    io.IniFilename = nullptr;
    io.KeyMap[ImGuiKey_Enter] = kEnter;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  void TearDown() override { ImGui::DestroyContext(); }

  // One frame with the widgets in a window at the origin; returns whether a value changed.
  bool frame(const std::vector<OptionSpec>& specs, nlohmann::json& values) {
    boxes.clear();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(600, 400));
    ImGui::Begin("options", nullptr, ImGuiWindowFlags_NoDecoration);
    const bool changed = ms::gui::drawOptionWidgets(specs, values, {&boxes, "w/"});
    ImGui::End();
    ImGui::Render();
    return changed;
  }
  ImVec2 centre(const std::string& name) const {
    const auto& b = boxes.at("w/" + name);
    return ImVec2(0.5f * (b[0] + b[2]), 0.5f * (b[1] + b[3]));
  }
  std::map<std::string, std::array<float, 4>> boxes;  // the widgets' hit boxes of the last frame
};

OptionSpec slider() {
  OptionSpec s = ms::options::option("count", "how many", "scans", Range::between(1, 6));
  s.kind = ms::options::Kind::Integer;
  s.default_value = 3;
  return s;
}

}  // namespace

TEST_F(Imgui, CtrlClickTypingIntoASliderEndsWithinItsBounds) {
  const std::vector<OptionSpec> specs = {slider()};
  nlohmann::json values = nlohmann::json::object();
  ImGuiIO& io = ImGui::GetIO();
  frame(specs, values);
  // Ctrl+click the slider (its recorded box) to type a value.
  ASSERT_TRUE(boxes.count("w/count"));
  io.MousePos = centre("count");
  frame(specs, values);
  io.KeyCtrl = true;
  io.MouseDown[0] = true;
  frame(specs, values);
  io.MouseDown[0] = false;
  io.KeyCtrl = false;
  frame(specs, values);
  ASSERT_TRUE(ImGui::GetIO().WantTextInput) << "Ctrl+click did not open the slider's text input";
  // The text input starts with its value selected: type 150000 over it, press Enter.
  for (char ch : std::string("150000")) io.AddInputCharacter(static_cast<unsigned>(ch));
  bool changed = frame(specs, values);
  io.KeysDown[kEnter] = true;
  changed = frame(specs, values) || changed;
  io.KeysDown[kEnter] = false;
  changed = frame(specs, values) || changed;
  EXPECT_TRUE(changed);
  ASSERT_TRUE(values.contains("count")) << values.dump();
  EXPECT_EQ(values["count"], 6) << values.dump();
}

TEST_F(Imgui, EachRowHasItsNameUnitAndAResetToTheDefault) {
  const std::vector<OptionSpec> specs = {slider()};
  nlohmann::json values = {{"count", 5}};
  frame(specs, values);
  frame(specs, values);  // a table sizes its columns in its first frame
  ASSERT_TRUE(boxes.count("w/count/name") && boxes.count("w/count") && boxes.count("w/count/reset"));
  // Name, value, reset from left to right on one row.
  EXPECT_LT(boxes["w/count/name"][2], boxes["w/count"][0] + 1.f);
  EXPECT_LT(boxes["w/count"][2], boxes["w/count/reset"][0] + 1.f);
  EXPECT_NEAR(boxes["w/count/name"][1], boxes["w/count"][1], 4.f);
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = centre("count/reset");
  frame(specs, values);
  io.MouseDown[0] = true;
  frame(specs, values);
  io.MouseDown[0] = false;
  EXPECT_TRUE(frame(specs, values));
  EXPECT_EQ(values["count"], 3);  // the default
  // At the default the button is disabled: a click changes nothing.
  io.MouseDown[0] = true;
  EXPECT_FALSE(frame(specs, values));
  io.MouseDown[0] = false;
  EXPECT_FALSE(frame(specs, values));
}

TEST_F(Imgui, OutOfBoundValuesAreKeptWithinAndUnsetOnesShowTheDefault) {
  const std::vector<OptionSpec> specs = {slider()};
  nlohmann::json values = {{"count", 150000}};
  EXPECT_TRUE(frame(specs, values));
  EXPECT_EQ(values["count"], 6);
  nlohmann::json untouched = nlohmann::json::object();
  EXPECT_FALSE(frame(specs, untouched));
  EXPECT_TRUE(untouched.empty());  // nothing written until the user changes something
  EXPECT_EQ(ms::gui::keepWithinSpec(specs[0], -4), 1);
  EXPECT_EQ(ms::gui::keepWithinSpec(specs[0], 4.4), 4);
  OptionSpec positive = ms::options::option("radius", "r", "m", Range::positive());
  positive.kind = ms::options::Kind::Number;
  positive.default_value = 0.25;
  EXPECT_GT(ms::gui::keepWithinSpec(positive, -1.0).get<double>(), 0.0);
  OptionSpec mode = ms::options::choice("mode", "m", {"a", "b"});
  mode.default_value = "a";
  EXPECT_EQ(ms::gui::keepWithinSpec(mode, "z"), "a");
}

TEST_F(Imgui, EveryStepsTableDrawsWithNamesAndUnitsAndChangesNothingUntouched) {
  const auto registry = ms::pipeline::StepRegistry::standard();
  for (const std::string& step : registry.names()) {
    nlohmann::json values = registry.create(step, nlohmann::json::object())->options();
    const nlohmann::json before = values;
    EXPECT_FALSE(frame(registry.optionSpecs(step), values)) << step;
    EXPECT_EQ(values, before) << step;
  }
}
