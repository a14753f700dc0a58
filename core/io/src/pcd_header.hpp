#pragma once
// Our own check of a PCD file before its body is decoded (pcd_body.hpp). Every size the decoder
// allocates comes from this header, so a header that lies about the data must be caught here,
// with an error naming the line or byte.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mapstation::io::detail {

struct PcdField {
  std::string name;
  int size = 4;     // bytes of one value: 1, 2, 4 or 8
  char type = 'F';  // I (signed), U (unsigned) or F (float)
  int count = 1;    // values per point
};

enum class PcdData { Ascii, Binary, BinaryCompressed };

struct PcdHeader {
  std::string version;  // as written, e.g. "0.7" or ".5"
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  PcdData data = PcdData::Ascii;
  std::uint64_t data_offset = 0;  // first byte after the DATA line

  std::uint64_t pointSize() const;   // Σ size × count
  std::size_t valuesPerPoint() const;  // Σ count (tokens per ASCII line)
  std::string encodingName() const;  // "PCD 0.7 binary"
  std::vector<std::string> fieldNames() const;
};

// Parses the header and checks it against the file: keywords, FIELDS/SIZE/TYPE/COUNT agreement,
// WIDTH × HEIGHT = POINTS, the DATA keyword, and that the data can hold POINTS points (binary:
// exact bytes; binary_compressed: the two size words; ascii: every line has one token per value
// and there are exactly POINTS lines). Fails with IoError otherwise.
PcdHeader validatePcdFile(const std::filesystem::path& file);

}  // namespace mapstation::io::detail
