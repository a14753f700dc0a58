#pragma once
// Line-by-line reading of text formats with strict number parsing and line numbers in errors.
// Every text parser in io/ uses it, so all of them report problems the same way.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace mapstation::io {

class TextReader {
 public:
  // Opens `file`; fails (IoError) when it does not exist or cannot be read.
  explicit TextReader(const std::filesystem::path& file);

  // Next line without its line ending (handles \r\n); false at end of file.
  bool next(std::string& line);
  std::size_t lineNumber() const { return line_number_; }
  const std::filesystem::path& path() const { return path_; }

  [[noreturn]] void fail(const std::string& problem) const;

  // Strict parsers: the whole token must be a number; on failure they name the token and line.
  // allow_non_finite=false rejects nan/inf with "non-finite value".
  double toDouble(std::string_view token, const char* what, bool allow_non_finite = false) const;
  std::int64_t toInt(std::string_view token, const char* what) const;

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::size_t line_number_ = 0;
};

// Splits on any of `separators`, dropping empty tokens (so runs of spaces count once).
std::vector<std::string_view> splitTokens(std::string_view line, std::string_view separators = " \t");
// Splits on a single separator keeping empty fields (for CSV, where an empty field is an error).
std::vector<std::string_view> splitFields(std::string_view line, char separator);
std::string_view trim(std::string_view s);
// True for an empty line or one whose first non-blank character is '#'.
bool isBlankOrComment(std::string_view line);

}  // namespace mapstation::io
