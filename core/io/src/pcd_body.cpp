// PCD data decoding (see pcd_body.hpp) and readPcdFile, the PCD entry of decodeCloudFile.
// Layouts, from the header: ascii has one line per point and one token per value; binary has the
// points one after another (row-major), each Σ size × count bytes; binary_compressed has two
// little-endian uint32 words (compressed, uncompressed size) and an LZF stream that decompresses
// to the same bytes column-major: every point's field 0, then every point's field 1, ...
// Values are little-endian (PCL writes host order; every host it runs on is little-endian).
#include "pcd_body.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "cloud_decoding.hpp"
#include "little_endian.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"

namespace mapstation::io::detail {
namespace {

// One LZF back-reference (3 bytes) yields at most 264 bytes (see pcd_header.cpp).
constexpr std::uint64_t kLzfMaxExpansion = 88;
// Binary data is read this many bytes at a time (at least one point), not all at once.
constexpr std::uint64_t kBinaryChunkBytes = 1 << 22;

using Loader = double (*)(const unsigned char*);

template <typename T>
double loadAs(const unsigned char* p) {
  return static_cast<double>(loadLittleEndian<T>(p));
}

// nullptr for a TYPE/SIZE pair PCD does not define (the validator rejects those already).
Loader loaderFor(const PcdField& f) {
  if (f.type == 'F') return f.size == 4 ? &loadAs<float> : f.size == 8 ? &loadAs<double> : nullptr;
  const bool is_signed = f.type == 'I';
  if (!is_signed && f.type != 'U') return nullptr;
  switch (f.size) {
    case 1: return is_signed ? &loadAs<std::int8_t> : &loadAs<std::uint8_t>;
    case 2: return is_signed ? &loadAs<std::int16_t> : &loadAs<std::uint16_t>;
    case 4: return is_signed ? &loadAs<std::int32_t> : &loadAs<std::uint32_t>;
    case 8: return is_signed ? &loadAs<std::int64_t> : &loadAs<std::uint64_t>;
    default: return nullptr;
  }
}

// A field we read, and where its first value lies within a point.
struct Column {
  const PcdField* field = nullptr;
  std::uint64_t byte_offset = 0;  // Σ size × count of the fields before it
  std::size_t value_index = 0;    // Σ count of the fields before it (its ASCII token)
  Loader load = nullptr;
};

struct Columns {
  Column x, y, z;
  std::optional<Column> intensity, time;
};

// The first field named like one of `names`, in their order of preference.
template <typename Names>
std::optional<Column> findColumn(const PcdHeader& header, const Names& names) {
  for (const char* name : names) {
    std::uint64_t offset = 0;
    std::size_t value = 0;
    for (const PcdField& f : header.fields) {
      if (f.name == name) return Column{&f, offset, value, loaderFor(f)};
      offset += std::uint64_t(f.size) * std::uint64_t(f.count);
      value += static_cast<std::size_t>(f.count);
    }
  }
  return std::nullopt;
}

// The same choice of fields as for PLY (ply_body.cpp); "_" (padding) never matches.
Columns selectColumns(const std::filesystem::path& file, const PcdHeader& header) {
  using One = std::initializer_list<const char*>;
  const auto x = findColumn(header, One{"x"}), y = findColumn(header, One{"y"}), z = findColumn(header, One{"z"});
  if (!x || !y || !z) fail(file, "the cloud has no x, y, z fields");
  Columns columns{*x, *y, *z, findColumn(header, kIntensityFieldNames), findColumn(header, kTimeFieldNames)};
  for (const Column* c : {&columns.x, &columns.y, &columns.z, columns.intensity ? &*columns.intensity : nullptr,
                          columns.time ? &*columns.time : nullptr}) {
    if (c && !c->load) {
      fail(file, "field '" + c->field->name + "' has TYPE " + c->field->type + " with SIZE " +
                     std::to_string(c->field->size) + ", which PCD does not define");
    }
  }
  return columns;
}

// Fills points [first, first + count) of `cloud`; `at(column, i)` is where the column's value of
// the i-th of them lies.
template <typename At>
void fillPoints(geometry::PointCloud& cloud, const Columns& c, std::size_t first, std::size_t count, At at) {
  for (std::size_t i = 0; i < count; ++i) {
    cloud.points[first + i] = Eigen::Vector3d(c.x.load(at(c.x, i)), c.y.load(at(c.y, i)), c.z.load(at(c.z, i)));
    if (c.intensity) cloud.intensity[first + i] = narrowToFloat(c.intensity->load(at(*c.intensity, i)));
    if (c.time) cloud.time[first + i] = c.time->load(at(*c.time, i));
  }
}

// ---- ascii ---------------------------------------------------------------------------------

bool fitsInteger(std::int64_t v, const PcdField& f) {
  if (f.type == 'U' && v < 0) return false;
  if (f.size >= 8) return true;
  const int bits = 8 * f.size - (f.type == 'I' ? 1 : 0);
  const std::int64_t hi = (std::int64_t(1) << bits) - 1;
  const std::int64_t lo = f.type == 'I' ? -hi - 1 : 0;
  return v >= lo && v <= hi;
}

// The value of `token` as a field of type `f` holds it. The syntax is the validator's (isNumber
// in pcd_header.cpp): an optional '+', then what std::from_chars accepts, which for F includes
// nan and inf in any case. A float32 beyond its range becomes ±inf (as a binary file would hold
// it); an integer outside its TYPE/SIZE is an error rather than silently wrapped.
double parseAsciiValue(const TextReader& reader, std::string_view token, const PcdField& f, std::size_t value) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  const auto where = [&] {  // only built for an error
    return " for value " + std::to_string(value + 1) + " (field '" + f.name + "'), got '" + std::string(token) + "'";
  };
  if (f.type == 'F') {
    if (f.size == 4) {
      float v = 0.0f;
      const auto r = std::from_chars(begin, end, v);
      if (r.ec == std::errc() && r.ptr == end) return v;
    }
    double d = 0.0;
    const auto r = std::from_chars(begin, end, d);
    if (t.empty() || r.ec != std::errc() || r.ptr != end) reader.fail("expected a number" + where());
    return f.size == 4 ? narrowToFloat(d) : d;
  }
  std::int64_t s = 0;
  const auto rs = std::from_chars(begin, end, s);
  if (!t.empty() && rs.ec == std::errc() && rs.ptr == end) {
    if (fitsInteger(s, f)) return static_cast<double>(s);
  } else {
    std::uint64_t u = 0;
    const auto ru = std::from_chars(begin, end, u);
    if (t.empty() || ru.ec != std::errc() || ru.ptr != end) reader.fail("expected an integer" + where());
    if (f.type == 'U' && f.size == 8) return static_cast<double>(u);
  }
  reader.fail(std::string("value out of range of TYPE ") + f.type + " SIZE " + std::to_string(f.size) + where());
}

// Lines of the header: HeaderScanner's lines end at '\n', the last one at data_offset.
std::size_t headerLines(const std::filesystem::path& file, std::uint64_t data_offset) {
  std::string head(static_cast<std::size_t>(data_offset), '\0');
  std::ifstream in(file, std::ios::binary);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (!in) fail(file, "cannot read the header");
  std::size_t lines = static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n'));
  if (!head.empty() && head.back() != '\n') ++lines;  // a DATA line that ends the file
  return lines;
}

// The data lines as checkAsciiBody (pcd_header.cpp) reads them: blank lines skipped, tokens
// split at spaces and tabs, line numbers counted from the top of the file.
geometry::PointCloud decodeAscii(const std::filesystem::path& file, const PcdHeader& header,
                                 const Columns& columns, std::uint64_t file_size) {
  // Each point takes at least one byte: POINTS beyond that is a lie (the validator counted the
  // lines; this keeps the allocation bounded should the file have changed since).
  if (header.points > file_size - header.data_offset) {
    failAtByte(file, header.data_offset,
               "ASCII data for POINTS " + std::to_string(header.points) + " cannot fit in the " +
                   std::to_string(file_size - header.data_offset) + " bytes after the header");
  }
  const std::size_t n = static_cast<std::size_t>(header.points);
  const std::size_t values = header.valuesPerPoint();
  geometry::PointCloud cloud = cloudWithFields(n, columns.intensity.has_value(), columns.time.has_value());
  TextReader reader(file);
  std::string line;
  for (std::size_t i = headerLines(file, header.data_offset); i > 0; --i) reader.next(line);
  auto value = [&](const std::vector<std::string_view>& tokens, const Column& c) {
    return parseAsciiValue(reader, tokens[c.value_index], *c.field, c.value_index);
  };
  std::size_t rows = 0;
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    if (rows == n) reader.fail("more data lines than POINTS " + std::to_string(n));
    const auto tokens = splitTokens(line, " \t");
    if (tokens.size() != values) {
      reader.fail("expected " + std::to_string(values) + " values per point (FIELDS), found " +
                  std::to_string(tokens.size()));
    }
    cloud.points[rows] = Eigen::Vector3d(value(tokens, columns.x), value(tokens, columns.y), value(tokens, columns.z));
    if (columns.intensity) cloud.intensity[rows] = narrowToFloat(value(tokens, *columns.intensity));
    if (columns.time) cloud.time[rows] = value(tokens, *columns.time);
    ++rows;
  }
  if (rows != n) {
    fail(file, "ASCII data ends after " + std::to_string(rows) + " of POINTS " + std::to_string(n) +
                   " points (file truncated?)");
  }
  return cloud;
}

