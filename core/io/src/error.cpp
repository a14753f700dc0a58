#include "mapstation/io/error.hpp"

#include <fstream>
#include <iterator>
#include <system_error>

namespace mapstation::io {
namespace {

std::string compose(const std::filesystem::path& file, const std::string& location,
                    const std::string& problem) {
  std::string s = file.string();
  if (!location.empty()) s += ": " + location;
  return s + ": " + problem;
}

}  // namespace

IoError::IoError(const std::filesystem::path& file, std::string location, std::string problem)
    : std::runtime_error(compose(file, location, problem)),
      file_(file.string()),
      location_(std::move(location)),
      problem_(std::move(problem)) {}

void fail(const std::filesystem::path& file, const std::string& problem) {
  throw IoError(file, "", problem);
}

void failAtLine(const std::filesystem::path& file, std::size_t line, const std::string& problem) {
  throw IoError(file, "line " + std::to_string(line), problem);
}

void failAtByte(const std::filesystem::path& file, std::uint64_t offset, const std::string& problem) {
  throw IoError(file, "byte " + std::to_string(offset), problem);
}

std::uint64_t fileSizeOrFail(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) fail(file, "file does not exist");
  if (!std::filesystem::is_regular_file(status)) fail(file, "not a regular file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) fail(file, "cannot read file size: " + ec.message());
  return size;
}

std::string readWholeFile(const std::filesystem::path& file) {
  fileSizeOrFail(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(file, "read failed");
  return bytes;
}

void checkCountFits(const std::filesystem::path& file, std::uint64_t count, std::uint64_t bytes_each,
                    std::uint64_t available_bytes, const std::string& field) {
  if (bytes_each == 0) return;
  if (count > available_bytes / bytes_each) {
    fail(file, field + " " + std::to_string(count) + " needs " +
                   (count > UINT64_MAX / bytes_each ? std::string("more than 2^64")
                                                    : std::to_string(count * bytes_each)) +
                   " bytes but only " + std::to_string(available_bytes) + " are in the file");
  }
}

}  // namespace mapstation::io
