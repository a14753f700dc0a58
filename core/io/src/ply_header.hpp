#pragma once
// Our own reading of a PLY header, and the checks of the data after `end_header` that the
// decoder (ply_body.cpp) relies on: binary data can hold every element's fixed part (an absurd
// `element vertex` count is refused before anything is allocated from it), ASCII data has one line
// per item with exactly its values, each a number its property's type can hold.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mapstation::io::detail {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

// A scalar type of PLY: char/int8 ... double/float64.
struct PlyType {
  const char* name = "float";
  int size = 4;           // bytes of one value (binary)
  bool is_float = true;   // float/double vs integer types
  bool is_signed = true;  // integers: char/short/int vs uchar/ushort/uint
};

struct PlyProperty {
  std::string name;
  PlyType type;             // a list's value type
  bool is_list = false;     // `property list <count type> <value type> name`
  PlyType list_count_type;  // a list's count type (an integer type)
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

// Parses and checks the header alone. Requires a `vertex` element with scalar x, y, z. Fails
// with IoError naming the file and the line otherwise.
PlyHeader readPlyHeader(const std::filesystem::path& file);

// Binary data: fails unless the bytes after the header can hold every element's fixed part
// (counts and scalars; list values may add more), element after element.
void checkPlyBinaryFits(const std::filesystem::path& file, const PlyHeader& header);

// One item (line) of ASCII data as `walkPlyAsciiData` parsed it.
struct PlyAsciiItem {
  std::size_t element = 0;         // index into PlyHeader::elements
  std::uint64_t item = 0;          // within the element
  const std::vector<double>* values = nullptr;  // one per property; a list's entry is its length
};
using PlyAsciiVisitor = std::function<void(const PlyAsciiItem&)>;

// Reads the ASCII data line by line: one line per item, exactly its values, every value a number
// its type holds (integers whole and in range; nan/inf accepted for float types, as they are
// dropped and counted later; float32 values rounded to float as a binary file would hold them).
// Calls `visit` (when set) per item. Fails with IoError naming the line otherwise.
void walkPlyAsciiData(const std::filesystem::path& file, const PlyHeader& header, const PlyAsciiVisitor& visit);

}  // namespace mapstation::io::detail
