#pragma once
// One LAZ chunk of point records, compressed and decompressed. The container (laz_open.cpp,
// laz_read.cpp, laz_write.cpp: the LASzip VLR, the chunk table, the header) cuts the point data
// into chunks; these functions code one.
// Records are the raw LAS point records (`record_length` bytes each, laid out as the items say),
// so a round trip is exact to the byte.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mapstation::io::detail::laz {

// LASzip item types (the VLR lists them in record order).
enum class ItemType : std::uint16_t {
  Byte = 0, Point10 = 6, GpsTime11 = 7, Rgb12 = 8, Point14 = 10, Rgb14 = 11, RgbNir14 = 12, Byte14 = 14,
};

struct Item {
  ItemType type = ItemType::Point10;
  std::uint16_t size = 0;     // bytes of the record this item covers
  std::uint16_t version = 2;  // 2 for formats 0-3, 3 for formats 6-8
};

// A chunk that cannot be decoded: `point` is the index (within the chunk) of the point whose
// bytes ran out or made no sense; the container adds the file, the chunk and its byte offset.
struct ChunkError : std::runtime_error {
  ChunkError(std::size_t point_in_chunk, const std::string& what)
      : std::runtime_error(what), point(point_in_chunk) {}
  std::size_t point;
};

// Formats 0-3: the first record raw, then every item of every point in one arithmetic stream
// (decoded by decodeChunkPointwiseMeasured, laz_pointwise.hpp).
std::string encodeChunkPointwise(const std::vector<Item>& items, const std::uint8_t* records, std::size_t point_count);

// Formats 6-8 (laz_layered.cpp): the first record raw, the point count, the byte size of every
// layer, then the layers (each its own arithmetic stream). `point_count` is what the chunk table
// says (checked against the count stored in the chunk).
void decodeChunkLayered(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::size_t point_count, std::uint8_t* out);
// The same into `out`, grown with the points decoded and cut to point_count × record_length.
void decodeChunkLayered(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::size_t point_count, std::vector<std::uint8_t>& out);
std::string encodeChunkLayered(const std::vector<Item>& items, const std::uint8_t* records, std::size_t point_count);

}  // namespace mapstation::io::detail::laz