// ---- binary --------------------------------------------------------------------------------

geometry::PointCloud decodeBinary(const std::filesystem::path& file, const PcdHeader& header,
                                  const Columns& columns, std::uint64_t file_size) {
  const std::uint64_t available = file_size - header.data_offset;
  const std::uint64_t point_size = header.pointSize();
  if (header.points > available / point_size) {
    failAtByte(file, header.data_offset,
               "binary data for POINTS " + std::to_string(header.points) + " × " + std::to_string(point_size) +
                   " bytes does not fit in the " + std::to_string(available) +
                   " bytes after the header (file truncated?)");
  }
  const std::size_t n = static_cast<std::size_t>(header.points);
  geometry::PointCloud cloud = cloudWithFields(n, columns.intensity.has_value(), columns.time.has_value());
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  in.seekg(static_cast<std::streamoff>(header.data_offset));
  const std::size_t step = static_cast<std::size_t>(point_size);
  const std::size_t chunk_points = static_cast<std::size_t>(std::max<std::uint64_t>(1, kBinaryChunkBytes / point_size));
  std::vector<unsigned char> chunk;
  for (std::size_t first = 0; first < n;) {
    const std::size_t count = std::min(chunk_points, n - first);
    chunk.resize(count * step);
    in.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
    if (static_cast<std::size_t>(in.gcount()) != chunk.size()) {
      failAtByte(file, header.data_offset + first * point_size,
                 "cannot read binary points " + std::to_string(first) + ".." + std::to_string(first + count - 1) +
                     " (file truncated?)");
    }
    fillPoints(cloud, columns, first, count,
               [&](const Column& c, std::size_t i) { return chunk.data() + i * step + c.byte_offset; });
    first += count;
  }
  return cloud;
}

