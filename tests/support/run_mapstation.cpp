#include "run_mapstation.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace mapstation::test {
namespace {

std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string readFileText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CliRun runMapstation(const std::vector<std::string>& args, const std::filesystem::path& scratch) {
  static std::atomic<int> counter{0};
  std::filesystem::path dir = scratch;
  if (dir.empty()) {
    dir = std::filesystem::temp_directory_path() /
          ("mapstation_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  }
  std::filesystem::create_directories(dir);
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string command = shellQuoted(MAPSTATION_BINARY);
  for (const auto& a : args) command += " " + shellQuoted(a);
  command += " > " + shellQuoted(out.string()) + " 2> " + shellQuoted(err.string()) + " < /dev/null";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  run.out = readFileText(out);
  run.err = readFileText(err);
  if (scratch.empty()) std::filesystem::remove_all(dir);
  return run;
}

}  // namespace mapstation::test
