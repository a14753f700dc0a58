#include "pcd_header.hpp"

#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>

#include "header_scanner.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"

namespace mapstation::io::detail {
namespace {

// LZF (PCL's binary_compressed) encodes at most 264 bytes with one 3-byte back-reference, so
// no valid stream expands more than 88-fold; a larger claimed size is a corrupt header.
constexpr std::uint64_t kLzfMaxExpansion = 88;
// More values per point than any real sensor field layout (PCL histograms use a few hundred).
constexpr int kMaxFieldCount = 1 << 16;

std::uint64_t parseCount(const HeaderScanner& scan, std::string_view token, const char* what) {
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size()) {
    scan.failHere(std::string("expected a non-negative integer for ") + what + ", got '" +
                  std::string(token) + "'");
  }
  return value;
}

bool isNumber(std::string_view token, bool integer) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  if (integer) {
    // Signed first; large unsigned 64-bit values do not fit in int64 but are valid U8 values.
    std::int64_t i = 0;
    const auto signed_result = std::from_chars(token.data(), end, i);
    if (signed_result.ec == std::errc() && signed_result.ptr == end) return true;
    std::uint64_t u = 0;
    const auto unsigned_result = std::from_chars(token.data(), end, u);
    return unsigned_result.ec == std::errc() && unsigned_result.ptr == end;
  }
  double d = 0.0;
  const auto result = std::from_chars(token.data(), end, d);
  return result.ec == std::errc() && result.ptr == end;
}

// The number of tokens on a header line after the keyword must match FIELDS.
void expectFieldCount(const HeaderScanner& scan, const PcdHeader& header, std::size_t n,
                      const char* keyword) {
  if (header.fields.empty()) scan.failHere(std::string(keyword) + " before FIELDS");
  if (n != header.fields.size()) {
    scan.failHere(std::string(keyword) + " has " + std::to_string(n) + " entries but FIELDS has " +
                  std::to_string(header.fields.size()));
  }
}

void checkFieldTypes(const HeaderScanner& scan, const PcdHeader& header) {
  for (const auto& f : header.fields) {
    const bool size_ok = f.type == 'F' ? (f.size == 4 || f.size == 8)
                                       : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!size_ok) {
      scan.failHere("field '" + f.name + "' has TYPE " + f.type + " with SIZE " +
                    std::to_string(f.size) + ", which PCD does not define");
    }
  }
}

// Every data line holds one token per value; blank lines are skipped (as PCL does).
void checkAsciiBody(const std::filesystem::path& file, const PcdHeader& header,
                    std::size_t header_lines) {
  TextReader reader(file);
  std::string line;
  for (std::size_t i = 0; i < header_lines; ++i) reader.next(line);
  const std::size_t values = header.valuesPerPoint();
  std::vector<bool> integer;  // per value: whether the field is I/U
  for (const auto& f : header.fields) integer.insert(integer.end(), f.count, f.type != 'F');
  std::uint64_t rows = 0;
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    if (rows == header.points) {
      reader.fail("more data lines than POINTS " + std::to_string(header.points));
    }
    const auto tokens = splitTokens(line, " \t");
    if (tokens.size() != values) {
      reader.fail("expected " + std::to_string(values) + " values per point (FIELDS), found " +
                  std::to_string(tokens.size()));
    }
    for (std::size_t k = 0; k < values; ++k) {
      if (!isNumber(tokens[k], integer[k])) {
        reader.fail(std::string("expected ") + (integer[k] ? "an integer" : "a number") +
                    " for value " + std::to_string(k + 1) + ", got '" + std::string(tokens[k]) + "'");
      }
    }
    ++rows;
  }
  if (rows != header.points) {
    fail(file, "ASCII data ends after " + std::to_string(rows) + " of POINTS " +
                   std::to_string(header.points) + " points (file truncated?)");
  }
}

