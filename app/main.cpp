// mapstation: picks the mode from the command line and hands over to the subcommand.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "process_memory.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/session_backup.hpp"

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

// What `mapstation ARG` makes of a lone argument that is no command.
struct SessionArgument {
  bool is_path = false;  // it names something on disk, or looks like a path (a '/', a .json)
  bool opens = false;    // a session the GUI can open (or offer the backup of)
  std::string reason;    // why it is not a session
  std::string note;      // said before the GUI opens (session.json unreadable, the backup offered)
};

SessionArgument checkSessionArgument(const std::string& arg) {
  namespace fs = std::filesystem;
  SessionArgument a;
  std::error_code ec;
  const fs::path path(arg);
  const bool exists = fs::exists(path, ec);
  a.is_path = exists || arg.find('/') != std::string::npos || path.extension() == ".json" || arg == "." || arg == "..";
  if (!a.is_path) return a;
  if (!exists) {
    a.reason = "no such file or directory";
    return a;
  }
  fs::path file = path;
  if (fs::is_directory(path, ec)) {
    file = path / mapstation::session::kSessionFileName;
    if (!fs::exists(file, ec)) {
      a.reason = "the folder has no " + std::string(mapstation::session::kSessionFileName);
      if (mapstation::session::inspectBackup(path).readable) {
        a.reason += " (only " + std::string(mapstation::session::kSessionBackupFileName) +
                    ", a backup: copy it to session.json to open it)";
      }
      return a;
    }
  } else if (path.extension() != ".json") {
    a.reason = "not a folder nor a session.json";
    return a;
  }
  try {
    mapstation::session::loadSession(file);
    a.opens = true;
  } catch (const std::exception& e) {
    const mapstation::session::BackupInfo backup = mapstation::session::inspectBackup(file);
    if (backup.readable && file.filename() == mapstation::session::kSessionFileName) {
      // The GUI asks whether to open the backup (nothing is written until the operator saves).
      a.opens = true;
      a.note = std::string(e.what()) + "; its backup " + backup.file.string() + " can be read (" +
               std::to_string(backup.scan_count) + " scans): the GUI offers to open it";
    } else {
      a.reason = e.what();
    }
  }
  return a;
}

std::string withSessionBackupHint(const mapstation::io::IoError& e) {
  const std::filesystem::path file(e.file());
  if (file.filename() != mapstation::session::kSessionFileName) return e.what();
  return mapstation::session::withBackupHint(e.what(), file);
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
      mapstation::app::applyProcessMemoryPolicy();  // before the command allocates (process_memory.hpp)
      try {
        return c.run(rest);
      } catch (const mapstation::io::IoError& e) {
        // A corrupt session.json beside a readable backup: say so (session_backup.hpp).
        std::cerr << "mapstation " << c.name << ": error: " << withSessionBackupHint(e) << "\n";
        return 1;
      } catch (const std::exception& e) {
        std::cerr << "mapstation " << c.name << ": error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  // `mapstation SESSION_DIR` (or its session.json) opens the GUI on it.
  if (args.size() == 1 && first.rfind("-", 0) != 0) {
    const SessionArgument session = checkSessionArgument(first);
    if (session.opens) {
      if (!session.note.empty()) std::cerr << "mapstation: " << session.note << "\n";
      return mapstation::app::runGuiMode(first);
    }
    if (session.is_path) {
      std::cerr << "mapstation: " << first << " is not a MapStation session: " << session.reason << "\n";
      return 1;
    }
  }
  std::cerr << "mapstation: unknown " << (first.rfind("-", 0) == 0 ? "option" : "command") << " '"
            << first << "'\n\n";
  printHelp(std::cerr);
  return 2;
}
