// Pointwise LAZ chunks (point formats 0-3, LASzip compressor 2): the chunk's first record is
// stored raw, then one arithmetic stream codes every item of every following record in order.
#include <algorithm>
#include <cstring>
#include <memory>

#include "laz_items_v2.hpp"
#include "laz_pointwise.hpp"

namespace mapstation::io::detail::laz {
namespace {

std::string itemName(ItemType type) {
  switch (type) {
    case ItemType::Byte: return "byte";
    case ItemType::Point10: return "point10";
    case ItemType::GpsTime11: return "gpstime11";
    case ItemType::Rgb12: return "rgb12";
    case ItemType::Point14: return "point14";
    case ItemType::Rgb14: return "rgb14";
    case ItemType::RgbNir14: return "rgbnir14";
    case ItemType::Byte14: return "byte14";
  }
  return "item " + std::to_string(static_cast<unsigned>(type));
}

// The coders of one chunk, with each item's offset in the record. Made fresh per chunk: every
// chunk starts with fresh models, which is what lets chunks decode independently.
struct ChunkCoders {
  std::vector<std::unique_ptr<ItemCoder>> coders;
  std::vector<std::size_t> offsets;
  std::size_t record_length = 0;

  explicit ChunkCoders(const std::vector<Item>& items) {
    for (const Item& item : items) {
      const std::size_t expected = item.type == ItemType::Point10   ? 20
                                   : item.type == ItemType::GpsTime11 ? 8
                                   : item.type == ItemType::Rgb12     ? 6
                                                                      : 0;
      if (item.version != 2 && !(item.version == 1 && item.type == ItemType::Byte)) {
        // Version 1 items (LASzip 1.x) are rare; only the extra-bytes coder is the same.
        throw ChunkError(0, "LAZ item " + itemName(item.type) + " version " + std::to_string(item.version) +
                                " is not supported (version 2 is read for point formats 0-3)");
      }
      switch (item.type) {
        case ItemType::Point10: coders.push_back(std::make_unique<Point10Coder>()); break;
        case ItemType::GpsTime11: coders.push_back(std::make_unique<GpsTime11Coder>()); break;
        case ItemType::Rgb12: coders.push_back(std::make_unique<Rgb12Coder>()); break;
        case ItemType::Byte:
          if (item.size == 0) throw ChunkError(0, "LAZ byte item of size 0");
          coders.push_back(std::make_unique<ByteCoder>(item.size));
          break;
        default:
          throw ChunkError(0, "LAZ item " + itemName(item.type) + " cannot be in a pointwise chunk");
      }
      if (expected != 0 && item.size != expected) {
        throw ChunkError(0, "LAZ item " + itemName(item.type) + " has size " + std::to_string(item.size) +
                                ", expected " + std::to_string(expected));
      }
      offsets.push_back(record_length);
      record_length += item.size;
    }
    if (coders.empty()) throw ChunkError(0, "LAZ chunk has no items");
  }
};

}  // namespace

namespace {

// Decodes a chunk; `place(p)` gives where record p goes (and may grow the storage: the coders
// keep their own copies of the previous record, never pointers into it). Returns the bytes used.
template <typename Place>
std::size_t decodeChunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size, std::size_t point_count,
                        Place&& place) {
  if (point_count == 0) return 0;
  ChunkCoders chunk(items);
  const std::size_t record = chunk.record_length;
  if (size < record) throw ChunkError(0, "compressed data ends early (inside the first, raw record)");
  std::uint8_t* first = place(0);
  std::memcpy(first, data, record);
  for (std::size_t i = 0; i < chunk.coders.size(); ++i) chunk.coders[i]->init(first + chunk.offsets[i]);
  if (point_count == 1) return record + std::min<std::size_t>(4, size - record);  // the stream of a 1-point chunk is empty
  ArithmeticDecoder dec(data + record, size - record);
  for (std::size_t p = 1; p < point_count; ++p) {
    std::uint8_t* r = place(p);
    for (std::size_t i = 0; i < chunk.coders.size(); ++i) chunk.coders[i]->decode(dec, r + chunk.offsets[i]);
    // The decoder reads zeros past the end, so one check per point is enough to stop in time.
    if (dec.overran()) throw ChunkError(p, "compressed data ends early");
  }
  return record + dec.bytesConsumed();
}

std::size_t recordLength(const std::vector<Item>& items) {
  std::size_t length = 0;
  for (const Item& item : items) length += item.size;
  return length;
}

}  // namespace

std::size_t decodeChunkPointwiseMeasured(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                                         std::size_t point_count, std::vector<std::uint8_t>& out) {
  const std::size_t record = recordLength(items);
  // A reused `out` keeps its size, so the records already room for are not zero-filled (and
  // faulted in) again; it is cut to the chunk's records at the end.
  std::size_t capacity = record == 0 ? 0 : std::min(point_count, out.size() / record);
  const std::size_t used = decodeChunk(items, data, size, point_count, [&](std::size_t p) {
    if (p >= capacity) {
      // First about 4 MB (a whole chunk of the usual 50,000 points), then doubling.
      capacity = std::min(point_count, std::max<std::size_t>(2 * capacity, (std::size_t(1) << 22) / std::max<std::size_t>(record, 1) + 1));
      out.resize(capacity * record);
    }
    return out.data() + p * record;
  });
  out.resize(point_count * record);
  return used;
}

std::string encodeChunkPointwise(const std::vector<Item>& items, const std::uint8_t* records, std::size_t point_count) {
  if (point_count == 0) return {};
  ChunkCoders chunk(items);
  const std::size_t record = chunk.record_length;
  std::string out(reinterpret_cast<const char*>(records), record);
  for (std::size_t i = 0; i < chunk.coders.size(); ++i) chunk.coders[i]->init(records + chunk.offsets[i]);
  ArithmeticEncoder enc;
  for (std::size_t p = 1; p < point_count; ++p) {
    const std::uint8_t* r = records + p * record;
    for (std::size_t i = 0; i < chunk.coders.size(); ++i) chunk.coders[i]->encode(enc, r + chunk.offsets[i]);
  }
  out += enc.finish();
  return out;
}

}  // namespace mapstation::io::detail::laz
