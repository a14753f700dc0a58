#pragma once
// Decompressing one ROS 1 bag chunk: "none", "bz2" (libbz2) or "lz4" (roslz4 writes the LZ4
// frame format: liblz4's LZ4F API).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mapstation::recording::detail::ros1 {

// A chunk larger than this is refused (rosbag's chunks are 768 KB; one very large message gets a
// chunk of its own): the limit keeps a damaged size field from claiming the memory.
constexpr std::size_t kMaxChunkBytes = 256u << 20;

// Decompresses the chunk data into the front of `out` (reused from chunk to chunk: it only grows,
// so a long bag does not allocate and clear a buffer per chunk) and returns `uncompressed_size`;
// throws RecordError (unknown compression, corrupt stream, or a size other than the chunk
// header's). "none" is the caller's: its data is used as it is.
std::size_t decompressChunk(const std::string& compression, const std::uint8_t* data, std::size_t size,
                            std::size_t uncompressed_size, std::vector<std::uint8_t>& out);

}  // namespace mapstation::recording::detail::ros1
