#include "mapstation/io/text_reader.hpp"

#include <charconv>
#include <cmath>

#include "mapstation/io/error.hpp"

namespace mapstation::io {

TextReader::TextReader(const std::filesystem::path& file) : path_(file) {
  fileSizeOrFail(file);
  in_.open(file, std::ios::binary);
  if (!in_) io::fail(file, "cannot open for reading");
}

bool TextReader::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

void TextReader::fail(const std::string& problem) const { failAtLine(path_, line_number_, problem); }

double TextReader::toDouble(std::string_view token, const char* what, bool allow_non_finite) const {
  token = trim(token);
  double value = 0.0;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (!token.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (token.empty() || ec != std::errc() || ptr != end) {
    fail(std::string("expected a number for ") + what + ", got '" + std::string(token) + "'");
  }
  if (!allow_non_finite && !std::isfinite(value)) {
    fail(std::string("non-finite value for ") + what + " ('" + std::string(token) + "')");
  }
  return value;
}

std::int64_t TextReader::toInt(std::string_view token, const char* what) const {
  token = trim(token);
  std::int64_t value = 0;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (!token.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (token.empty() || ec != std::errc() || ptr != end) {
    fail(std::string("expected an integer for ") + what + ", got '" + std::string(token) + "'");
  }
  return value;
}

std::vector<std::string_view> splitTokens(std::string_view line, std::string_view separators) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    const std::size_t start = line.find_first_not_of(separators, i);
    if (start == std::string_view::npos) break;
    std::size_t stop = line.find_first_of(separators, start);
    if (stop == std::string_view::npos) stop = line.size();
    out.push_back(line.substr(start, stop - start));
    i = stop;
  }
  return out;
}

std::vector<std::string_view> splitFields(std::string_view line, char separator) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t stop = line.find(separator, start);
    if (stop == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, stop - start)));
    start = stop + 1;
  }
}

std::string_view trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool isBlankOrComment(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace mapstation::io
