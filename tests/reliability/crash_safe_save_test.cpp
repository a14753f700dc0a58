// Crash-safe save: a child saves a large session over and over (alternating two versions) and is
// killed with SIGKILL at random moments. After every kill, session.json (and the backup, when
// present) must be one of the two versions byte for byte, and both versions load. The kill times are drawn from a
// fixed seed over a few save durations, so kills land in every phase of a save (writing the
// temporary, fsync, the backup copy, the rename).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <thread>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/session/session.hpp"
#include "reliability_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::reliability {
namespace {

namespace fs = std::filesystem;
using session::Session;

constexpr int kScans = 200;  // about 0.6 MB of session.json

std::string serialized(const Session& s) { return session::toJson(s).dump(2) + "\n"; }

// On tmpfs when there is one: fsync is then free, so 200 trials take seconds, and a SIGKILL (unlike
// a power cut) does not depend on fsync anyway: the kernel keeps what was written.
fs::path trialFolder() {
  std::error_code ec;
  if (fs::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0) {
    const fs::path dir = fs::path("/dev/shm") / ("mapstation_test_crash_safe_" + std::to_string(::getpid()));
    fs::remove_all(dir, ec);
    fs::create_directories(dir);
    return dir;
  }
  return test::freshTempDir("crash_safe_save");
}

TEST(CrashSafeSave, SigkillAtRandomMomentsLeavesTheOldOrTheNewVersion) {
  const fs::path dir = trialFolder();
  Session a = largeSession(kScans, 1);
  Session b = largeSession(kScans, 2);
  const std::string bytes_a = serialized(a), bytes_b = serialized(b);
  ASSERT_NE(bytes_a, bytes_b);

  // One save to measure how long a save takes here (the kill window is a few of them).
  const auto t0 = std::chrono::steady_clock::now();
  session::saveSession(a, dir);
  session::saveSession(a, dir);
  const double save_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 2.0;
  ASSERT_EQ(io::readWholeFile(dir / session::kSessionFileName), bytes_a);

  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> delay(0.0, 2.5 * save_us);
  constexpr int kTrials = 200;
  int saw_a = 0, saw_b = 0, leftover_temporaries = 0, killed = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // The child: save B, A, B, ... until killed. Any exception is a failure (exit 3).
      try {
        for (int k = 0;; ++k) session::saveSession(k % 2 == 0 ? b : a, dir);
      } catch (...) {
        ::_exit(3);
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(delay(rng))));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "trial " << trial << ": the saving child ended by itself (status " << status << ")";
    ++killed;

    const std::string now = io::readWholeFile(dir / session::kSessionFileName);
    ASSERT_TRUE(now == bytes_a || now == bytes_b)
        << "trial " << trial << ": session.json is neither version (" << now.size() << " bytes)";
    (now == bytes_a ? saw_a : saw_b)++;
    const fs::path backup = dir / session::kSessionBackupFileName;
    if (fs::exists(backup)) {
      const std::string bak = io::readWholeFile(backup);
      ASSERT_TRUE(bak == bytes_a || bak == bytes_b) << "trial " << trial << ": the backup is torn";
    }
    if (fs::exists(dir / "session.json.tmp")) ++leftover_temporaries;
  }
  // Byte-identical to a complete save, so loadable as that save is (checked once for each).
  for (const std::string* bytes : {&bytes_a, &bytes_b}) {
    const fs::path copy = dir / "check" / session::kSessionFileName;
    fs::create_directories(copy.parent_path());
    io::writeFileAtomically(copy, *bytes);
    EXPECT_EQ(session::loadSession(copy).scans.size(), static_cast<std::size_t>(kScans));
  }
  std::cout << "save " << save_us / 1000.0 << " ms; " << killed << " kills: session.json was version A "
            << saw_a << " times, B " << saw_b << " times; a half-written temporary was left " << leftover_temporaries
            << " times (ignored by loading, replaced by the next save)\n";
  std::error_code ec;
  if (dir.string().rfind("/dev/shm/", 0) == 0) fs::remove_all(dir, ec);
  EXPECT_EQ(killed, kTrials);
  // Both versions seen: the kills fell at different points of the save cycle, not always before
  // the child's first rename.
  EXPECT_GT(saw_a, 0);
  EXPECT_GT(saw_b, 0);
}

// The next save after a kill mid-save works (a stale temporary does not block it).
TEST(CrashSafeSave, ALeftoverTemporaryDoesNotBlockTheNextSave) {
  const fs::path dir = test::freshTempDir("crash_safe_leftover");
  Session a = largeSession(20, 1);
  session::saveSession(a, dir);
  {
    std::ofstream torn(dir / "session.json.tmp");
    torn << "{\"format_version\": 1, \"scans\": [";  // what a kill during the write leaves
  }
  Session b = largeSession(20, 2);
  session::saveSession(b, dir);
  EXPECT_EQ(session::loadSession(dir).name, "large session v2");
  EXPECT_FALSE(fs::exists(dir / "session.json.tmp"));
  EXPECT_EQ(session::loadSession(dir / session::kSessionBackupFileName).name, "large session v1");
}

}  // namespace
}  // namespace mapstation::reliability
