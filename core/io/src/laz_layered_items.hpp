#pragma once
// The LAS 1.4 "layered" LAZ items (compressor version 3): point14 (formats 6-8), rgb14 (7),
// rgbnir14 (8) and byte14 (extra bytes). Every item keeps up to four contexts, one per scanner
// channel (the point14 item decides the channel of each point and tells the others), and
// codes each of its attributes into a layer of its own: an independent arithmetic stream, so a
// chunk can leave out the layers whose values never change. Written from the published LAZ
// description (LASzip's v3 items), in our own structure; laz_layered.cpp frames the chunk.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "laz_arithmetic.hpp"

namespace mapstation::io::detail::laz {

// One layer of a chunk being decoded: its bytes (none when the chunk says "unchanged").
struct LayerBytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// The shape every layered item has. A coder is used for one chunk, either to decode or to
// encode. `channel` is the context: point14 sets it to the point's scanner channel; the other
// items are given what laz_layered.cpp's itemContext() says (as LASzip does: the channel on a
// point where it changed, else 0) and switch their context to it.
class LayeredItemCoder {
 public:
  virtual ~LayeredItemCoder() = default;
  virtual std::size_t layerCount() const = 0;
  virtual const char* layerName(std::size_t layer) const = 0;

  // Decoding: `layers` holds layerCount() entries; `first` is the chunk's raw first record part.
  virtual void beginDecode(const std::uint8_t* first, const LayerBytes* layers, unsigned& channel) = 0;
  virtual void decode(std::uint8_t* out, unsigned& channel) = 0;
  // The first layer whose stream ran past its bytes, or -1.
  virtual int overranLayer() const = 0;

  // Encoding.
  virtual void beginEncode(const std::uint8_t* first, unsigned& channel) = 0;
  virtual void encode(const std::uint8_t* record, unsigned& channel) = 0;
  // The bytes of every layer, empty for a layer whose values never changed in the chunk.
  virtual std::vector<std::string> finishEncode() = 0;
};

std::unique_ptr<LayeredItemCoder> makePoint14Coder();
std::unique_ptr<LayeredItemCoder> makeRgb14Coder(bool with_nir);
std::unique_ptr<LayeredItemCoder> makeByte14Coder(std::size_t count);

// Small helpers shared by the items.
inline std::uint8_t foldByte(int value) { return static_cast<std::uint8_t>(value & 0xFF); }
inline int clampByte(int value) { return value <= 0 ? 0 : (value >= 255 ? 255 : value); }

// A symbol model made on first use (LASzip creates some context models lazily; a fresh one is
// the same as one reset at the chunk start, so making it on demand changes nothing in the stream).
inline SymbolModel& lazyModel(std::unique_ptr<SymbolModel>& slot, std::uint32_t symbols) {
  if (!slot) slot = std::make_unique<SymbolModel>(symbols);
  return *slot;
}

}  // namespace mapstation::io::detail::laz
