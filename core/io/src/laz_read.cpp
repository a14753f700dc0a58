// Reading LAZ: the chunks of an opened file (laz_open.cpp) decoded in parallel by the codecs of
// laz_pointwise.cpp / laz_layered.cpp, or one after another when there is no chunk table.
// Records become a cloud through the same code as readLas (las_layout.hpp).
#include <cstring>

#include "las_layout.hpp"
#include "laz_container.hpp"
#include "laz_parallel.hpp"
#include "laz_pointwise.hpp"

namespace mapstation::io {
namespace las = detail::las;
namespace laz = detail::laz;
using namespace detail::laz_file;

namespace {

// Typical LAZ files hold 5-10 times their size in records. Up to this factor the records are
// allocated at once from the chunk table's counts; beyond it (possible, e.g. many identical
// points, but also what a corrupt count looks like) each chunk's buffer grows as it decodes.
constexpr std::uint64_t kPlausibleExpansion = 64;

[[noreturn]] void failInChunk(const std::filesystem::path& file, const OpenedLaz& laz, std::size_t i,
                              const laz::ChunkError& e) {
  const Chunk& c = laz.chunks[i];
  fail(file, "chunk " + std::to_string(i + 1) + " of " + std::to_string(laz.chunks.size()) + " (byte " +
                 std::to_string(c.offset) + "): point " + std::to_string(e.point + 1) + " of " +
                 std::to_string(c.points) + ": " + e.what() +
                 (laz.sequential ? " (no chunk table: " + laz.table_problem + ")" : std::string()));
}

// Without a chunk table: decodes the chunks in order, each from where the last one ended, and
// calls `done(i, records)` for each.
template <typename Done>
void decodeSequentially(const std::filesystem::path& file, OpenedLaz& laz, std::vector<std::uint8_t>& records, Done&& done) {
  std::uint64_t offset = std::uint64_t(laz.header.offset_to_points) + 8;
  for (std::size_t i = 0; i < laz.chunks.size(); ++i) {
    Chunk& c = laz.chunks[i];
    c.offset = offset;
    try {
      const std::uint64_t at = std::min<std::uint64_t>(offset, laz.bytes.size());
      const auto* data = reinterpret_cast<const std::uint8_t*>(laz.bytes.data()) + at;
      c.bytes = laz::decodeChunkPointwiseMeasured(laz.vlr.items, data, static_cast<std::size_t>(laz.bytes.size() - at),
                                                  static_cast<std::size_t>(c.points), records);
    } catch (const laz::ChunkError& e) {
      failInChunk(file, laz, i, e);
    }
    offset += c.bytes;
    done(i, records);
  }
}

// Decodes chunk `i` into `out` (points × record_length bytes), naming the chunk on failure.
// Pointwise chunks grow `out` as they decode, so memory follows what the data really holds.
void decodeChunk(const std::filesystem::path& file, const OpenedLaz& laz, std::size_t i, std::vector<std::uint8_t>& out) {
  const Chunk& c = laz.chunks[i];
  const auto* data = reinterpret_cast<const std::uint8_t*>(laz.bytes.data()) + c.offset;
  const auto size = static_cast<std::size_t>(c.bytes), points = static_cast<std::size_t>(c.points);
  try {
    if (laz.vlr.compressor == kLayeredChunked) {
      laz::decodeChunkLayered(laz.vlr.items, data, size, points, out);
    } else {
      const std::size_t used = laz::decodeChunkPointwiseMeasured(laz.vlr.items, data, size, points, out);
      if (used != size && points > 1) {
        throw laz::ChunkError(points - 1, "corrupt compressed data: decoding the chunk used " + std::to_string(used) +
                                              " of its " + std::to_string(size) + " bytes");
      }
    }
  } catch (const laz::ChunkError& e) {
    failInChunk(file, laz, i, e);
  }
}

// Chunk `i`'s decoded records into the cloud; a record that cannot be converted (a non-finite
// gps_time) fails naming the chunk and its byte offset, as the chunks' other errors do.
void convertChunk(const std::filesystem::path& file, const OpenedLaz& laz, std::size_t i, const std::uint8_t* records,
                  geometry::PointCloud& cloud) {
  const Chunk& c = laz.chunks[i];
  try {
    las::decodeRecords(file, laz.header, records, static_cast<std::size_t>(c.points), static_cast<std::size_t>(c.first_point),
                       las::kNoOffset, cloud);
  } catch (const IoError& e) {
    fail(file, "chunk " + std::to_string(i + 1) + " of " + std::to_string(laz.chunks.size()) + " (byte " +
                   std::to_string(c.offset) + "): " + e.problem());
  }
}

bool plausibleSize(const OpenedLaz& laz) {
  return laz.header.point_count * laz.header.record_length <= kPlausibleExpansion * laz.bytes.size() + (1u << 20);
}

// Every chunk decoded, in parallel, each into its own buffer.
std::vector<std::vector<std::uint8_t>> decodeAllChunks(const std::filesystem::path& file, const OpenedLaz& laz, int threads) {
  std::vector<std::vector<std::uint8_t>> parts(laz.chunks.size());
  runParallel(laz.chunks.size(), threads, [&](std::size_t i) { decodeChunk(file, laz, i, parts[i]); });
  return parts;
}

LazFileInfo describeOpened(const OpenedLaz& laz) {
  LazFileInfo info;
  info.compressor = laz.vlr.compressor;
  info.version = std::to_string(laz.vlr.version_major) + "." + std::to_string(laz.vlr.version_minor) + "r" +
                 std::to_string(laz.vlr.revision);
  info.chunk_size = laz.vlr.chunk_size;
  info.chunk_count = laz.chunks.size();
  for (const auto& item : laz.vlr.items) {
    info.items.push_back(itemName(item.type) + " v" + std::to_string(item.version) + " (" + std::to_string(item.size) + " B)");
  }
  return info;
}

geometry::PointCloud readOpenedLaz(const std::filesystem::path& file, OpenedLaz& laz, ReadReport* report,
                                   const LazReadOptions& options) {
  const LasHeader& h = laz.header;
  geometry::PointCloud cloud;
  if (laz.sequential) {
    if (report) report->warn("no chunk table (" + laz.table_problem + "): chunks decoded one after another");
    // The cloud grows with what decodes, so a wrong point count cannot make it allocate.
    std::vector<std::uint8_t> chunk;
    decodeSequentially(file, laz, chunk, [&](std::size_t i, const std::vector<std::uint8_t>& records) {
      las::prepareCloud(h, static_cast<std::size_t>(laz.chunks[i].first_point + laz.chunks[i].points), cloud);
      convertChunk(file, laz, i, records.data(), cloud);
    });
    return cloud;
  }
  if (plausibleSize(laz)) {
    // Each thread decodes a chunk into its own buffer and converts it straight into the cloud.
    las::prepareCloud(h, static_cast<std::size_t>(h.point_count), cloud);
    runParallelWith<std::vector<std::uint8_t>>(laz.chunks.size(), options.threads,
                                               [&](std::size_t i, std::vector<std::uint8_t>& records) {
      decodeChunk(file, laz, i, records);  // reuses the thread's buffer from its last chunk
      convertChunk(file, laz, i, records.data(), cloud);
    });
    return cloud;
  }
  // Decode first (memory follows the data, not the header's count), then convert, both in parallel.
  std::vector<std::vector<std::uint8_t>> parts = decodeAllChunks(file, laz, options.threads);
  las::prepareCloud(h, static_cast<std::size_t>(h.point_count), cloud);
  runParallel(laz.chunks.size(), options.threads, [&](std::size_t i) {
    convertChunk(file, laz, i, parts[i].data(), cloud);
    std::vector<std::uint8_t>().swap(parts[i]);
  });
  (void)report;  // integer coordinates are always finite
  return cloud;
}

}  // namespace

LasRecords readLazRecords(const std::filesystem::path& file, const LazReadOptions& options) {
  OpenedLaz laz = openLaz(file);
  LasRecords out;
  out.header = laz.header;
  out.vlrs = laz.other_vlrs;
  if (laz.sequential) {
    std::vector<std::uint8_t> chunk;
    decodeSequentially(file, laz, chunk, [&](std::size_t, const std::vector<std::uint8_t>& records) {
      out.records.insert(out.records.end(), records.begin(), records.end());
    });
    return out;
  }
  const std::size_t length = laz.header.record_length;
  if (plausibleSize(laz)) {
    out.records.resize(static_cast<std::size_t>(laz.header.point_count) * length);
    runParallelWith<std::vector<std::uint8_t>>(laz.chunks.size(), options.threads,
                                               [&](std::size_t i, std::vector<std::uint8_t>& part) {
      decodeChunk(file, laz, i, part);  // reuses the thread's buffer from its last chunk
      std::memcpy(out.records.data() + laz.chunks[i].first_point * length, part.data(), part.size());
    });
    return out;
  }
  std::vector<std::vector<std::uint8_t>> parts = decodeAllChunks(file, laz, options.threads);
  std::size_t total = 0;
  for (const auto& part : parts) total += part.size();
  out.records.resize(total);
  std::size_t at = 0;
  for (auto& part : parts) {
    std::memcpy(out.records.data() + at, part.data(), part.size());
    at += part.size();
    std::vector<std::uint8_t>().swap(part);
  }
  return out;
}

geometry::PointCloud readLaz(const std::filesystem::path& file, ReadReport* report, const LazReadOptions& options) {
  OpenedLaz laz = openLaz(file);
  return readOpenedLaz(file, laz, report, options);
}

geometry::PointCloud readLaz(const std::filesystem::path& file, LazFileInfo& info, ReadReport* report,
                             const LazReadOptions& options) {
  OpenedLaz laz = openLaz(file);
  info = describeOpened(laz);
  return readOpenedLaz(file, laz, report, options);
}

LasRecords readLasRecords(const std::filesystem::path& file) {
  const LasHeader h = readLasHeader(file);
  if (h.compressed) return readLazRecords(file);
  const std::string bytes = readFileBytes(file);
  LasRecords out;
  out.header = h;
  out.vlrs = readVlrs(file, bytes, h, nullptr, nullptr);
  const std::size_t n = static_cast<std::size_t>(h.point_count) * h.record_length;
  if (h.offset_to_points + std::uint64_t(n) > bytes.size()) fail(file, "the file changed while reading");
  out.records.assign(bytes.begin() + h.offset_to_points, bytes.begin() + h.offset_to_points + static_cast<std::ptrdiff_t>(n));
  return out;
}

LazFileInfo describeLaz(const std::filesystem::path& file) { return describeOpened(openLaz(file)); }

}  // namespace mapstation::io