// ---- binary_compressed ---------------------------------------------------------------------

geometry::PointCloud decodeCompressed(const std::filesystem::path& file, const PcdHeader& header,
                                      const Columns& columns, std::uint64_t file_size) {
  // The size words again, as checkCompressedBody checked them: nothing below is allocated
  // from a size that was not bounded by the file.
  const std::uint64_t at = header.data_offset;
  const std::uint64_t available = file_size - at;
  if (available < 8) failAtByte(file, at, "binary_compressed data lacks its two size words");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  in.seekg(static_cast<std::streamoff>(at));
  unsigned char words[8];
  in.read(reinterpret_cast<char*>(words), 8);
  if (!in) failAtByte(file, at, "cannot read the binary_compressed size words");
  const std::uint64_t compressed = loadLittleEndian<std::uint32_t>(words);
  const std::uint64_t uncompressed = loadLittleEndian<std::uint32_t>(words + 4);
  if (compressed > available - 8) {
    failAtByte(file, at,
               "compressed size " + std::to_string(compressed) + " is larger than the " +
                   std::to_string(available - 8) + " bytes left (file truncated?)");
  }
  const std::uint64_t point_size = header.pointSize();
  if (header.points > std::numeric_limits<std::uint32_t>::max() / point_size ||
      uncompressed != header.points * point_size) {
    failAtByte(file, at + 4,
               "uncompressed size " + std::to_string(uncompressed) + " does not match POINTS " +
                   std::to_string(header.points) + " × " + std::to_string(point_size) + " bytes");
  }
  if (uncompressed > compressed * kLzfMaxExpansion) {
    failAtByte(file, at,
               "uncompressed size " + std::to_string(uncompressed) + " cannot come from " +
                   std::to_string(compressed) + " compressed bytes (corrupt header)");
  }
  std::vector<unsigned char> stream(static_cast<std::size_t>(compressed));
  in.read(reinterpret_cast<char*>(stream.data()), static_cast<std::streamsize>(stream.size()));
  if (static_cast<std::size_t>(in.gcount()) != stream.size()) {
    failAtByte(file, at + 8, "cannot read the " + std::to_string(compressed) + " compressed bytes (file truncated?)");
  }
  const std::vector<unsigned char> data =
      lzfDecompress(file, at + 8, stream.data(), stream.size(), static_cast<std::size_t>(uncompressed));
  const std::size_t n = static_cast<std::size_t>(header.points);
  geometry::PointCloud cloud = cloudWithFields(n, columns.intensity.has_value(), columns.time.has_value());
  // Field f's block starts after n × (Σ size × count of the fields before it) bytes.
  fillPoints(cloud, columns, 0, n, [&](const Column& c, std::size_t i) {
    const std::size_t width = static_cast<std::size_t>(c.field->size) * static_cast<std::size_t>(c.field->count);
    return data.data() + n * c.byte_offset + i * width;
  });
  return cloud;
}

}  // namespace

