#pragma once
// The parsers under fuzzing, one entry per target: each writes the fuzz input to the file(s) the
// parser expects and parses it. A parser may throw io::IoError (the input is bad: that is the
// expected outcome); anything else escaping (another exception, a sanitizer report, a crash, an
// allocation beyond the limit) is a bug. Shared by the libFuzzer executables (fuzz_main.cpp) and
// the regression test that replays tests/data/fuzz/<target>/* (fuzz_regression_test.cpp).
//
// Multi-file inputs (a map YAML and its image, an .mjs and its pose files, a trajectory and its
// KITTI times) are one fuzz input cut at kPartSeparator; missing parts are empty files.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mapstation::fuzz {

constexpr std::string_view kPartSeparator = "\n@@MAPSTATION-PART@@\n";

using TargetFunction = void (*)(const std::uint8_t* data, std::size_t size);

struct Target {
  const char* name;  // the fuzz executable is fuzz_<name>; its regressions tests/data/fuzz/<name>/
  TargetFunction run;
};

// Every target, in the order scripts/fuzz runs them.
const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);

// `data` cut at kPartSeparator into exactly `count` parts (the last one keeps any further
// separators; missing parts are empty).
std::vector<std::string> splitParts(const std::uint8_t* data, std::size_t size, std::size_t count);

}  // namespace mapstation::fuzz
