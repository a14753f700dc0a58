#pragma once
// Pointwise chunks, measured: how many bytes the chunk's stream took. A stream written by LASzip
// or by us ends exactly where the decoder's look-ahead does, so this finds the next chunk when
// the chunk table is lost, and a different count than the table's means corrupt data.
#include "laz_chunk_codec.hpp"

namespace mapstation::io::detail::laz {

// `out` grows as points decode (to point_count × record length at most), so a chunk that claims
// many more points than its bytes hold fails before it allocates for them all.
std::size_t decodeChunkPointwiseMeasured(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                                         std::size_t point_count, std::vector<std::uint8_t>& out);

}  // namespace mapstation::io::detail::laz
