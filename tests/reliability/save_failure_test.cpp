// A save that fails reports it (IoError naming the file) and leaves the old session.json as it
// was: the file size limit (RLIMIT_FSIZE) hit while writing the temporary or the backup, and a
// read-only session folder. Each failing save runs in a forked child, since the limits are
// per process (and a read-only folder needs a non-root user to mean anything).
#include <gtest/gtest.h>
#include <pwd.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "mapstation/io/error.hpp"
#include "mapstation/session/session.hpp"
#include "reliability_fixtures.hpp"
#include "test_data.hpp"

namespace mapstation::reliability {
namespace {

namespace fs = std::filesystem;
using session::Session;

// Saves `session` into `dir` in a child limited to `max_file_bytes` per file; 0 when the save
// threw IoError (its text in `message`), 1 when it succeeded.
ChildEnd saveWithFileSizeLimit(Session session, const fs::path& dir, rlim_t max_file_bytes) {
  return runInChild([&](std::string& message) {
    ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG instead of the signal killing us
    const rlimit limit{max_file_bytes, max_file_bytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) {
      message = "setrlimit failed";
      return 2;
    }
    try {
      session::saveSession(session, dir);
    } catch (const io::IoError& e) {
      message = e.what();
      return 0;
    }
    return 1;
  });
}

void expectIntact(const fs::path& dir, const std::string& old_bytes, const std::string& name) {
  EXPECT_EQ(io::readWholeFile(dir / session::kSessionFileName), old_bytes) << "session.json changed";
  EXPECT_EQ(session::loadSession(dir).name, name);
  EXPECT_FALSE(fs::exists(dir / "session.json.tmp")) << "the failed save left its temporary";
}

TEST(SaveFailure, FileSizeLimitWhileWritingTheNewContent) {
  const fs::path dir = test::freshTempDir("save_fsize_new");
  Session old_session = largeSession(5, 1);
  session::saveSession(old_session, dir);
  const std::string old_bytes = io::readWholeFile(dir / session::kSessionFileName);

  // The new session is far larger than the limit; the old one fits under it.
  const ChildEnd end = saveWithFileSizeLimit(largeSession(500, 2), dir, 64 * 1024);
  ASSERT_TRUE(end.exited) << "child killed by signal " << end.signal;
  ASSERT_EQ(end.exit_code, 0) << "the save did not report the failure: " << end.message;
  EXPECT_NE(end.message.find("session.json.tmp"), std::string::npos) << end.message;
  EXPECT_NE(end.message.find("write failed"), std::string::npos) << end.message;
  expectIntact(dir, old_bytes, "large session v1");
}

TEST(SaveFailure, FileSizeLimitWhileCopyingTheBackup) {
  const fs::path dir = test::freshTempDir("save_fsize_backup");
  Session old_session = largeSession(500, 1);  // large: its backup copy exceeds the limit
  session::saveSession(old_session, dir);
  const std::string old_bytes = io::readWholeFile(dir / session::kSessionFileName);
  ASSERT_GT(old_bytes.size(), 64u * 1024u);

  const ChildEnd end = saveWithFileSizeLimit(largeSession(5, 2), dir, 64 * 1024);
  ASSERT_TRUE(end.exited) << "child killed by signal " << end.signal;
  ASSERT_EQ(end.exit_code, 0) << "the save did not report the failure: " << end.message;
  EXPECT_NE(end.message.find(session::kSessionBackupFileName), std::string::npos) << end.message;
  expectIntact(dir, old_bytes, "large session v1");
}

TEST(SaveFailure, ReadOnlyFolder) {
  const fs::path dir = test::freshTempDir("save_read_only");
  Session old_session = largeSession(5, 1);
  session::saveSession(old_session, dir);
  const std::string old_bytes = io::readWholeFile(dir / session::kSessionFileName);
  ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);

  const ChildEnd end = runInChild([&](std::string& message) {
    // root ignores folder permissions: drop to an unprivileged user, as an operator would be.
    if (::geteuid() == 0) {
      const passwd* nobody = ::getpwnam("nobody");
      if (!nobody || ::setgid(nobody->pw_gid) != 0 || ::setuid(nobody->pw_uid) != 0) {
        message = "cannot switch to user nobody";
        return 2;
      }
    }
    Session s = largeSession(5, 2);
    try {
      session::saveSession(s, dir);
    } catch (const io::IoError& e) {
      message = e.what();
      return 0;
    }
    return 1;
  });
  ::chmod(dir.c_str(), 0755);
  ASSERT_TRUE(end.exited) << "child killed by signal " << end.signal;
  ASSERT_EQ(end.exit_code, 0) << "the save did not report the failure: " << end.message;
  EXPECT_NE(end.message.find("session.json.tmp"), std::string::npos) << end.message;
  EXPECT_NE(end.message.find("Permission denied"), std::string::npos) << end.message;
  expectIntact(dir, old_bytes, "large session v1");
}

}  // namespace
}  // namespace mapstation::reliability
