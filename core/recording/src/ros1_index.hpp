#pragma once
// The index section of a ROS 1 bag: chunk info records (where each chunk is, its time span and
// messages per connection), and the index data records after each chunk (each message's time).
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "ros1_file.hpp"

namespace mapstation::recording::detail::ros1 {

struct ChunkInfo {
  std::uint64_t position = 0;
  std::int64_t start_ns = 0, end_ns = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> counts;  // connection, messages
};

// A chunk info record (op 0x06) from its header fields and data; throws RecordError.
ChunkInfo parseChunkInfo(const Fields& fields, const std::vector<std::uint8_t>& data);

// The chunk infos give a connection's span as that of its chunks, which also hold other
// connections' messages. The index data records after the chunks that can hold a connection's
// first or last message give its own times: those are the chunks starting before the earliest
// end (or ending after the latest start) of its chunks, given in `bounds` (connection ->
// earliest chunk end, latest chunk start): one or two per connection in a recording in time
// order, not every chunk. Returns connection -> (first, last) ns; empty when those records
// cannot be read (the chunk-level times then stay).
std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>> connectionSpans(
    BagFile& file, const std::vector<ChunkInfo>& chunks,
    const std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>>& bounds);

}  // namespace mapstation::recording::detail::ros1
