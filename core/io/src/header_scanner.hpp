#pragma once
// The text header at the start of a PCD or PLY file, read line by line with line numbers and the
// byte offset where each line ends (which is where the binary data starts after the last one).
// Only the first `max_header_bytes` are looked at, so a binary file without the expected header
// is never read whole as one "line".
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace mapstation::io::detail {

class HeaderScanner {
 public:
  // Fails (IoError) when the file does not exist or cannot be read.
  explicit HeaderScanner(const std::filesystem::path& file, std::size_t max_header_bytes = 1 << 20);

  // Next line without its "\n" or "\r\n". False when the scanned bytes are used up; a last line
  // without a newline counts only when the whole file was scanned (the file ends there).
  bool next(std::string_view& line);
  std::size_t lineNumber() const { return line_number_; }
  // Byte just after the line last returned (after its newline).
  std::uint64_t offset() const { return position_; }
  std::uint64_t fileSize() const { return file_size_; }
  // False when the file is longer than the scan limit (so `next` returning false is not the end).
  bool scannedWholeFile() const { return head_.size() == file_size_; }
  const std::filesystem::path& path() const { return path_; }

  [[noreturn]] void failHere(const std::string& problem) const;

 private:
  std::filesystem::path path_;
  std::uint64_t file_size_ = 0;
  std::string head_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

}  // namespace mapstation::io::detail
