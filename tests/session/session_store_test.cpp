// Saving session.json: through session.json.tmp and a rename, the previous file kept as
// session.json.bak, and a failed save leaving the old file byte for byte.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "mapstation/io/error.hpp"
#include "mapstation/session/session.hpp"
#include "session_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(SessionStore, SaveThenLoadGivesTheSameSessionAndSetsTheFolder) {
  const auto dir = mapstation::test::freshTempDir("store_roundtrip");
  Session s = test::fullSession();
  saveSession(s, dir);
  EXPECT_EQ(s.folder, dir);
  const Session back = loadSession(dir);
  EXPECT_EQ(toJson(back), toJson(s));
  EXPECT_EQ(back.folder, dir);
  EXPECT_EQ(back.resolve("scans/scan0.pcd"), dir / "scans/scan0.pcd");
  EXPECT_FALSE(fs::exists(dir / "session.json.tmp"));
  EXPECT_FALSE(fs::exists(dir / kSessionBackupFileName));  // nothing to back up the first time
}

TEST(SessionStore, KeepsThePreviousFileAsBak) {
  const auto dir = mapstation::test::freshTempDir("store_bak");
  Session s = test::fullSession();
  saveSession(s, dir);
  const std::string first = readBytes(dir / kSessionFileName);
  s.name = "renamed";
  saveSession(s);  // to s.folder
  EXPECT_EQ(readBytes(dir / kSessionBackupFileName), first);
  EXPECT_EQ(loadSession(dir).name, "renamed");
  EXPECT_EQ(loadSession(dir / kSessionBackupFileName).name, "full session");
  EXPECT_FALSE(fs::exists(dir / "session.json.tmp"));
  EXPECT_FALSE(fs::exists(dir / "session.json.bak.tmp"));
}

TEST(SessionStore, SavingIntoAMissingFolderFailsAndCreatesNothing) {
  const auto dir = mapstation::test::freshTempDir("store_missing");
  Session s = test::fullSession();
  try {
    saveSession(s, dir / "does_not_exist");
    FAIL() << "saved into a missing folder";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("session.json"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "does_not_exist"));
  EXPECT_TRUE(s.folder.empty());  // unchanged on failure
}

TEST(SessionStore, SavingWithoutAFolderFails) {
  Session s = test::fullSession();
  EXPECT_THROW(saveSession(s), io::IoError);
}

TEST(SessionStore, ABlockedTemporaryLeavesTheOldFileIntact) {
  const auto dir = mapstation::test::freshTempDir("store_blocked_tmp");
  Session s = test::fullSession();
  saveSession(s, dir);
  const std::string before = readBytes(dir / kSessionFileName);
  fs::create_directory(dir / "session.json.tmp");  // open(O_WRONLY) on a folder fails
  s.name = "never written";
  EXPECT_THROW(saveSession(s, dir), io::IoError);
  EXPECT_EQ(readBytes(dir / kSessionFileName), before);
  EXPECT_FALSE(fs::exists(dir / kSessionBackupFileName));
}

// A disk that fills up mid-write: RLIMIT_FSIZE in a forked child makes write() fail with EFBIG
// (we run as root, so permissions cannot block the write). The child reports through its exit code.
TEST(SessionStore, AWriteFailingMidwayLeavesTheOldFileByteIdentical) {
  const auto dir = mapstation::test::freshTempDir("store_fsize");
  Session s = test::fullSession();
  s.scans.resize(1);
  s.edges.clear();
  s.loop_closures.clear();
  saveSession(s, dir);
  const std::string before = readBytes(dir / kSessionFileName);
  ASSERT_LT(before.size(), 4096u);

  Session bigger = test::fullSession();  // well over the limit below
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // otherwise the signal kills the child instead of write failing
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 2;  // saved: the limit did not bite
    try {
      saveSession(bigger, dir);
    } catch (const io::IoError& e) {
      code = std::string(e.what()).find("write failed") != std::string::npos ? 0 : 3;
    } catch (...) {
      code = 4;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "2: saved despite the limit, 3: another IoError, 4: another exception";
  EXPECT_GT(toJson(bigger).dump(2).size(), 4096u);
  EXPECT_EQ(readBytes(dir / kSessionFileName), before);
  EXPECT_FALSE(fs::exists(dir / "session.json.tmp"));
  EXPECT_EQ(toJson(loadSession(dir)), toJson(s));
}

TEST(SessionStore, SaveAsRebasesRelativePathsOntoTheNewFolder) {
  const auto root = mapstation::test::freshTempDir("store_save_as");
  fs::create_directories(root / "a");
  fs::create_directories(root / "b" / "deeper");
  Session s = test::fullSession();
  s.scans[1].file = "/absolute/scan.pcd";
  saveSession(s, root / "a");
  Session loaded = loadSession(root / "a");
  saveSession(loaded, root / "b" / "deeper");
  EXPECT_EQ(loaded.scans[0].file, "../../a/scans/scan0.pcd");
  EXPECT_EQ(loaded.scans[1].file, "/absolute/scan.pcd");
  EXPECT_EQ(loaded.imu_file, "../../a/imu.csv");
  const Session moved = loadSession(root / "b" / "deeper");
  EXPECT_EQ(moved.resolve(moved.scans[0].file).lexically_normal(), (root / "a" / "scans" / "scan0.pcd").lexically_normal());
  EXPECT_EQ(moved.resolve(moved.grid_map).lexically_normal(), (root / "a" / "maps" / "grid.yaml").lexically_normal());
}

}  // namespace
}  // namespace mapstation::session
