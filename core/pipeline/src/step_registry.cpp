#include "mapstation/pipeline/step_registry.hpp"

#include <algorithm>

#include "steps/odometry_step.hpp"
#include "steps/loops_step.hpp"
#include "steps/posegraph_step.hpp"
#include "steps/refine_step.hpp"
#include "steps/flatten_step.hpp"
#include "steps/plan_step.hpp"

namespace mapstation::pipeline {
namespace {

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

const std::vector<std::string>& canonicalStepNames() {
  static const std::vector<std::string> names = {"odometry", "loops",   "posegraph",
                                                 "refine",   "flatten", "plan"};
  return names;
}

StepNotImplemented::StepNotImplemented(const std::string& step)
    : std::runtime_error("step " + step + " is not implemented yet") {}

StepRegistry::StepRegistry(std::vector<std::string> names_in_order) {
  for (const auto& name : names_in_order) add(name);
}

StepRegistry StepRegistry::standard() {
  StepRegistry registry(canonicalStepNames());
  // Each algorithm registers its Step here when it lands, one line each.
  registry.implement("odometry", makeOdometryStep, odometryStepOptionTable().specs());
  registry.implement("loops", makeLoopsStep, loopsStepOptionTable().specs());
  registry.implement("posegraph", makePosegraphStep, posegraphStepOptionTable().specs());
  registry.implement("refine", makeRefineStep, refineStepOptionTable().specs());
  registry.implement("flatten", makeFlattenStep, flattenStepOptionTable().specs());
  registry.implement("plan", makePlanStep, planOptionTable().specs());
  return registry;
}

std::size_t StepRegistry::indexOf(const std::string& name) const {
  return static_cast<std::size_t>(std::find(names_.begin(), names_.end(), name) - names_.begin());
}

void StepRegistry::add(const std::string& name, StepFactory factory) {
  if (name.empty() || name.find_first_of(", \t") != std::string::npos) {
    throw UnknownStepError("a step name must be non-empty without commas or blanks: '" + name + "'");
  }
  if (contains(name)) throw UnknownStepError("step '" + name + "' is registered twice");
  names_.push_back(name);
  factories_.push_back(std::move(factory));
  specs_.emplace_back();
}

void StepRegistry::implement(const std::string& name, StepFactory factory, std::vector<options::OptionSpec> option_specs) {
  const std::size_t i = indexOf(name);
  if (i == names_.size()) {
    throw UnknownStepError("unknown step '" + name + "'; valid steps: " + namesText());
  }
  factories_[i] = std::move(factory);
  specs_[i] = std::move(option_specs);
}

std::vector<options::OptionSpec> StepRegistry::optionSpecs(const std::string& name) const {
  const std::size_t i = indexOf(name);
  return i < names_.size() ? specs_[i] : std::vector<options::OptionSpec>{};
}

std::string StepRegistry::optionHelp(const std::string& name) const {
  const auto specs = optionSpecs(name);
  std::size_t width = 0;
  for (const auto& spec : specs) width = std::max(width, spec.name.size());
  std::string out;
  for (const auto& spec : specs) {
    out += "  " + spec.name + std::string(width + 2 - spec.name.size(), ' ') + spec.helpText() + "\n";
  }
  return out;
}

bool StepRegistry::contains(const std::string& name) const { return indexOf(name) < names_.size(); }

bool StepRegistry::isImplemented(const std::string& name) const {
  const std::size_t i = indexOf(name);
  return i < names_.size() && static_cast<bool>(factories_[i]);
}

std::string StepRegistry::namesText() const {
  std::string text;
  for (const auto& name : names_) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::unique_ptr<Step> StepRegistry::create(const std::string& name, const nlohmann::json& options) const {
  const std::size_t i = indexOf(name);
  if (i == names_.size()) {
    throw UnknownStepError("unknown step '" + name + "'; valid steps: " + namesText());
  }
  if (!factories_[i]) throw StepNotImplemented(name);
  auto step = factories_[i](options);
  if (!step) throw std::logic_error("the factory of step " + name + " returned no step");
  return step;
}

std::vector<std::string> StepRegistry::parseStepList(const std::string& comma_separated) const {
  std::vector<bool> wanted(names_.size(), false);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = comma_separated.find(',', start);
    const std::string name = trimmed(comma_separated.substr(
        start, comma == std::string::npos ? std::string::npos : comma - start));
    if (name.empty()) {
      throw UnknownStepError("empty step name in '" + comma_separated + "'; valid steps: " + namesText());
    }
    const std::size_t i = indexOf(name);
    if (i == names_.size()) {
      throw UnknownStepError("unknown step '" + name + "'; valid steps: " + namesText());
    }
    if (wanted[i]) throw UnknownStepError("step '" + name + "' is listed twice");
    wanted[i] = true;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  // A later step consumes what an earlier one produces, so they always run in registry order.
  std::vector<std::string> ordered;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (wanted[i]) ordered.push_back(names_[i]);
  }
  return ordered;
}

}  // namespace mapstation::pipeline
