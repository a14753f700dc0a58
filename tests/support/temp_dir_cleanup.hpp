#pragma once
// Removal of the test folders (test::freshTempDir) when a test program ends: each ctest case is
// one process, and without this every run left its folders in /tmp (thousands of them, some over
// 500 MB, filled the disk).
#include <filesystem>

namespace mapstation::test {

// Registers `dir` for removal when RUN_ALL_TESTS ends with every test passed; on a failed run (or
// with MAPSTATION_KEEP_TEST_DIRS=1) the folders are kept and listed on stderr. A process that never
// reaches the end of RUN_ALL_TESTS (a crash, a timeout, a forked child leaving with _exit) keeps
// them too: only a finished, passing run is known not to need them.
void removeAtTheEndOfAPassingRun(const std::filesystem::path& dir);

}  // namespace mapstation::test
