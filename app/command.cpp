#include "command.hpp"

#include <cmath>
#include <iostream>

namespace mapstation::app {
namespace {

std::vector<Command>& registry() {
  static std::vector<Command> all;  // function-local: safe whatever the static init order
  return all;
}

}  // namespace

bool registerCommand(Command command) {
  registry().push_back(std::move(command));
  return true;
}

const std::vector<Command>& commands() { return registry(); }

int usageError(const Command& command, const std::string& message) {
  std::cerr << "mapstation " << command.name << ": " << message << "\n\n" << command.usage << "\n";
  return 2;
}

std::optional<double> parseNumber(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace mapstation::app
