// The option tables: one declaration per option drives the JSON settings, the help text, the
// range checks (errors naming the option) and old names read as aliases; every step's table is
// walked to check that they agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/plan_options.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "run_mapstation.hpp"

namespace ms = mapstation;
using ms::options::Kind;
using ms::options::OptionSpec;
using ms::options::Range;

namespace {

// The value at a dotted name ("lio.max_iterations") of a settings object.
const nlohmann::json* at(const nlohmann::json& json, const std::string& name) {
  const nlohmann::json* j = &json;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = name.find('.', start);
    const std::string key = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!j->is_object() || !j->contains(key)) return nullptr;
    j = &(*j)[key];
    if (dot == std::string::npos) return j;
    start = dot + 1;
  }
}

nlohmann::json nested(const std::string& name, nlohmann::json value) {
  const std::size_t dot = name.find('.');
  if (dot == std::string::npos) return {{name, std::move(value)}};
  return {{name.substr(0, dot), nested(name.substr(dot + 1), std::move(value))}};
}

// A value the spec must refuse: the wrong type, or just outside the bounds.
std::vector<nlohmann::json> badValues(const OptionSpec& spec) {
  std::vector<nlohmann::json> bad;
  switch (spec.kind) {
    case Kind::Bool: bad = {1}; break;
    case Kind::Text: bad = {5}; break;
    case Kind::Choice: bad = {"no-such-choice", 3}; break;
    case Kind::Integer:
    case Kind::Number:
      bad = {"text"};
      if (spec.kind == Kind::Integer) bad.push_back(1.5);
      if (spec.range.min) bad.push_back(spec.range.min_exclusive ? *spec.range.min : *spec.range.min - 1.0);
      if (spec.range.max) bad.push_back(spec.range.max_exclusive ? *spec.range.max : *spec.range.max + 1.0);
      break;
    case Kind::NumberList:
      bad = {nlohmann::json::array(), "text"};
      if (spec.range.min) bad.push_back({spec.range.min_exclusive ? *spec.range.min : *spec.range.min - 1.0});
      break;
    case Kind::Point2: bad = {"x", nlohmann::json{1.0}}; break;
  }
  return bad;
}

}  // namespace

TEST(OptionTables, EveryStepsTableAgreesWithItsJsonHelpAndValidation) {
  const auto registry = ms::pipeline::StepRegistry::standard();
  for (const std::string& step : registry.names()) {
    SCOPED_TRACE(step);
    const auto& specs = registry.optionSpecs(step);
    ASSERT_FALSE(specs.empty()) << step << " has no option table";
    const nlohmann::json written = registry.create(step, nlohmann::json::object())->options();
    const std::string help = registry.optionHelp(step);
    std::size_t leaves = 0;
    for (const auto& spec : specs) {
      SCOPED_TRACE(spec.name);
      EXPECT_FALSE(spec.description.empty());
      // JSON: written under its name with the default the table declares.
      const nlohmann::json* value = at(written, spec.name);
      ASSERT_NE(value, nullptr) << written.dump();
      EXPECT_EQ(*value, spec.default_value);
      ++leaves;
      // Help: the name and the default.
      EXPECT_NE(help.find("  " + spec.name + " "), std::string::npos) << help;
      EXPECT_NE(help.find("default " + OptionSpec::valueText(spec.default_value)), std::string::npos);
      // Reading the default back is accepted.
      EXPECT_NO_THROW(registry.create(step, nested(spec.name, spec.default_value)));
      // Validation: wrong types and out-of-range values are refused, naming the option.
      for (const nlohmann::json& bad : badValues(spec)) {
        try {
          registry.create(step, nested(spec.name, bad));
          ADD_FAILURE() << spec.name << " = " << bad.dump() << " was accepted";
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find(step + " option " + spec.name + " "), std::string::npos) << e.what();
        }
      }
    }
    // Nothing written that the table does not declare.
    std::size_t written_leaves = 0;
    std::function<void(const nlohmann::json&)> count = [&](const nlohmann::json& j) {
      for (const auto& item : j.items()) {
        if (item.value().is_object()) count(item.value());
        else ++written_leaves;
      }
    };
    count(written);
    EXPECT_EQ(written_leaves, leaves) << written.dump();
    // The step's written options read back unchanged.
    EXPECT_EQ(registry.create(step, written)->options(), written);
  }
}

TEST(OptionTables, PosegraphsKernelScaleIsTheStepsDeclaredDefault) {
  const auto registry = ms::pipeline::StepRegistry::standard();
  const auto& specs = registry.optionSpecs("posegraph");
  const auto it = std::find_if(specs.begin(), specs.end(), [](const OptionSpec& s) { return s.name == "robust_scale"; });
  ASSERT_NE(it, specs.end());
  EXPECT_EQ(it->default_value, 3.0);
  EXPECT_NE(registry.optionHelp("posegraph").find("default 3"), std::string::npos);
  EXPECT_EQ(registry.create("posegraph", nullptr)->options()["robust_scale"], 3.0);
}

