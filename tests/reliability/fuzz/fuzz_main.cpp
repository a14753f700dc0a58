// libFuzzer entry of one target, chosen at compile time (MAPSTATION_FUZZ_TARGET, see
// CMakeLists.txt). An IoError is a correctly rejected input; everything else is left to crash so
// libFuzzer records the input.
#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.hpp"
#include "mapstation/io/error.hpp"

namespace {
const mapstation::fuzz::Target& target() {
  static const mapstation::fuzz::Target* t = mapstation::fuzz::findTarget(MAPSTATION_FUZZ_TARGET);
  if (!t) {
    std::fprintf(stderr, "unknown fuzz target %s\n", MAPSTATION_FUZZ_TARGET);
    std::abort();
  }
  return *t;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    target().run(data, size);
  } catch (const mapstation::io::IoError&) {
  }
  return 0;
}
