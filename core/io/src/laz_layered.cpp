// A LAS 1.4 layered LAZ chunk (point formats 6-8): the first record raw, the number of points
// (uint32), the byte size of every layer of every item (uint32 each, in item order), then the
// layers' bytes in the same order. Each layer is its own arithmetic stream; a size of 0 means the
// values of that layer never change in the chunk. The items themselves are in laz_point14.cpp,
// laz_rgb14.cpp and laz_byte14.cpp.
#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "laz_chunk_codec.hpp"
#include "laz_layered_items.hpp"
#include "little_endian.hpp"

namespace mapstation::io::detail::laz {
namespace {

struct ItemCoder {
  std::unique_ptr<LayeredItemCoder> coder;
  std::size_t offset = 0;  // of the item's bytes in the record
  const char* name = "";
};

// The coders of a layered record: point14 first, then rgb14 or rgbnir14, then byte14.
std::vector<ItemCoder> makeCoders(const std::vector<Item>& items, std::size_t* record_length) {
  if (items.empty() || items[0].type != ItemType::Point14) {
    throw ChunkError(0, "a layered LAZ record must start with the point14 item");
  }
  std::vector<ItemCoder> coders;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& item = items[i];
    if (item.version != 3) {
      throw ChunkError(0, "LAZ item " + std::to_string(int(item.type)) + " version " + std::to_string(item.version) +
                              " is not supported (layered items are version 3)");
    }
    ItemCoder c;
    c.offset = offset;
    bool size_ok = true;
    switch (item.type) {
      case ItemType::Point14:
        size_ok = i == 0 && item.size == 30;
        c.coder = makePoint14Coder();
        c.name = "point14";
        break;
      case ItemType::Rgb14:
        size_ok = item.size == 6;
        c.coder = makeRgb14Coder(false);
        c.name = "rgb14";
        break;
      case ItemType::RgbNir14:
        size_ok = item.size == 8;
        c.coder = makeRgb14Coder(true);
        c.name = "rgbnir14";
        break;
      case ItemType::Byte14:
        size_ok = item.size > 0;
        c.coder = makeByte14Coder(item.size);
        c.name = "byte14";
        break;
      default:
        throw ChunkError(0, "LAZ item " + std::to_string(int(item.type)) + " cannot be in a layered chunk");
    }
    if (!size_ok) {
      throw ChunkError(0, std::string("LAZ item ") + c.name + " has an invalid size or position (" +
                              std::to_string(item.size) + " bytes)");
    }
    offset += item.size;
    coders.push_back(std::move(c));
  }
  *record_length = offset;
  return coders;
}

// The context the items after point14 get for a point: the scanner channel on a point whose
// channel changed, and 0 on every other point. That is what LASzip does (its per-point context
// variable starts at 0 and only point14's channel switch sets it), so every LAZ writer and
// reader does it, and the rgb/nir/byte items switch their context to 0 on such points.
unsigned itemContext(unsigned channel_before, unsigned channel_now) {
  return channel_now != channel_before ? channel_now : 0u;
}

std::size_t recordLength(const std::vector<Item>& items) {
  std::size_t n = 0;
  for (const Item& i : items) n += i.size;
  return n;
}

// Decodes a chunk; `recordAt(p)` gives where record p goes (called for p = 0, 1, ... in order,
// only once the chunk's stored count and layer sizes have been checked against its bytes).
template <typename RecordAt>
void decodeLayered(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size, std::size_t point_count,
                   RecordAt&& recordAt) {
  std::size_t record = 0;
  std::vector<ItemCoder> coders = makeCoders(items, &record);
  if (point_count == 0) return;
  if (size < record) {
    throw ChunkError(0, "the chunk has " + std::to_string(size) + " bytes, fewer than one " + std::to_string(record) +
                            "-byte record");
  }
  if (point_count == 1 && size == record) {
    std::memcpy(recordAt(0), data, record);
    return;
  }
  std::size_t pos = record;
  // (A lone point needs nothing more; writers still add the count and the (empty) layers.)
  const std::size_t first_coded = point_count > 1 ? 1 : 0;
  if (size - pos < 4) throw ChunkError(first_coded, "the chunk ends before its point count");
  const std::uint32_t count = loadLittleEndian<std::uint32_t>(data + pos);
  pos += 4;
  if (count != point_count) {
    throw ChunkError(first_coded, "the chunk says it holds " + std::to_string(count) + " points, the chunk table " +
                                      std::to_string(point_count));
  }

  std::size_t layer_total = 0;
  for (const ItemCoder& c : coders) layer_total += c.coder->layerCount();
  if ((size - pos) / 4 < layer_total) {
    throw ChunkError(first_coded, "the chunk ends inside its table of " + std::to_string(layer_total) + " layer sizes");
  }
  std::vector<LayerBytes> layers(layer_total);
  std::uint64_t layer_bytes = 0;
  for (LayerBytes& l : layers) {
    l.size = loadLittleEndian<std::uint32_t>(data + pos);
    pos += 4;
    layer_bytes += l.size;
  }
  if (layer_bytes > size - pos) {
    throw ChunkError(first_coded, "the layers claim " + std::to_string(layer_bytes) + " bytes but the chunk has " +
                                      std::to_string(size - pos) + " left");
  }
  for (LayerBytes& l : layers) {
    l.data = data + pos;
    pos += l.size;
  }

  std::uint8_t* first = recordAt(0);
  std::memcpy(first, data, record);
  if (point_count == 1) return;

  unsigned channel = 0;
  std::size_t first_layer = 0;
  try {
    for (ItemCoder& c : coders) {
      c.coder->beginDecode(data + c.offset, layers.data() + first_layer, channel);
      first_layer += c.coder->layerCount();
    }
  } catch (const ChunkError& e) {
    throw ChunkError(first_coded, e.what());
  }
  for (std::size_t i = 1; i < point_count; ++i) {
    std::uint8_t* rec = recordAt(i);
    try {
      const unsigned before = channel;
      coders[0].coder->decode(rec, channel);
      unsigned context = itemContext(before, channel);
      for (std::size_t k = 1; k < coders.size(); ++k) coders[k].coder->decode(rec + coders[k].offset, context);
    } catch (const ChunkError& e) {
      throw ChunkError(i, e.what());
    }
    for (const ItemCoder& c : coders) {
      const int layer = c.coder->overranLayer();
      if (layer >= 0) {
        throw ChunkError(i, std::string("the ") + c.name + " " + c.coder->layerName(std::size_t(layer)) +
                                " layer ran out of bytes at point " + std::to_string(i) + " of the chunk");
      }
    }
  }
}

}  // namespace

