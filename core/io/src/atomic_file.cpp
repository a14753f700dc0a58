#include "mapstation/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "mapstation/io/error.hpp"

namespace mapstation::io {
namespace {

std::string errnoText() { return std::strerror(errno); }

void fsyncPath(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) {
    if (directory) return;  // some filesystems do not allow opening folders; the rename still holds
    fail(path, "cannot open to sync: " + errnoText());
  }
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0 && !directory) {
    errno = saved;
    fail(path, "fsync failed: " + errnoText());
  }
}


}  // namespace

void writeAndSync(const std::filesystem::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create: " + errnoText());
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errnoText();
      ::close(fd);
      ::unlink(path.c_str());
      fail(path, "write failed: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = errnoText();
    ::close(fd);
    ::unlink(path.c_str());
    fail(path, "fsync failed: " + why);
  }
  if (::close(fd) != 0) {
    const std::string why = errnoText();
    ::unlink(path.c_str());
    fail(path, "close failed: " + why);
  }
}

std::filesystem::path temporaryPathFor(const std::filesystem::path& file) {
  return std::filesystem::path(file.string() + ".tmp");
}

void commitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& file) {
  fsyncPath(temporary, false);
  if (::rename(temporary.c_str(), file.c_str()) != 0) {
    const std::string why = errnoText();
    ::unlink(temporary.c_str());
    fail(file, "cannot replace with " + temporary.string() + ": " + why);
  }
  const auto parent = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  fsyncPath(parent, true);
}

void writeFileAtomically(const std::filesystem::path& file, const std::string& content) {
  const auto temporary = temporaryPathFor(file);
  writeAndSync(temporary, content);
  commitTemporary(temporary, file);
}

void writeFileAtomically(const std::filesystem::path& file,
                         const std::function<void(std::ostream&)>& write) {
  std::ostringstream out;
  write(out);
  if (!out) fail(file, "formatting the content failed");
  writeFileAtomically(file, out.str());
}

}  // namespace mapstation::io
