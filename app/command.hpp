#pragma once
// Subcommands register themselves here (one cmd_*.cpp each), so main.cpp only dispatches.
// A command parses its own flags, turns them into core Options, runs, and returns the exit code:
// 0 success, 1 an error in the input or the work (one clear line on stderr), 2 bad usage.
#include <charconv>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mapstation::app {

struct Command {
  std::string name;     // e.g. "info"
  std::string synopsis;  // one line for `mapstation --help`
  std::string usage;     // full usage text for `mapstation NAME --help` and usage errors
  std::function<int(const std::vector<std::string>& args)> run;  // args after the name
};

// Registers at static-initialization time: `static const bool registered = registerCommand({...});`
bool registerCommand(Command command);
const std::vector<Command>& commands();

// Prints "mapstation NAME: <message>" and the usage to stderr; returns 2.
int usageError(const Command& command, const std::string& message);

// Flag values: the whole text must be the number (finite for reals), else nullopt.
std::optional<double> parseNumber(const std::string& text);
template <class Integer>
std::optional<Integer> parseInteger(const std::string& text) {
  Integer value{};
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace mapstation::app
