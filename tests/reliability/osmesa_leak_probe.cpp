// Driven by osmesa_leak_test.sh under the sanitizer build: OSMesa contexts made and destroyed by
// gui/ leave no leak report although lsan.supp has no OSMesa line, and a context that is never
// destroyed (what a bug of ours would do) is still reported.
// usage: osmesa_leak_probe clean|forget
#include <cstdio>
#include <cstring>
#include <memory>

#include "mapstation/gui/gl_context.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || (std::strcmp(argv[1], "clean") != 0 && std::strcmp(argv[1], "forget") != 0)) {
    std::fprintf(stderr, "usage: osmesa_leak_probe clean|forget\n");
    return 2;
  }
  for (int i = 0; i < 3; ++i) {
    auto context = mapstation::gui::makeOsMesaContext(64, 48);
    if (std::strcmp(argv[1], "forget") == 0 && i == 1) context.release();  // NOLINT: the leak on purpose
  }
  std::puts("osmesa_leak_probe: 3 contexts made");
  return 0;
}
