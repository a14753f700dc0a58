// mapstation: picks the mode from the command line and hands over to the subcommand.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"

namespace mapstation::app {
int runGuiMode(const std::optional<std::string>& session_folder);  // cmd_gui.cpp
}

namespace {

void printHelp(std::ostream& out) {
  out << "MapStation " MAPSTATION_VERSION " - mapping workstation for mobile mapping robots\n\n"
         "usage: mapstation                    open the GUI\n"
         "       mapstation SESSION_DIR        open the GUI on a session\n"
         "       mapstation [--help] [--version] COMMAND [ARGS...]\n\n"
         "commands:\n";
  for (const auto& c : mapstation::app::commands()) {
    out << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ') << c.synopsis << "\n";
  }
  out << "\n'mapstation COMMAND --help' shows the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return mapstation::app::runGuiMode(std::nullopt);
  const std::string& first = args.front();
  if (first == "--help" || first == "-h") {
    printHelp(std::cout);
    return 0;
  }
  if (first == "--version") {
    std::cout << "mapstation " MAPSTATION_VERSION "\n";
    return 0;
  }
  // Modes spelled as options (e.g. --batch) register under their option name.
  for (const auto& c : mapstation::app::commands()) {
    if (c.name == first) {
      std::vector<std::string> rest(args.begin() + 1, args.end());
      if (!rest.empty() && (rest.front() == "--help" || rest.front() == "-h")) {
        std::cout << c.usage << "\n";
        return 0;
      }
      try {
        return c.run(rest);
      } catch (const std::exception& e) {
        std::cerr << "mapstation " << c.name << ": error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  // `mapstation SESSION_DIR` (or its session.json) opens the GUI on it.
  std::error_code ec;
  if (args.size() == 1 && first.rfind("-", 0) != 0 &&
      (std::filesystem::is_directory(first, ec) || std::filesystem::path(first).filename() == "session.json")) {
    return mapstation::app::runGuiMode(first);
  }
  std::cerr << "mapstation: unknown " << (first.rfind("-", 0) == 0 ? "option" : "command") << " '"
            << first << "'\n\n";
  printHelp(std::cerr);
  return 2;
}
