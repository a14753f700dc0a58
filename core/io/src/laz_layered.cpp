// Placeholder until the LAS 1.4 layered items (point14/rgb14/nir14/byte14 v3) are merged: the
// container calls these for point formats 6-8.
#include "laz_chunk_codec.hpp"

namespace mapstation::io::detail::laz {

void decodeChunkLayered(const std::vector<Item>&, const std::uint8_t*, std::size_t, std::size_t, std::uint8_t*) {
  throw ChunkError(0, "LAS 1.4 layered LAZ (point formats 6-8) is not built yet");
}

std::string encodeChunkLayered(const std::vector<Item>&, const std::uint8_t*, std::size_t) {
  throw ChunkError(0, "LAS 1.4 layered LAZ (point formats 6-8) is not built yet");
}

}  // namespace mapstation::io::detail::laz
