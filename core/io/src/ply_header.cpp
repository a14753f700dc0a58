#include "ply_header.hpp"

#include <charconv>
#include <limits>
#include <optional>

#include "header_scanner.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"

namespace mapstation::io::detail {
namespace {

struct PlyType {
  const char* name;
  int size;
  bool is_float;
};

// Both the classic names and the sized ones that newer writers use.
constexpr PlyType kTypes[] = {
    {"char", 1, false},   {"int8", 1, false},   {"uchar", 1, false},   {"uint8", 1, false},
    {"short", 2, false},  {"int16", 2, false},  {"ushort", 2, false},  {"uint16", 2, false},
    {"int", 4, false},    {"int32", 4, false},  {"uint", 4, false},    {"uint32", 4, false},
    {"float", 4, true},   {"float32", 4, true}, {"double", 8, true},   {"float64", 8, true},
};

const PlyType& typeOrFail(const HeaderScanner& scan, std::string_view name) {
  for (const auto& t : kTypes) {
    if (name == t.name) return t;
  }
  scan.failHere("unknown PLY property type '" + std::string(name) + "'");
}

std::uint64_t parseCount(const HeaderScanner& scan, std::string_view token) {
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size()) {
    scan.failHere("expected a non-negative element count, got '" + std::string(token) + "'");
  }
  return value;
}

// Parses an ASCII value; integers must be whole numbers. nan/inf are accepted for float
// properties (PCL reads them; non-finite points are dropped later and counted).
void checkAsciiValue(const TextReader& reader, std::string_view token, bool is_float,
                     const std::string& what) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  if (is_float) {
    double d = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), end, d);
    if (token.empty() || ec != std::errc() || ptr != end) {
      reader.fail("expected a number for " + what + ", got '" + std::string(token) + "'");
    }
  } else {
    std::int64_t i = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), end, i);
    if (token.empty() || ec != std::errc() || ptr != end) {
      reader.fail("expected an integer for " + what + ", got '" + std::string(token) + "'");
    }
  }
}

void checkAsciiBody(const std::filesystem::path& file, const PlyHeader& header) {
  TextReader reader(file);
  std::string line;
  for (std::size_t i = 0; i < header.header_lines; ++i) reader.next(line);
  for (const auto& element : header.elements) {
    for (std::uint64_t item = 0; item < element.count; ++item) {
      if (!reader.next(line)) {
        fail(file, "ASCII data ends after " + std::to_string(item) + " of " +
                       std::to_string(element.count) + " '" + element.name + "' items (file truncated?)");
      }
      const auto tokens = splitTokens(line, " \t");
      std::size_t k = 0;
      for (const auto& p : element.properties) {
        if (k >= tokens.size()) {
          reader.fail("too few values: '" + element.name + "' property '" + p.name + "' is missing");
        }
        if (p.is_list) {
          checkAsciiValue(reader, tokens[k], false, "the length of list '" + p.name + "'");
          const long long n = std::stoll(std::string(tokens[k++]));
          if (n < 0 || static_cast<unsigned long long>(n) > tokens.size() - k) {
            reader.fail("list '" + p.name + "' claims " + std::to_string(n) + " values, the line has " +
                        std::to_string(tokens.size() - k) + " left");
          }
          for (long long j = 0; j < n; ++j) checkAsciiValue(reader, tokens[k++], p.is_float, "'" + p.name + "'");
        } else {
          checkAsciiValue(reader, tokens[k++], p.is_float, "property '" + p.name + "'");
        }
      }
      if (k != tokens.size()) {
        reader.fail("expected " + std::to_string(k) + " values for a '" + element.name +
                    "' item, found " + std::to_string(tokens.size()));
      }
    }
  }
}

// Binary: each element's items take at least `minimum` bytes each; walking the elements in
// order keeps the sum from overflowing.
void checkBinaryFits(const std::filesystem::path& file, const PlyHeader& header, std::uint64_t available) {
  for (const auto& element : header.elements) {
    const std::uint64_t minimum = element.minBinarySize();
    if (minimum == 0) continue;
    if (element.count > available / minimum) {
      failAtByte(file, header.data_offset,
                 "element " + element.name + " count " + std::to_string(element.count) + " needs at least " +
                     (element.count > UINT64_MAX / minimum ? std::string("2^64")
                                                           : std::to_string(element.count * minimum)) +
                     " bytes but only " + std::to_string(available) +
                     " are left after the header (count too large or file truncated)");
    }
    available -= element.count * minimum;
  }
}

}  // namespace

std::uint64_t PlyElement::minBinarySize() const {
  std::uint64_t total = 0;
  for (const auto& p : properties) total += p.is_list ? p.list_count_size : p.size;
  return total;
}

const PlyElement* PlyHeader::vertex() const {
  for (const auto& e : elements) {
    if (e.name == "vertex") return &e;
  }
  return nullptr;
}

