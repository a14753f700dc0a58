// Writes the small GUI test session into a folder (for the window smoke test script).
#include <iostream>

#include "gui_test_session.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: gui_make_test_session FOLDER\n";
    return 2;
  }
  try {
    mapstation::test::makeGuiTestSession(argv[1], 6, 2);
  } catch (const std::exception& e) {
    std::cerr << "gui_make_test_session: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
