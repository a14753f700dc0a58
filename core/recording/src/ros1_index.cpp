// Reading a ROS 1 bag's chunk infos and index data records.
#include "ros1_index.hpp"

#include <algorithm>
#include <climits>
#include <set>

namespace mapstation::recording::detail::ros1 {

ChunkInfo parseChunkInfo(const Fields& fields, const std::vector<std::uint8_t>& data) {
  ChunkInfo c;
  c.position = fields.u64("chunk_pos");
  c.start_ns = fields.timeNs("start_time");
  c.end_ns = fields.timeNs("end_time");
  const std::uint32_t count = fields.u32("count");
  if (count > data.size() / 8) {
    throw RecordError("the chunk info lists " + std::to_string(count) + " connections in " +
                      std::to_string(data.size()) + " bytes");
  }
  for (std::uint32_t i = 0; i < count; ++i) c.counts.emplace_back(loadU32(&data[8 * i]), loadU32(&data[8 * i + 4]));
  return c;
}

std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>> connectionSpans(
    BagFile& file, const std::vector<ChunkInfo>& chunks,
    const std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>>& bounds) {
  std::map<std::uint64_t, std::set<std::uint32_t>> wanted;  // chunk position -> connections
  for (const ChunkInfo& c : chunks) {
    for (const auto& [conn, count] : c.counts) {
      const auto b = bounds.find(conn);
      if (count > 0 && b != bounds.end() && (c.start_ns <= b->second.first || c.end_ns >= b->second.second)) {
        wanted[c.position].insert(conn);
      }
    }
  }
  std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>> spans;
  std::vector<std::uint8_t> data;
  try {
    for (const auto& [position, conns] : wanted) {
      // Index data records (op 0x04: ver, conn, count; data: count x (time, offset)) follow the chunk.
      std::uint64_t at = file.record(position).end();
      while (at < file.size()) {
        const FileRecord r = file.record(at);
        if (r.op != kIndexData) break;
        const std::uint32_t conn = r.fields.u32("conn"), count = r.fields.u32("count");
        file.read(r.data_offset, r.data_size, data);
        if (count > data.size() / 12) throw RecordError("index data count beyond its data");
        if (conns.count(conn)) {
          auto& span = spans.try_emplace(conn, INT64_MAX, INT64_MIN).first->second;
          for (std::uint32_t i = 0; i < count; ++i) {
            const std::int64_t t = std::int64_t(loadU32(&data[12 * i])) * 1000000000 + loadU32(&data[12 * i + 4]);
            span.first = std::min(span.first, t);
            span.second = std::max(span.second, t);
          }
        }
        at = r.end();
      }
    }
  } catch (const RecordError&) {
    return {};
  }
  for (auto it = spans.begin(); it != spans.end();) it = it->second.first > it->second.second ? spans.erase(it) : std::next(it);
  return spans;
}

}  // namespace mapstation::recording::detail::ros1