std::vector<unsigned char> lzfDecompress(const std::filesystem::path& file, std::uint64_t in_offset,
                                         const unsigned char* in, std::size_t in_size, std::size_t out_size) {
  std::vector<unsigned char> out(out_size);
  auto corrupt = [&](std::size_t position, const std::string& problem) {
    failAtByte(file, in_offset + position, "corrupt LZF data: " + problem);
  };
  const auto more_than_declared = [&] {
    return "it decompresses to more than the declared " + std::to_string(out_size) + " bytes";
  };
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t start = ip;
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const std::size_t run = ctrl + 1;
      if (run > in_size - ip) {
        corrupt(start, "a literal run of " + std::to_string(run) + " bytes goes past the end of the compressed data (" +
                           std::to_string(in_size - ip) + " bytes left)");
      }
      if (run > out_size - op) corrupt(start, more_than_declared());
      std::memcpy(out.data() + op, in + ip, run);
      ip += run;
      op += run;
      continue;
    }
    // A back-reference: length (ctrl >> 5) + 2, where 7 means "plus the next byte"; distance
    // ((ctrl & 31) << 8 | next byte) + 1 back from the end of the output so far.
    std::size_t length = (ctrl >> 5) + 2;
    if (ctrl >> 5 == 7) {
      if (ip >= in_size) corrupt(start, "a back-reference is cut off at the end of the compressed data");
      length += in[ip++];
    }
    if (ip >= in_size) corrupt(start, "a back-reference is cut off at the end of the compressed data");
    const std::size_t distance = ((std::size_t(ctrl & 31) << 8) | in[ip++]) + 1;
    if (distance > op) {
      corrupt(start, "a back-reference to " + std::to_string(distance) + " bytes back, before the start of the output (" +
                         std::to_string(op) + " bytes so far)");
    }
    if (length > out_size - op) corrupt(start, more_than_declared());
    unsigned char* dst = out.data() + op;
    const unsigned char* src = dst - distance;
    if (distance >= length) {
      std::memcpy(dst, src, length);
    } else {
      for (std::size_t k = 0; k < length; ++k) dst[k] = src[k];  // overlapping: repeats the pattern
    }
    op += length;
  }
  if (op != out_size) {
    failAtByte(file, in_offset + in_size,
               "corrupt LZF data: it decompresses to only " + std::to_string(op) + " of the declared " +
                   std::to_string(out_size) + " bytes");
  }
  return out;
}

geometry::PointCloud decodePcdBody(const std::filesystem::path& file, const PcdHeader& header) {
  if (header.pointSize() == 0) fail(file, "PCD header has no FIELDS line");
  const Columns columns = selectColumns(file, header);
  const std::uint64_t file_size = fileSizeOrFail(file);
  if (header.data_offset > file_size) failAtByte(file, header.data_offset, "the header ends past the end of the file");
  switch (header.data) {
    case PcdData::Ascii: return decodeAscii(file, header, columns, file_size);
    case PcdData::Binary: return decodeBinary(file, header, columns, file_size);
    case PcdData::BinaryCompressed: return decodeCompressed(file, header, columns, file_size);
  }
  fail(file, "unknown PCD data encoding");
}

DecodedCloud readPcdFile(const std::filesystem::path& file) {
  const PcdHeader header = validatePcdFile(file);
  return {decodePcdBody(file, header), header.encodingName(), header.fieldNames()};
}

}  // namespace mapstation::io::detail
