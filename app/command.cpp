#include "command.hpp"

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

}  // namespace mapstation::app
