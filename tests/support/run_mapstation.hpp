#pragma once
// Runs the built `mapstation` binary as a user would (stdin closed), capturing its exit code,
// stdout and stderr. Tests that use it add `add_dependencies(<test> mapstation)`.
#include <filesystem>
#include <string>
#include <vector>

namespace mapstation::test {

struct CliRun {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string out, err;
};

// `scratch` holds the captured streams; by default a fresh folder of the test's own.
CliRun runMapstation(const std::vector<std::string>& args, const std::filesystem::path& scratch = {});

std::string readFileText(const std::filesystem::path& file);

}  // namespace mapstation::test
