#include "ply_header.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "cloud_decoding.hpp"
#include "header_scanner.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"

namespace mapstation::io::detail {
namespace {

// Both the classic names and the sized ones that newer writers use.
constexpr PlyType kTypes[] = {
    {"char", 1, false, true},    {"int8", 1, false, true},     {"uchar", 1, false, false},
    {"uint8", 1, false, false},  {"short", 2, false, true},    {"int16", 2, false, true},
    {"ushort", 2, false, false}, {"uint16", 2, false, false},  {"int", 4, false, true},
    {"int32", 4, false, true},   {"uint", 4, false, false},    {"uint32", 4, false, false},
    {"float", 4, true, true},    {"float32", 4, true, true},   {"double", 8, true, true},
    {"float64", 8, true, true},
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

bool fitsInteger(std::int64_t v, const PlyType& type) {
  if (!type.is_signed && v < 0) return false;
  const int bits = 8 * type.size - (type.is_signed ? 1 : 0);
  const std::int64_t hi = (std::int64_t(1) << bits) - 1;  // sizes are 1, 2 or 4 bytes
  const std::int64_t lo = type.is_signed ? -hi - 1 : 0;
  return v >= lo && v <= hi;
}

// What a value is, for messages: "property 'x'", "the length of list 'vertex_indices'", "'n'"
// (a list's value). Built only for an error: this runs for every value of the file.
struct ValueRole {
  const char* prefix;
  const std::string& name;
  std::string describe() const { return prefix + ("'" + name + "'"); }
};

// An ASCII value as its type holds it. nan/inf are accepted for float types (non-finite points
// are dropped and counted later); integers must be whole and within their type.
double parseAsciiValue(const TextReader& reader, std::string_view token, const PlyType& type, const ValueRole& role) {
  const std::string_view original = token;
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  if (type.is_float) {
    if (type.size == 4) {
      float f = 0.0f;
      const auto [ptr, ec] = std::from_chars(token.data(), end, f);
      if (!token.empty() && ec == std::errc() && ptr == end) return f;
    }
    double d = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), end, d);
    if (token.empty() || ec != std::errc() || ptr != end) {
      reader.fail("expected a number for " + role.describe() + ", got '" + std::string(original) + "'");
    }
    return type.size == 4 ? narrowToFloat(d) : d;
  }
  std::int64_t i = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), end, i);
  if (token.empty() || (ec != std::errc() && ec != std::errc::result_out_of_range) || ptr != end) {
    reader.fail("expected an integer for " + role.describe() + ", got '" + std::string(original) + "'");
  }
  if (ec != std::errc() || !fitsInteger(i, type)) {
    reader.fail("value " + std::string(original) + " for " + role.describe() + " is out of range of type " +
                type.name);
  }
  return static_cast<double>(i);
}

}  // namespace

void walkPlyAsciiData(const std::filesystem::path& file, const PlyHeader& header, const PlyAsciiVisitor& visit) {
  TextReader reader(file);
  std::string line;
  for (std::size_t i = 0; i < header.header_lines; ++i) reader.next(line);
  std::vector<double> values;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    values.resize(element.properties.size());
    for (std::uint64_t item = 0; item < element.count; ++item) {
      if (!reader.next(line)) {
        fail(file, "ASCII data ends after " + std::to_string(item) + " of " +
                       std::to_string(element.count) + " '" + element.name + "' items (file truncated?)");
      }
      const auto tokens = splitTokens(line, " \t");
      std::size_t k = 0;
      for (std::size_t j = 0; j < element.properties.size(); ++j) {
        const PlyProperty& p = element.properties[j];
        if (k >= tokens.size()) {
          reader.fail("too few values: '" + element.name + "' property '" + p.name + "' is missing");
        }
        if (p.is_list) {
          const double n = parseAsciiValue(reader, tokens[k++], p.list_count_type, {"the length of list ", p.name});
          if (n < 0 || n > static_cast<double>(tokens.size() - k)) {
            reader.fail("list '" + p.name + "' claims " + std::to_string(static_cast<long long>(n)) +
                        " values, the line has " + std::to_string(tokens.size() - k) + " left");
          }
          for (long long m = static_cast<long long>(n); m > 0; --m) {
            parseAsciiValue(reader, tokens[k++], p.type, {"", p.name});
          }
          values[j] = n;
        } else {
          values[j] = parseAsciiValue(reader, tokens[k++], p.type, {"property ", p.name});
        }
      }
      if (k != tokens.size()) {
        reader.fail("expected " + std::to_string(k) + " values for a '" + element.name +
                    "' item, found " + std::to_string(tokens.size()));
      }
      if (visit) visit(PlyAsciiItem{e, item, &values});
    }
  }
}

// Binary: each element's items take at least `minimum` bytes each; walking the elements in
// order keeps the sum from overflowing.
void checkPlyBinaryFits(const std::filesystem::path& file, const PlyHeader& header) {
  const std::uint64_t size = fileSizeOrFail(file);
  std::uint64_t available = size > header.data_offset ? size - header.data_offset : 0;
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

std::uint64_t PlyElement::minBinarySize() const {
  std::uint64_t total = 0;
  for (const auto& p : properties) total += p.is_list ? p.list_count_type.size : p.type.size;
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

PlyHeader readPlyHeader(const std::filesystem::path& file) {
  HeaderScanner scan(file);
  PlyHeader header;
  std::string_view line;
  if (!scan.next(line) || trim(line) != "ply") {
    failAtByte(file, 0, "not a PLY file: the first line must be 'ply'");
  }
  bool have_format = false, have_end = false;
  // `obj_info num_cols` / `num_rows` (Cyberware scans) give the vertices' grid: a grid other than
  // the vertex count means a corrupt header (PCL's reader, which MapStation used before,
  // overran its buffer on such a file: found by fuzz_ply).
  std::optional<std::uint64_t> num_cols, num_rows;
  while (!have_end && scan.next(line)) {
    const auto tokens = splitTokens(line, " \t");
    if (tokens.empty()) continue;
    // PLY puts each keyword at the start of its line; an indented one is a damaged header (PCL's
    // reader aborted on an indented obj_info line: found by fuzz_ply).
    if (line.front() == ' ' || line.front() == '\t') scan.failHere("header line starts with whitespace");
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
        p = {std::string(tokens[4]), value_type, true, count_type};
      } else if (tokens.size() == 3) {
        const PlyType& type = typeOrFail(scan, tokens[1]);
        p = {std::string(tokens[2]), type, false, {}};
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

  // An element without properties takes no bytes, so no size check can bound its count, and a
  // reader loops over every item: 10^12 of them hang it (found by fuzz_ply in PCL's reader).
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

  return header;
}

}  // namespace mapstation::io::detail
