#pragma once
// Where the LAZ tests find laz-perf (the npm package "laz-perf@0.0.7", LASzip-compatible, in
// WebAssembly) to decode our files as an independent reader: the folder named by
// MAPSTATION_LAZPERF_DIR, else ${XDG_CACHE_HOME:-$HOME/.cache}/mapstation/laz-perf (where
// scripts/test installs it), holding node_modules/laz-perf, with node on the PATH. When it is
// missing the test skips, saying how to install it, or fails when MAPSTATION_REQUIRE_SHARED=1 (CI).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_data.hpp"

namespace mapstation::test {

inline std::filesystem::path lazPerfDefaultDir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x != nullptr && *x != '\0') {
    return std::filesystem::path(x) / "mapstation" / "laz-perf";
  }
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    return std::filesystem::path(h) / ".cache" / "mapstation" / "laz-perf";
  }
  return {};
}

// Sets `dir` to the folder holding node_modules/laz-perf and returns "", or returns why not.
inline std::string findLazPerf(std::filesystem::path& dir) {
  const char* env = std::getenv("MAPSTATION_LAZPERF_DIR");
  dir = (env != nullptr && *env != '\0') ? std::filesystem::path(env) : lazPerfDefaultDir();
  if (dir.empty()) return "no MAPSTATION_LAZPERF_DIR and no HOME for the default cache folder";
  std::error_code ec;
  if (!std::filesystem::exists(dir / "node_modules" / "laz-perf" / "package.json", ec)) {
    return "laz-perf not found in " + dir.string() + " (no node_modules/laz-perf/package.json)";
  }
  if (std::system("command -v node >/dev/null 2>&1") != 0) return "node is not on the PATH";
  return "";
}

}  // namespace mapstation::test

#define MAPSTATION_LAZPERF_HOW_TO_INSTALL                                                           \
  "; scripts/test installs it (npm install --no-audit --no-fund --prefix "                         \
  "${XDG_CACHE_HOME:-$HOME/.cache}/mapstation/laz-perf laz-perf@0.0.7, needs node and npm), "      \
  "or set MAPSTATION_LAZPERF_DIR to a folder holding node_modules/laz-perf"

// Sets `var` to laz-perf's folder, or skips the test (fails it when MAPSTATION_REQUIRE_SHARED=1).
#define MAPSTATION_LAZPERF_OR_SKIP(var)                                                            \
  std::filesystem::path var;                                                                       \
  do {                                                                                             \
    const std::string why_ = ::mapstation::test::findLazPerf(var);                                 \
    if (!why_.empty()) {                                                                           \
      if (::mapstation::test::sharedDataRequired()) {                                              \
        FAIL() << "laz-perf oracle required (MAPSTATION_REQUIRE_SHARED=1): " << why_               \
               << MAPSTATION_LAZPERF_HOW_TO_INSTALL;                                               \
      }                                                                                            \
      GTEST_SKIP() << "laz-perf oracle not run: " << why_ << MAPSTATION_LAZPERF_HOW_TO_INSTALL;    \
    }                                                                                              \
  } while (0)
