#include "header_scanner.hpp"

#include <algorithm>
#include <fstream>

#include "mapstation/io/error.hpp"

namespace mapstation::io::detail {

HeaderScanner::HeaderScanner(const std::filesystem::path& file, std::size_t max_header_bytes)
    : path_(file), file_size_(fileSizeOrFail(file)) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  head_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(file_size_, max_header_bytes)));
  in.read(head_.data(), static_cast<std::streamsize>(head_.size()));
  if (static_cast<std::size_t>(in.gcount()) != head_.size()) fail(file, "cannot read the header");
}

bool HeaderScanner::next(std::string_view& line) {
  if (position_ >= head_.size()) return false;
  const std::size_t newline = head_.find('\n', position_);
  std::size_t end = newline;
  if (newline == std::string::npos) {
    if (head_.size() < file_size_) return false;  // the line goes on past the scan limit
    end = head_.size();
  }
  line = std::string_view(head_).substr(position_, end - position_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position_ = newline == std::string::npos ? head_.size() : newline + 1;
  ++line_number_;
  return true;
}

void HeaderScanner::failHere(const std::string& problem) const {
  failAtLine(path_, line_number_, problem);
}

}  // namespace mapstation::io::detail
