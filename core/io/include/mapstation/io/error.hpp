#pragma once
// The one error type of every reader and writer: it names the file, where in it (line or byte
// offset) and what is wrong, so the CLI can print a single clear line.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace mapstation::io {

class IoError : public std::runtime_error {
 public:
  // `location` is e.g. "line 12" or "byte 4096"; empty when the problem concerns the whole file.
  IoError(const std::filesystem::path& file, std::string location, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& location() const { return location_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, location_, problem_;
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& problem);
[[noreturn]] void failAtLine(const std::filesystem::path& file, std::size_t line, const std::string& problem);
[[noreturn]] void failAtByte(const std::filesystem::path& file, std::uint64_t offset, const std::string& problem);

// What a reader noticed but tolerated (e.g. points with NaN coordinates that were dropped).
struct ReadReport {
  std::size_t dropped_non_finite = 0;
  std::vector<std::string> warnings;
  void warn(std::string message) { warnings.push_back(std::move(message)); }
};

// Size of a regular file; fails with a clear message when it does not exist or is not a file.
std::uint64_t fileSizeOrFail(const std::filesystem::path& file);
// The whole file as bytes; fails naming the file when it is missing or unreadable.
std::string readWholeFile(const std::filesystem::path& file);

// Guards allocations driven by size fields: `count` items of `bytes_each` must fit in
// `available_bytes` of the file; otherwise fails naming the field (e.g. "point count").
void checkCountFits(const std::filesystem::path& file, std::uint64_t count, std::uint64_t bytes_each,
                    std::uint64_t available_bytes, const std::string& field);

}  // namespace mapstation::io
