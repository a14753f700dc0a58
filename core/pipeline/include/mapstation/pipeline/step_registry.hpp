#pragma once
// The names of the processing steps in their canonical order, each with the factory of its
// implementation when one exists. A step without one fails with exactly
// "step NAME is not implemented yet": nothing is ever faked. Registering an algorithm when it
// lands is one line in StepRegistry::standard() (step_registry.cpp).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mapstation/options/option_table.hpp"
#include "mapstation/pipeline/step.hpp"

namespace mapstation::pipeline {

// odometry, loops, posegraph, refine, flatten, plan.
const std::vector<std::string>& canonicalStepNames();

// "step NAME is not implemented yet".
class StepNotImplemented : public std::runtime_error {
 public:
  explicit StepNotImplemented(const std::string& step);
};

// An unknown or malformed step name; the message lists the valid names.
class UnknownStepError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class StepRegistry {
 public:
  // The names in the order a pipeline runs them, none implemented yet.
  explicit StepRegistry(std::vector<std::string> names_in_order = {});
  // The canonical names with every implementation MapStation has.
  static StepRegistry standard();

  // Appends a new name at the end of the order (tests, plug-ins); throws if it exists already.
  void add(const std::string& name, StepFactory factory = {});
  // Sets the implementation of a known name and the specs of its options' field table (what
  // help, the CLI and the GUI show); throws UnknownStepError for an unknown one.
  void implement(const std::string& name, StepFactory factory, std::vector<options::OptionSpec> option_specs = {});

  const std::vector<std::string>& names() const { return names_; }
  bool contains(const std::string& name) const;
  bool isImplemented(const std::string& name) const;
  // The step's options, in table order (empty for an unknown step or one without a table).
  std::vector<options::OptionSpec> optionSpecs(const std::string& name) const;  // a copy: safe on a temporary
  // "  name  description (unit; bounds), default X" a line, for help texts.
  std::string optionHelp(const std::string& name) const;
  // "odometry, loops, posegraph, refine, flatten, plan"
  std::string namesText() const;

  // Throws UnknownStepError, StepNotImplemented, or what the factory throws for bad options.
  std::unique_ptr<Step> create(const std::string& name, const nlohmann::json& options) const;

  // "loops,odometry" -> {"odometry", "loops"}: the listed names in the registry's order.
  // Throws UnknownStepError for an unknown, empty or repeated name.
  std::vector<std::string> parseStepList(const std::string& comma_separated) const;

 private:
  std::size_t indexOf(const std::string& name) const;  // names_.size() when unknown

  std::vector<std::string> names_;
  std::vector<StepFactory> factories_;  // parallel to names_; empty when not implemented
  std::vector<std::vector<options::OptionSpec>> specs_;  // parallel to names_
};

}  // namespace mapstation::pipeline