void checkBinaryBody(const std::filesystem::path& file, const PcdHeader& header, std::uint64_t size) {
  const std::uint64_t available = size - header.data_offset;
  const std::uint64_t point_size = header.pointSize();
  if (header.points > available / point_size) {
    failAtByte(file, header.data_offset,
               "binary data for POINTS " + std::to_string(header.points) + " × " +
                   std::to_string(point_size) + " bytes does not fit in the " +
                   std::to_string(available) + " bytes after the header (file truncated?)");
  }
}

void checkCompressedBody(const std::filesystem::path& file, const PcdHeader& header,
                         std::uint64_t size) {
  const std::uint64_t available = size - header.data_offset;
  if (available < 8) {
    failAtByte(file, header.data_offset, "binary_compressed data lacks its two size words");
  }
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(header.data_offset));
  unsigned char words[8];
  in.read(reinterpret_cast<char*>(words), 8);
  if (!in) failAtByte(file, header.data_offset, "cannot read the binary_compressed size words");
  auto u32 = [&](int at) {
    return std::uint32_t(words[at]) | std::uint32_t(words[at + 1]) << 8 |
           std::uint32_t(words[at + 2]) << 16 | std::uint32_t(words[at + 3]) << 24;
  };
  const std::uint64_t compressed = u32(0), uncompressed = u32(4);
  if (compressed > available - 8) {
    failAtByte(file, header.data_offset,
               "compressed size " + std::to_string(compressed) + " is larger than the " +
                   std::to_string(available - 8) + " bytes left (file truncated?)");
  }
  const std::uint64_t point_size = header.pointSize();
  if (header.points > std::numeric_limits<std::uint32_t>::max() / point_size ||
      uncompressed != header.points * point_size) {
    failAtByte(file, header.data_offset + 4,
               "uncompressed size " + std::to_string(uncompressed) + " does not match POINTS " +
                   std::to_string(header.points) + " × " + std::to_string(point_size) + " bytes");
  }
  if (uncompressed > compressed * kLzfMaxExpansion) {
    failAtByte(file, header.data_offset,
               "uncompressed size " + std::to_string(uncompressed) + " cannot come from " +
                   std::to_string(compressed) + " compressed bytes (corrupt header)");
  }
}

}  // namespace

std::uint64_t PcdHeader::pointSize() const {
  std::uint64_t total = 0;
  for (const auto& f : fields) total += std::uint64_t(f.size) * std::uint64_t(f.count);
  return total;
}

std::size_t PcdHeader::valuesPerPoint() const {
  std::size_t total = 0;
  for (const auto& f : fields) total += static_cast<std::size_t>(f.count);
  return total;
}

std::string PcdHeader::encodingName() const {
  const char* names[] = {"ascii", "binary", "binary_compressed"};
  return "PCD " + (version.empty() ? std::string("(no VERSION)") : version) + " " +
         names[static_cast<int>(data)];
}

std::vector<std::string> PcdHeader::fieldNames() const {
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.name);
  return names;
}