TEST(OptionTables, OldNamesLoadAsAliasesAndTheCurrentOnesAreWritten) {
  const auto registry = ms::pipeline::StepRegistry::standard();
  // A session saved before the rename holds vmax / amax.
  const nlohmann::json old_settings = {{"radius", 0.3}, {"vmax", 0.8}, {"amax", 0.5}, {"budget", 10}};
  const nlohmann::json written = registry.create("plan", old_settings)->options();
  EXPECT_EQ(written["v_max"], 0.8);
  EXPECT_EQ(written["a_max"], 0.5);
  EXPECT_EQ(written["radius"], 0.3);
  EXPECT_FALSE(written.contains("vmax"));
  EXPECT_FALSE(written.contains("amax"));
  EXPECT_FALSE(written.contains("budget"));  // checked, then ignored
  const auto typed = ms::pipeline::planOptionsFromJson(old_settings);
  EXPECT_DOUBLE_EQ(typed.limits.v_max, 0.8);
  EXPECT_DOUBLE_EQ(typed.limits.a_max, 0.5);
  // When a file holds both, the current name wins.
  EXPECT_DOUBLE_EQ(ms::pipeline::planOptionsFromJson({{"vmax", 0.8}, {"v_max", 1.2}}).limits.v_max, 1.2);
  // An alias is checked like the option, and the error names what was written.
  try {
    ms::pipeline::planOptionsFromJson({{"vmax", -1.0}});
    ADD_FAILURE() << "vmax -1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plan option vmax must be positive, got -1.0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ms::pipeline::planOptionsFromJson({{"budget", "long"}}), std::invalid_argument);
}

namespace {
struct Toy {
  double speed = 2.0;
  int count = 3;
  std::string mode = "fast";
};
}  // namespace

TEST(OptionTables, AnOptionAddedOnceAppearsInJsonHelpAndValidation) {
  ms::options::OptionTable<Toy> table("toy", Toy{});
  table.add(ms::options::option("speed", "top speed", "m/s", Range::positive()), [](Toy& t) -> auto& { return t.speed; });
  table.add(ms::options::choice("mode", "how", {"fast", "slow"}), [](Toy& t) -> auto& { return t.mode; });
  // Before: count is unknown everywhere.
  EXPECT_THROW(table.read({{"count", 4}}), std::invalid_argument);
  EXPECT_EQ(table.write(Toy{}).count("count"), 0u);
  // Added once, with its bounds.
  table.add(ms::options::option("count", "how many", "", Range::between(1, 6)), [](Toy& t) -> auto& { return t.count; });
  EXPECT_EQ(table.write(Toy{})["count"], 3);
  EXPECT_EQ(table.read({{"count", 5}}).count, 5);
  EXPECT_NE(table.help().find("count  how many (in [1, 6]), default 3"), std::string::npos) << table.help();
  try {
    table.read({{"count", 7}});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "toy option count must be in [1, 6], got 7");
  }
  Toy bad;
  bad.count = 0;
  EXPECT_EQ(table.check(bad), "count must be in [1, 6], got 0");
  EXPECT_EQ(table.check(Toy{}), "");
  // The spec's parse is what the CLI and the GUI's text fields use.
  const OptionSpec& spec = table.find("count")->spec;
  nlohmann::json v;
  EXPECT_EQ(spec.parse("4", &v), "");
  EXPECT_EQ(v, 4);
  EXPECT_EQ(spec.parse("150000", &v), "must be in [1, 6], got 150000");
  EXPECT_EQ(spec.parse("4.5", &v), "must be an integer");
  EXPECT_EQ(spec.flag(), "--count");
  EXPECT_EQ(ms::options::OptionSpec::flagName("lio.max_iterations"), "--lio-max-iterations");
  EXPECT_EQ(table.find("mode")->spec.check("medium"), "must be fast or slow, not 'medium'");
}

TEST(OptionTables, RangesClampForWidgets) {
  EXPECT_EQ(Range::between(1, 6).clamp(150000), 6.0);
  EXPECT_EQ(Range::between(1, 6).clamp(-3), 1.0);
  EXPECT_GT(Range::positive().clamp(-1), 0.0);
  EXPECT_EQ(Range::atLeast(0).clamp(NAN), 0.0);
  EXPECT_EQ(Range{}.clamp(12.5), 12.5);
}

// The commands that set step options print their help from the tables: every option's flag and
// help text (description, unit, bounds, default) appears, with no default typed by hand.
TEST(OptionTables, CommandHelpIsPrintedFromTheTables) {
  const auto registry = ms::pipeline::StepRegistry::standard();
  const auto helpOf = [](const std::string& command) {
    const auto run = mapstation::test::runMapstation({command, "--help"});
    EXPECT_EQ(run.exit_code, 0) << command << ": " << run.err;
    return run.out + run.err;
  };
  struct Case {
    std::string command;
    std::vector<OptionSpec> specs;
    std::vector<std::string> skipped;  // options the command takes another way
  };
  const std::vector<Case> cases = {
      {"refine", registry.optionSpecs("refine"), {}},
      {"flatten", registry.optionSpecs("flatten"), {"output"}},
      {"plan", ms::pipeline::planOptionTable().specs(), {}},
      {"posegraph", registry.optionSpecs("posegraph"), {"init"}},
  };
  for (const Case& c : cases) {
    const std::string help = helpOf(c.command);
    for (const OptionSpec& spec : c.specs) {
      if (std::find(c.skipped.begin(), c.skipped.end(), spec.name) != c.skipped.end()) continue;
      EXPECT_NE(help.find(spec.flag()), std::string::npos) << c.command << " --help lacks " << spec.flag();
      EXPECT_NE(help.find(spec.helpText()), std::string::npos) << c.command << " --help lacks: " << spec.helpText();
    }
  }
  // Old flag names still work, and a value out of range is refused naming the flag.
  const auto bad = mapstation::test::runMapstation({"plan", "map.yaml", "-o", "x.csv", "--vmax", "-1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--vmax must be positive, got -1"), std::string::npos) << bad.err;
}
