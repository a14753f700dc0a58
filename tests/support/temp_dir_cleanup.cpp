#include "temp_dir_cleanup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

namespace mapstation::test {
namespace {

bool keepRequested() {
  const char* env = std::getenv("MAPSTATION_KEEP_TEST_DIRS");
  return env && std::string(env) == "1";
}

// A GoogleTest listener rather than atexit(): OnTestProgramEnd runs once, in the process that ran
// the tests, after the last test and with the final verdict. A forked child that calls exit() (or
// a helper executable linking this library without running tests) never removes anything.
class TempDirCleanup : public ::testing::EmptyTestEventListener {
 public:
  void add(const std::filesystem::path& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::find(dirs_.begin(), dirs_.end(), dir) == dirs_.end()) dirs_.push_back(dir);
  }

  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (dirs_.empty()) return;
    const bool keep = keepRequested();
    if (keep || !unit.Passed()) {
      std::cerr << "mapstation tests: kept " << dirs_.size() << " test folder(s) ("
                << (keep ? "MAPSTATION_KEEP_TEST_DIRS=1" : "a test failed") << "):\n";
      for (const auto& dir : dirs_) std::cerr << "  " << dir.string() << "\n";
      return;
    }
    for (const auto& dir : dirs_) {
      std::error_code error;
      std::filesystem::remove_all(dir, error);
      if (error) std::cerr << "mapstation tests: could not remove " << dir << ": " << error.message() << "\n";
    }
    dirs_.clear();
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

TempDirCleanup& cleanup() {
  // Appended on first use; GoogleTest owns the listener and never deletes it before exit.
  static TempDirCleanup* const listener = [] {
    auto* l = new TempDirCleanup;
    ::testing::UnitTest::GetInstance()->listeners().Append(l);
    return l;
  }();
  return *listener;
}

}  // namespace

void removeAtTheEndOfAPassingRun(const std::filesystem::path& dir) { cleanup().add(dir); }

}  // namespace mapstation::test