PcdHeader validatePcdFile(const std::filesystem::path& file) {
  HeaderScanner scan(file);
  PcdHeader header;
  bool have_size = false, have_type = false, have_width = false, have_height = false,
       have_points = false, have_data = false;
  std::set<std::string> seen;
  std::string_view raw;
  while (!have_data && scan.next(raw)) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto tokens = splitTokens(line, " \t");
    const std::string keyword(tokens[0]);
    const std::size_t n = tokens.size() - 1;
    if (!seen.insert(keyword == "COLUMNS" ? std::string("FIELDS") : keyword).second) {
      scan.failHere(keyword + " given twice");
    }
    if (keyword == "VERSION") {
      header.version = n > 0 ? std::string(tokens[1]) : std::string();
    } else if (keyword == "FIELDS" || keyword == "COLUMNS") {
      if (n == 0) scan.failHere("FIELDS names no field");
      for (std::size_t i = 1; i <= n; ++i) header.fields.push_back({std::string(tokens[i]), 4, 'F', 1});
    } else if (keyword == "SIZE") {
      expectFieldCount(scan, header, n, "SIZE");
      for (std::size_t i = 0; i < n; ++i) {
        header.fields[i].size = static_cast<int>(parseCount(scan, tokens[i + 1], "SIZE"));
      }
      have_size = true;
    } else if (keyword == "TYPE") {
      if (!have_size) scan.failHere("TYPE before SIZE");
      expectFieldCount(scan, header, n, "TYPE");
      for (std::size_t i = 0; i < n; ++i) {
        const std::string_view t = tokens[i + 1];
        if (t != "I" && t != "U" && t != "F") {
          scan.failHere("TYPE must be I, U or F, got '" + std::string(t) + "'");
        }
        header.fields[i].type = t[0];
      }
      checkFieldTypes(scan, header);
      have_type = true;
    } else if (keyword == "COUNT") {
      if (!have_type) scan.failHere("COUNT before TYPE");
      expectFieldCount(scan, header, n, "COUNT");
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t c = parseCount(scan, tokens[i + 1], "COUNT");
        if (c == 0 || c > kMaxFieldCount) {
          scan.failHere("COUNT " + std::to_string(c) + " of field '" + header.fields[i].name +
                        "' is out of range (1.." + std::to_string(kMaxFieldCount) + ")");
        }
        header.fields[i].count = static_cast<int>(c);
      }
    } else if (keyword == "WIDTH" || keyword == "HEIGHT" || keyword == "POINTS") {
      if (n != 1) scan.failHere(keyword + " needs exactly one value");
      const std::uint64_t v = parseCount(scan, tokens[1], keyword.c_str());
      if (v > std::numeric_limits<std::uint32_t>::max()) {
        scan.failHere(keyword + " " + std::to_string(v) + " is larger than PCD allows (2^32 - 1)");
      }
      if (keyword == "WIDTH") header.width = v, have_width = true;
      if (keyword == "HEIGHT") header.height = v, have_height = true;
      if (keyword == "POINTS") header.points = v, have_points = true;
    } else if (keyword == "VIEWPOINT") {
      if (n != 7) scan.failHere("VIEWPOINT needs 7 values (tx ty tz qw qx qy qz)");
    } else if (keyword == "DATA") {
      if (n != 1) scan.failHere("DATA needs exactly one value");
      const std::string_view d = tokens[1];
      if (d == "ascii") header.data = PcdData::Ascii;
      else if (d == "binary") header.data = PcdData::Binary;
      else if (d == "binary_compressed") header.data = PcdData::BinaryCompressed;
      else scan.failHere("unknown DATA encoding '" + std::string(d) + "' (expected ascii, binary or binary_compressed)");
      header.data_offset = scan.offset();
      have_data = true;
    } else {
      scan.failHere("unknown PCD header keyword '" + keyword +
                    "' (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA)");
    }
  }
  if (!have_data) {
    if (!scan.scannedWholeFile()) fail(file, "no DATA line in the first 1 MiB: not a PCD file?");
    fail(file, "PCD header has no DATA line (not a PCD file, or truncated header)");
  }
  const std::size_t data_line = scan.lineNumber();
  if (header.fields.empty()) failAtLine(file, data_line, "PCD header has no FIELDS line");
  if (!have_size || !have_type) failAtLine(file, data_line, "PCD header lacks SIZE or TYPE");
  if (!have_width) failAtLine(file, data_line, "PCD header has no WIDTH line");
  if (!have_points) failAtLine(file, data_line, "PCD header has no POINTS line");
  if (!have_height) header.height = 1;
  if (header.width * header.height != header.points) {
    failAtLine(file, data_line,
               "WIDTH " + std::to_string(header.width) + " × HEIGHT " + std::to_string(header.height) +
                   " does not equal POINTS " + std::to_string(header.points));
  }

  const std::uint64_t size = scan.fileSize();
  switch (header.data) {
    case PcdData::Ascii:
      // No allocation depends on POINTS before PCL runs, and the scan stops at the end of the
      // file, so an absurd POINTS simply ends as "ASCII data ends after N of POINTS M".
      checkAsciiBody(file, header, data_line);
      break;
    case PcdData::Binary:
      checkBinaryBody(file, header, size);
      break;
    case PcdData::BinaryCompressed:
      checkCompressedBody(file, header, size);
      break;
  }
  return header;
}

}  // namespace mapstation::io::detail
