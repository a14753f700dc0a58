// Driven by temp_dir_cleanup_test.sh (not a suite of its own): a test program whose folder from
// test::freshTempDir must be gone after a passing run and kept after a failing one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "test_data.hpp"

TEST(TempDirCleanupProbe, WritesIntoAFreshTempDir) {
  const auto dir = mapstation::test::freshTempDir("cleanup_probe");
  std::ofstream(dir / "output.txt") << "written by the probe\n";
  const char* report = std::getenv("PROBE_REPORT");
  ASSERT_NE(report, nullptr) << "PROBE_REPORT (where to write the folder's path) is not set";
  std::ofstream(report) << dir.string();
}

TEST(TempDirCleanupProbe, FailsWhenAsked) {
  const char* fail = std::getenv("PROBE_FAIL");
  if (fail && std::string(fail) == "1") ADD_FAILURE() << "PROBE_FAIL=1: failing on purpose";
}
