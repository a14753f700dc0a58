#pragma once
// Our own check of a PLY file before PCL reads it: the header grammar, and that the data after
// `end_header` can hold every element it announces (an absurd `element vertex` count would
// otherwise make PCL allocate or read far past the file).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mapstation::io::detail {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  std::string name;
  int size = 4;              // bytes of one value (binary)
  bool is_float = true;      // float/double vs integer types
  bool is_list = false;      // `property list <count type> <value type> name`
  int list_count_size = 0;   // bytes of the list's count (binary)
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  // Fewest bytes one item can take in binary (an empty list still stores its count).
  std::uint64_t minBinarySize() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::string version;  // "1.0"
  std::vector<PlyElement> elements;
  std::uint64_t data_offset = 0;  // first byte after `end_header`
  std::size_t header_lines = 0;

  const PlyElement* vertex() const;  // the `vertex` element, or null
  std::string encodingName() const;   // "PLY binary_little_endian 1.0"
  std::vector<std::string> vertexPropertyNames() const;
};

// Parses and checks the header and the size of the data (binary: every element's minimum size
// fits; ASCII: one line per item with exactly its tokens, all numbers). Requires a `vertex`
// element with scalar x, y, z. Fails with IoError naming the line or byte otherwise.
PlyHeader validatePlyFile(const std::filesystem::path& file);

}  // namespace mapstation::io::detail