std::string PlyHeader::encodingName() const {
  const char* names[] = {"ascii", "binary_little_endian", "binary_big_endian"};
  return std::string("PLY ") + names[static_cast<int>(encoding)] + " " + version;
}

std::vector<std::string> PlyHeader::vertexPropertyNames() const {
  std::vector<std::string> names;
  if (const auto* v = vertex()) {
    for (const auto& p : v->properties) names.push_back(p.name);
  }
  return names;
}

PlyHeader validatePlyFile(const std::filesystem::path& file) {
  HeaderScanner scan(file);
  PlyHeader header;
  std::string_view line;
  if (!scan.next(line) || trim(line) != "ply") {
    failAtByte(file, 0, "not a PLY file: the first line must be 'ply'");
  }
  bool have_format = false, have_end = false;
  // PCL sizes the cloud from `obj_info num_cols` / `num_rows` (Cyberware scans), in any order
  // against the vertex element, and then writes every vertex into it: columns × rows must be the
  // vertex count, or its reader overruns the buffer (found by fuzz_ply).
  std::optional<std::uint64_t> num_cols, num_rows;
  while (!have_end && scan.next(line)) {
    const auto tokens = splitTokens(line, " \t");
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "obj_info" && tokens.size() >= 3 && (tokens[1] == "num_cols" || tokens[1] == "num_rows")) {
      (tokens[1] == "num_cols" ? num_cols : num_rows) = parseCount(scan, tokens[2]);
      continue;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (have_format) scan.failHere("format given twice");
      if (tokens.size() != 3) scan.failHere("format needs an encoding and a version");
      if (tokens[1] == "ascii") header.encoding = PlyEncoding::Ascii;
      else if (tokens[1] == "binary_little_endian") header.encoding = PlyEncoding::BinaryLittleEndian;
      else if (tokens[1] == "binary_big_endian") header.encoding = PlyEncoding::BinaryBigEndian;
      else scan.failHere("unknown PLY format '" + std::string(tokens[1]) + "'");
      if (tokens[2] != "1.0") scan.failHere("unsupported PLY version '" + std::string(tokens[2]) + "'");
      header.version = std::string(tokens[2]);
      have_format = true;
    } else if (keyword == "element") {
      if (tokens.size() != 3) scan.failHere("element needs a name and a count");
      header.elements.push_back({std::string(tokens[1]), parseCount(scan, tokens[2]), {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) scan.failHere("property before any element");
      PlyProperty p;
      if (tokens.size() == 5 && tokens[1] == "list") {
        const PlyType& count_type = typeOrFail(scan, tokens[2]);
        const PlyType& value_type = typeOrFail(scan, tokens[3]);
        if (count_type.is_float) scan.failHere("a list count must have an integer type");
        p = {std::string(tokens[4]), value_type.size, value_type.is_float, true, count_type.size};
      } else if (tokens.size() == 3) {
        const PlyType& type = typeOrFail(scan, tokens[1]);
        p = {std::string(tokens[2]), type.size, type.is_float, false, 0};
      } else {
        scan.failHere("malformed property line");
      }
      header.elements.back().properties.push_back(p);
    } else if (keyword == "end_header") {
      have_end = true;
    } else {
      scan.failHere("unknown PLY header keyword '" + std::string(keyword) + "'");
    }
  }
  if (!have_end) fail(file, "PLY header has no end_header line (truncated or not a PLY file)");
  if (!have_format) fail(file, "PLY header has no format line");
  header.data_offset = scan.offset();
  header.header_lines = scan.lineNumber();

  // An element without properties takes no bytes, so no size check can bound its count, and
  // PCL's parser loops over every item: 10^12 of them hang the reader (found by fuzz_ply).
  for (const auto& element : header.elements) {
    if (element.properties.empty() && element.count > 0) {
      failAtLine(file, header.header_lines,
                 "element " + element.name + " has " + std::to_string(element.count) + " items but no properties");
    }
  }
  const PlyElement* vertex = header.vertex();
  if (!vertex) fail(file, "PLY file has no vertex element");
  if (num_cols || num_rows) {
    const std::uint64_t cols = num_cols.value_or(vertex->count), rows = num_rows.value_or(1);
    if (rows == 0 || cols != vertex->count / rows || cols * rows != vertex->count) {
      failAtLine(file, header.header_lines,
                 "obj_info num_cols " + std::to_string(cols) + " x num_rows " + std::to_string(rows) +
                     " does not match the " + std::to_string(vertex->count) + " vertices");
    }
  }
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& p : vertex->properties) found = found || (p.name == axis && !p.is_list);
    if (!found) fail(file, std::string("PLY vertex element has no '") + axis + "' property");
  }

  // ASCII is scanned line by line (bounded by the file itself, nothing is allocated from the
  // counts); binary must have room for every element's fixed part.
  if (header.encoding == PlyEncoding::Ascii) {
    checkAsciiBody(file, header);
  } else {
    checkBinaryFits(file, header, scan.fileSize() - header.data_offset);
  }
  return header;
}

}  // namespace mapstation::io::detail