void decodeChunkLayered(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::size_t point_count, std::uint8_t* out) {
  const std::size_t record = recordLength(items);
  decodeLayered(items, data, size, point_count, [&](std::size_t p) { return out + p * record; });
}

void decodeChunkLayered(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::size_t point_count, std::vector<std::uint8_t>& out) {
  const std::size_t record = recordLength(items);
  // As decodeChunkPointwiseMeasured: a reused `out` keeps its size; otherwise it grows with the
  // points decoded (about 4 MB first, then doubling), so a chunk table's claim allocates nothing.
  std::size_t capacity = record == 0 ? 0 : std::min(point_count, out.size() / record);
  decodeLayered(items, data, size, point_count, [&](std::size_t p) {
    if (p >= capacity) {
      capacity = std::min(point_count, std::max<std::size_t>(2 * capacity, (std::size_t(1) << 22) / std::max<std::size_t>(record, 1) + 1));
      out.resize(capacity * record);
    }
    return out.data() + p * record;
  });
  out.resize(point_count * record);
}

std::string encodeChunkLayered(const std::vector<Item>& items, const std::uint8_t* records, std::size_t point_count) {
  std::size_t record = 0;
  std::vector<ItemCoder> coders = makeCoders(items, &record);
  if (point_count == 0) return {};
  if (point_count > 0xFFFFFFFFu) throw std::length_error("a LAZ chunk holds at most 2^32 - 1 points");

  unsigned channel = 0;
  for (ItemCoder& c : coders) c.coder->beginEncode(records + c.offset, channel);
  for (std::size_t i = 1; i < point_count; ++i) {
    const std::uint8_t* rec = records + i * record;
    const unsigned before = channel;
    coders[0].coder->encode(rec, channel);
    unsigned context = itemContext(before, channel);
    for (std::size_t k = 1; k < coders.size(); ++k) coders[k].coder->encode(rec + coders[k].offset, context);
  }

  std::vector<std::string> layers;
  for (ItemCoder& c : coders) {
    for (std::string& l : c.coder->finishEncode()) layers.push_back(std::move(l));
  }
  std::string out(reinterpret_cast<const char*>(records), record);
  auto put32 = [&out](std::size_t v) {
    if (v > 0xFFFFFFFFu) throw std::length_error("a LAZ layer holds at most 4 GiB");
    unsigned char b[4];
    storeLittleEndian<std::uint32_t>(b, static_cast<std::uint32_t>(v));
    out.append(reinterpret_cast<const char*>(b), 4);
  };
  put32(point_count);
  for (const std::string& l : layers) put32(l.size());
  for (const std::string& l : layers) out += l;
  return out;
}

}  // namespace mapstation::io::detail::laz
