#include "test_data.hpp"

#include "temp_dir_cleanup.hpp"

#include <unistd.h>

#include <cstdlib>

namespace mapstation::test {

std::filesystem::path testDataDir() { return MAPSTATION_TEST_DATA_DIR; }

std::filesystem::path testDataFile(const std::string& relative) { return testDataDir() / relative; }

std::optional<std::filesystem::path> sharedDataRoot() {
  if (const char* env = std::getenv("MAPSTATION_SHARED_DATA"); env && *env) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
  const auto beside = std::filesystem::path(MAPSTATION_SOURCE_DIR).parent_path() / "shared" / "data";
  if (std::filesystem::is_directory(beside)) return beside;
  return std::nullopt;
}

bool sharedDataRequired() {
  const char* env = std::getenv("MAPSTATION_REQUIRE_SHARED");
  return env && std::string(env) == "1";
}

std::filesystem::path freshTempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("mapstation_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  removeAtTheEndOfAPassingRun(dir);
  return dir;
}

}  // namespace mapstation::test
