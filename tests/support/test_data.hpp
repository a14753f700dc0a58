#pragma once
// Where tests find their data: crafted files under tests/data, and the real third-party sets in
// ../shared/data (next to the project folder, or MAPSTATION_SHARED_DATA). A missing shared set
// skips the test with a message naming the folder, or fails it when MAPSTATION_REQUIRE_SHARED=1
// (as in CI, which always has it).
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

namespace mapstation::test {

std::filesystem::path testDataDir();  // tests/data
std::filesystem::path testDataFile(const std::string& relative);
// Root of the shared data (…/shared/data) or nullopt when absent.
std::optional<std::filesystem::path> sharedDataRoot();
bool sharedDataRequired();
// A fresh, empty temporary folder for one test, under the system temp folder. It is emptied at the
// next call with the same name in the same process, and removed when the test program ends with
// every test passed. A failed run keeps its folders (and prints where they are) for a look at what
// the test wrote; so does MAPSTATION_KEEP_TEST_DIRS=1. See temp_dir_cleanup.cpp.
std::filesystem::path freshTempDir(const std::string& name);

}  // namespace mapstation::test

// Sets `var` to ../shared/data/<relative>, or skips/fails the test when it is missing.
#define MAPSTATION_SHARED_DATA_OR_SKIP(var, relative)                                           \
  std::filesystem::path var;                                                                    \
  do {                                                                                          \
    const auto root_ = ::mapstation::test::sharedDataRoot();                                    \
    const std::filesystem::path candidate_ =                                                    \
        root_ ? *root_ / (relative) : std::filesystem::path("../shared/data") / (relative);     \
    if (!root_ || !std::filesystem::exists(candidate_)) {                                       \
      if (::mapstation::test::sharedDataRequired()) {                                           \
        FAIL() << "shared data missing: " << candidate_                                         \
               << " (MAPSTATION_REQUIRE_SHARED=1 requires ../shared/data)";                     \
      }                                                                                         \
      GTEST_SKIP() << "shared data not found: " << candidate_                                   \
                   << " (put the shared/ folder beside the project, or set MAPSTATION_SHARED_DATA)"; \
    }                                                                                           \
    var = candidate_;                                                                           \
  } while (0)
