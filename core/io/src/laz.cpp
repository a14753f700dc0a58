// The LAZ container: the LASzip VLR (which compressor, which items), the chunk table (where each
// chunk starts and how many points it holds), and chunks decoded and encoded in parallel by the
// codecs of laz_pointwise.cpp / laz_layered.cpp. Records become a cloud through the same code as
// readLas (las_layout.hpp).
#include "mapstation/io/laz.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <fstream>
#include <thread>

#include "huge_pages.hpp"
#include "las_layout.hpp"
#include "laz_arithmetic.hpp"
#include "laz_chunk_codec.hpp"
#include "laz_pointwise.hpp"
#include "little_endian.hpp"
#include "mapstation/io/atomic_file.hpp"

namespace mapstation::io {
namespace las = detail::las;
namespace laz = detail::laz;
using detail::loadLittleEndian;
using detail::storeLittleEndian;

namespace {

constexpr char kLaszipUserId[] = "laszip encoded";
constexpr std::uint16_t kLaszipRecordId = 22204;
constexpr std::uint32_t kVariableChunks = 0xFFFFFFFFu;
constexpr int kPointwiseChunked = 2, kLayeredChunked = 3;
// The fewest bytes a chunk of n points can take is tiny (identical points cost a small fraction
// of a bit each), but not zero: this bound lets a corrupt count fail before it allocates.
constexpr std::uint64_t kMaxPointsPerByte = 4096;
// Typical LAZ files hold 5-10 times their size in records. Up to this factor the records are
// allocated at once from the chunk table's counts; beyond it (possible, e.g. many identical
// points, but also what a corrupt count looks like) each chunk's buffer grows as it decodes.
constexpr std::uint64_t kPlausibleExpansion = 64;

const unsigned char* bytesOf(const std::string& s) { return reinterpret_cast<const unsigned char*>(s.data()); }

std::string itemName(laz::ItemType type) {
  switch (type) {
    case laz::ItemType::Byte: return "byte";
    case laz::ItemType::Point10: return "point10";
    case laz::ItemType::GpsTime11: return "gpstime11";
    case laz::ItemType::Rgb12: return "rgb12";
    case laz::ItemType::Point14: return "point14";
    case laz::ItemType::Rgb14: return "rgb14";
    case laz::ItemType::RgbNir14: return "rgbnir14";
    case laz::ItemType::Byte14: return "byte14";
  }
  return "?";
}

// Runs job(i, state) for i in [0, jobs) on up to `threads` threads (0 = one per core), each
// thread with its own default-made `State` that lives across its jobs (e.g. a decode buffer that
// is allocated and faulted in once per thread instead of once per chunk); rethrows the exception
// of the lowest failing job.
template <typename State, typename Job>
void runParallelWith(std::size_t jobs, int threads, Job&& job) {
  std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  workers = std::max<std::size_t>(1, std::min(workers, jobs));
  std::vector<std::exception_ptr> errors(jobs);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    State state{};
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs || failed.load()) return;
      try {
        job(i, state);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  for (auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

struct NoState {};

// runParallelWith without per-thread state: job(i).
template <typename Job>
void runParallel(std::size_t jobs, int threads, Job&& job) {
  runParallelWith<NoState>(jobs, threads, [&](std::size_t i, NoState&) { job(i); });
}

// ---- the LASzip VLR ----------------------------------------------------------------------------

struct LaszipVlr {
  int compressor = 0;
  int coder = 0;
  int version_major = 0, version_minor = 0, revision = 0;
  std::uint32_t options = 0;
  std::uint32_t chunk_size = 0;
  std::vector<laz::Item> items;
};

std::string encodeLaszipVlr(const LaszipVlr& v) {
  std::string out(34 + 6 * v.items.size(), '\0');
  auto* b = reinterpret_cast<unsigned char*>(out.data());
  storeLittleEndian<std::uint16_t>(b + 0, static_cast<std::uint16_t>(v.compressor));
  storeLittleEndian<std::uint16_t>(b + 2, static_cast<std::uint16_t>(v.coder));
  b[4] = static_cast<unsigned char>(v.version_major);
  b[5] = static_cast<unsigned char>(v.version_minor);
  storeLittleEndian<std::uint16_t>(b + 6, static_cast<std::uint16_t>(v.revision));
  storeLittleEndian<std::uint32_t>(b + 8, v.options);
  storeLittleEndian<std::uint32_t>(b + 12, v.chunk_size);
  storeLittleEndian<std::int64_t>(b + 16, -1);  // number of special EVLRs: none
  storeLittleEndian<std::int64_t>(b + 24, -1);  // offset of special EVLRs: none
  storeLittleEndian<std::uint16_t>(b + 32, static_cast<std::uint16_t>(v.items.size()));
  for (std::size_t i = 0; i < v.items.size(); ++i) {
    storeLittleEndian<std::uint16_t>(b + 34 + 6 * i, static_cast<std::uint16_t>(v.items[i].type));
    storeLittleEndian<std::uint16_t>(b + 36 + 6 * i, v.items[i].size);
    storeLittleEndian<std::uint16_t>(b + 38 + 6 * i, v.items[i].version);
  }
  return out;
}

// The items a format's records are made of, as LASzip lists them.
std::vector<laz::Item> itemsForFormat(int point_format, std::size_t record_length) {
  using laz::ItemType;
  std::vector<laz::Item> items;
  const std::size_t extra = record_length - lasStandardRecordLength(point_format);
  if (point_format <= 3) {
    items.push_back({ItemType::Point10, 20, 2});
    if (point_format == 1 || point_format == 3) items.push_back({ItemType::GpsTime11, 8, 2});
    if (point_format == 2 || point_format == 3) items.push_back({ItemType::Rgb12, 6, 2});
    if (extra > 0) items.push_back({ItemType::Byte, static_cast<std::uint16_t>(extra), 2});
  } else {
    items.push_back({ItemType::Point14, 30, 3});
    if (point_format == 7) items.push_back({ItemType::Rgb14, 6, 3});
    if (point_format == 8) items.push_back({ItemType::RgbNir14, 8, 3});
    if (extra > 0) items.push_back({ItemType::Byte14, static_cast<std::uint16_t>(extra), 3});
  }
  return items;
}

// ---- reading -----------------------------------------------------------------------------------

struct Chunk {
  std::uint64_t offset = 0;  // in the file
  std::uint64_t bytes = 0;
  std::uint64_t first_point = 0, points = 0;
};

struct OpenedLaz {
  LasHeader header;
  std::string bytes;  // the whole file
  LaszipVlr vlr;
  std::vector<LasVlr> other_vlrs;
  std::vector<Chunk> chunks;
  // No chunk table (the file was cut short, or its writer never wrote one): pointwise chunks are
  // then decoded one after another, each starting where the previous one's stream ended.
  bool sequential = false;
  std::string table_problem;
};

std::string trimmedText(const unsigned char* p, std::size_t width) {
  std::string s(reinterpret_cast<const char*>(p), width);
  return s.substr(0, s.find('\0'));
}

std::vector<LasVlr> readVlrs(const std::filesystem::path& file, const std::string& bytes, const LasHeader& h,
                             std::uint64_t* laszip_at, std::string* laszip_data) {
  // readLasHeader checked that every VLR lies between the header and the point data.
  std::vector<LasVlr> vlrs;
  std::uint64_t at = h.header_size;
  for (std::uint32_t i = 0; i < h.vlr_count; ++i) {
    if (at + las::kVlrHeaderSize > bytes.size()) failAtByte(file, at, "VLR " + std::to_string(i + 1) + " is cut off");
    const unsigned char* v = bytesOf(bytes) + at;
    LasVlr vlr;
    vlr.user_id = trimmedText(v + 2, 16);
    vlr.record_id = loadLittleEndian<std::uint16_t>(v + 18);
    const std::uint16_t length = loadLittleEndian<std::uint16_t>(v + las::kVlrLengthInHeader);
    vlr.description = trimmedText(v + 22, 32);
    if (at + las::kVlrHeaderSize + length > bytes.size()) failAtByte(file, at, "VLR " + std::to_string(i + 1) + " is cut off");
    vlr.data = bytes.substr(at + las::kVlrHeaderSize, length);
    if (vlr.user_id == kLaszipUserId && vlr.record_id == kLaszipRecordId) {
      if (laszip_at) *laszip_at = at;
      if (laszip_data) *laszip_data = vlr.data;
    } else {
      vlrs.push_back(std::move(vlr));
    }
    at += las::kVlrHeaderSize + length;
  }
  return vlrs;
}

LaszipVlr parseLaszipVlr(const std::filesystem::path& file, const LasHeader& h, std::uint64_t at, const std::string& data) {
  auto bad = [&](const std::string& why) {
    failAtByte(file, at, "malformed LASzip VLR (user id \"laszip encoded\", record 22204): " + why);
  };
  if (data.size() < 34) bad(std::to_string(data.size()) + " bytes of data, at least 34 expected");
  const auto* b = bytesOf(data);
  LaszipVlr v;
  v.compressor = loadLittleEndian<std::uint16_t>(b + 0);
  v.coder = loadLittleEndian<std::uint16_t>(b + 2);
  v.version_major = b[4];
  v.version_minor = b[5];
  v.revision = loadLittleEndian<std::uint16_t>(b + 6);
  v.options = loadLittleEndian<std::uint32_t>(b + 8);
  v.chunk_size = loadLittleEndian<std::uint32_t>(b + 12);
  const std::uint16_t count = loadLittleEndian<std::uint16_t>(b + 32);
  if (data.size() != 34 + 6 * std::size_t(count)) {
    bad(std::to_string(count) + " items need " + std::to_string(34 + 6 * std::size_t(count)) + " bytes, the VLR has " +
        std::to_string(data.size()));
  }
  if (v.compressor != kPointwiseChunked && v.compressor != kLayeredChunked) {
    bad(v.compressor == 1 ? std::string("compressor 1 (pointwise, unchunked: LASzip 1.x) is not supported")
                          : "unknown compressor " + std::to_string(v.compressor) + " (2 or 3 expected)");
  }
  if (v.coder != 0) bad("unknown coder " + std::to_string(v.coder) + " (0, arithmetic, expected)");
  if (v.chunk_size == 0) bad("chunk size 0");
  std::size_t total = 0;
  for (std::uint16_t i = 0; i < count; ++i) {
    const std::uint16_t type = loadLittleEndian<std::uint16_t>(b + 34 + 6 * i);
    laz::Item item;
    item.size = loadLittleEndian<std::uint16_t>(b + 36 + 6 * i);
    item.version = loadLittleEndian<std::uint16_t>(b + 38 + 6 * i);
    const bool pointwise_type = type == 0 || type == 6 || type == 7 || type == 8;
    const bool layered_type = type == 10 || type == 11 || type == 12 || type == 14;
    if (!pointwise_type && !layered_type) {
      bad("item " + std::to_string(i + 1) + " has unknown type " + std::to_string(type) +
          (type == 9 || type == 13 ? " (waveform packets are not supported)" : ""));
    }
    item.type = static_cast<laz::ItemType>(type);
    if ((v.compressor == kPointwiseChunked) != pointwise_type) {
      bad("item " + itemName(item.type) + " does not belong to compressor " + std::to_string(v.compressor));
    }
    const std::uint16_t expected_version = pointwise_type ? 2 : 3;
    if (item.version != expected_version && !(item.type == laz::ItemType::Byte && item.version == 1)) {
      bad("item " + itemName(item.type) + " version " + std::to_string(item.version) + " is not supported (version " +
          std::to_string(expected_version) + " is)");
    }
    total += item.size;
    v.items.push_back(item);
  }
  if (v.items.empty()) bad("no items");
  const laz::ItemType first = v.items.front().type;
  if ((h.point_format <= 3 && first != laz::ItemType::Point10) || (h.point_format >= 6 && first != laz::ItemType::Point14)) {
    bad("the first item is " + itemName(first) + ", which does not fit point format " + std::to_string(h.point_format));
  }
  if (total != h.record_length) {
    bad("the items cover " + std::to_string(total) + " bytes, the header's record length is " +
        std::to_string(h.record_length));
  }
  return v;
}

// The chunk table: an int64 at the start of the point data points to it (or, when that is -1
// because the writer could not seek back, the last 8 bytes of the file do). It holds version 0,
// the chunk count, then each chunk's point count (variable chunks only) and byte size, coded as
// differences to the previous chunk's.
// Where the chunk table is, or 0 when neither pointer is valid (`problem` then says why).
std::uint64_t findChunkTable(const std::string& bytes, const LasHeader& h, std::string& problem) {
  const std::uint64_t size = bytes.size();
  const std::uint64_t data_start = std::uint64_t(h.offset_to_points) + 8;
  if (data_start > size) {
    problem = "the file ends before the chunk table offset (8 bytes at the point data offset)";
    return 0;
  }
  auto valid = [&](std::int64_t at) {
    return at >= static_cast<std::int64_t>(data_start) && static_cast<std::uint64_t>(at) + 8 <= size;
  };
  const std::int64_t table = loadLittleEndian<std::int64_t>(bytesOf(bytes) + h.offset_to_points);
  if (valid(table)) return static_cast<std::uint64_t>(table);
  if (size >= 8 && size - 8 >= data_start) {
    const std::int64_t at_end = loadLittleEndian<std::int64_t>(bytesOf(bytes) + size - 8);
    if (valid(at_end)) return static_cast<std::uint64_t>(at_end);
  }
  problem = "the chunk table offset " + std::to_string(table) + " (byte " + std::to_string(h.offset_to_points) +
            ") is outside the compressed point data (" + std::to_string(data_start) + " .. " + std::to_string(size) +
            "), and the last 8 bytes of the file do not point to a chunk table either";
  return 0;
}

std::vector<Chunk> readChunkTable(const std::filesystem::path& file, const std::string& bytes, const LasHeader& h,
                                  const LaszipVlr& v, std::uint64_t table_at) {
  const std::uint64_t size = bytes.size();
  const std::uint64_t data_start = std::uint64_t(h.offset_to_points) + 8;
  const auto* t = bytesOf(bytes) + table_at;
  const std::uint32_t version = loadLittleEndian<std::uint32_t>(t);
  const std::uint64_t count = loadLittleEndian<std::uint32_t>(t + 4);
  if (version != 0) failAtByte(file, table_at, "chunk table version " + std::to_string(version) + " (0 expected)");
  // Every chunk starts with one raw record.
  const std::uint64_t data_bytes = table_at - data_start;
  checkCountFits(file, count, h.record_length, data_bytes, "chunk count (chunk table at byte " + std::to_string(table_at) + ")");

  const bool variable = v.chunk_size == kVariableChunks;
  std::vector<Chunk> chunks(static_cast<std::size_t>(count));
  laz::ArithmeticDecoder dec(t + 8, static_cast<std::size_t>(size - table_at - 8));
  laz::IntegerCompressor ic(32, 2);
  std::uint64_t offset = data_start, first = 0;
  std::uint32_t last_points = 0, last_bytes = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    Chunk& c = chunks[i];
    if (variable) {
      last_points = static_cast<std::uint32_t>(ic.decompress(dec, static_cast<std::int32_t>(last_points), 0));
      c.points = last_points;
    } else {
      c.points = std::min<std::uint64_t>(v.chunk_size, h.point_count > first ? h.point_count - first : 0);
    }
    last_bytes = static_cast<std::uint32_t>(ic.decompress(dec, static_cast<std::int32_t>(last_bytes), 1));
    c.bytes = last_bytes;
    c.offset = offset;
    c.first_point = first;
    if (dec.overran()) failAtByte(file, table_at, "the chunk table is cut off (entry " + std::to_string(i + 1) + " of " + std::to_string(count) + ")");
    auto where = [&] { return "chunk " + std::to_string(i + 1) + " of " + std::to_string(count) + " (byte " + std::to_string(offset) + ")"; };
    if (c.bytes > table_at - offset) {
      failAtByte(file, table_at, "chunk table: " + where() + " has " + std::to_string(c.bytes) +
                                     " bytes, which run past the chunk table");
    }
    if (c.points == 0) failAtByte(file, table_at, "chunk table: " + where() + " holds no points");
    if (c.points > (c.bytes + 1) * kMaxPointsPerByte || (c.points > 1 && c.bytes < h.record_length)) {
      failAtByte(file, table_at, "chunk table: " + where() + " claims " + std::to_string(c.points) + " points in " +
                                     std::to_string(c.bytes) + " bytes");
    }
    offset += c.bytes;
    first += c.points;
    if (first > h.point_count) {
      failAtByte(file, table_at, "chunk table: the chunks hold more points than the header's " + std::to_string(h.point_count));
    }
  }
  if (first != h.point_count) {
    failAtByte(file, table_at, "chunk table: " + std::to_string(count) + " chunks hold " + std::to_string(first) +
                                   " points, the header says " + std::to_string(h.point_count));
  }
  return chunks;
}

// The whole file in one read (the chunks are decoded from memory, in parallel).
std::string readFileBytes(const std::filesystem::path& file) {
  const std::uint64_t size = fileSizeOrFail(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(size));
  detail::adviseHugePages(bytes.data(), static_cast<std::size_t>(size));  // see huge_pages.hpp
  bytes.resize(static_cast<std::size_t>(size));
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size) fail(file, "cannot read the file (changed while reading?)");
  return bytes;
}

OpenedLaz openLaz(const std::filesystem::path& file) {
  OpenedLaz laz;
  laz.header = readLasHeader(file);
  const LasHeader& h = laz.header;
  if (!h.compressed) fail(file, "not a LAZ file: the point format byte has no compression bit (an uncompressed LAS file?)");
  laz.bytes = readFileBytes(file);
  std::uint64_t vlr_at = 0;
  std::string vlr_data;
  bool found = false;
  laz.other_vlrs = readVlrs(file, laz.bytes, h, &vlr_at, &vlr_data);
  found = vlr_at != 0;
  if (!found) {
    failAtByte(file, las::kPointFormat,
               "the point format byte marks LAZ-compressed points, but the LASzip VLR (user id \"laszip encoded\", "
               "record 22204) is missing: the point data cannot be decoded");
  }
  laz.vlr = parseLaszipVlr(file, h, vlr_at, vlr_data);
  if ((h.point_format >= 6) != (laz.vlr.compressor == kLayeredChunked)) {
    failAtByte(file, vlr_at, "LASzip compressor " + std::to_string(laz.vlr.compressor) + " does not fit point format " +
                                 std::to_string(h.point_format));
  }
  if (h.point_count == 0) return laz;
  const std::uint64_t table_at = findChunkTable(laz.bytes, h, laz.table_problem);
  if (table_at != 0) {
    laz.chunks = readChunkTable(file, laz.bytes, h, laz.vlr, table_at);
  } else if (laz.vlr.compressor == kPointwiseChunked && laz.vlr.chunk_size != kVariableChunks) {
    laz.sequential = true;
    // Every chunk starts with a raw record, which bounds the chunk count by the file size.
    const std::uint64_t chunk_count = (h.point_count - 1) / laz.vlr.chunk_size + 1;
    checkCountFits(file, chunk_count, h.record_length, laz.bytes.size() - h.offset_to_points,
                   "chunk count (" + std::to_string(h.point_count) + " points in chunks of " + std::to_string(laz.vlr.chunk_size) + ")");
    for (std::uint64_t first = 0; first < h.point_count; first += laz.vlr.chunk_size) {
      Chunk c;
      c.first_point = first;
      c.points = std::min<std::uint64_t>(laz.vlr.chunk_size, h.point_count - first);
      laz.chunks.push_back(c);
    }
  } else {
    failAtByte(file, h.offset_to_points, laz.table_problem);
  }
  return laz;
}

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

// ---- writing -----------------------------------------------------------------------------------

std::string encodeVlr(const std::string& user_id, std::uint16_t record_id, const std::string& description,
                      const std::string& data) {
  std::string out(las::kVlrHeaderSize, '\0');
  auto* b = reinterpret_cast<unsigned char*>(out.data());
  std::memcpy(b + 2, user_id.data(), std::min<std::size_t>(16, user_id.size()));
  storeLittleEndian<std::uint16_t>(b + 18, record_id);
  storeLittleEndian<std::uint16_t>(b + las::kVlrLengthInHeader, static_cast<std::uint16_t>(data.size()));
  std::memcpy(b + 22, description.data(), std::min<std::size_t>(32, description.size()));
  return out + data;
}

void writeCompressed(const std::filesystem::path& file, LasHeader h, const std::vector<LasVlr>& vlrs,
                     const std::uint8_t* records, const LazWriteOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) fail(file, "cannot write: " + problem);
  std::string why;
  if (!lasFormatAllowed(h.version_minor, h.point_format, &why)) fail(file, "cannot write: " + why);
  if (h.record_length < lasStandardRecordLength(h.point_format)) fail(file, "cannot write: record length below the format's");
  const bool layered = h.point_format >= 6;
  LaszipVlr v;
  v.compressor = layered ? kLayeredChunked : kPointwiseChunked;
  v.version_major = 3;
  v.version_minor = 4;
  v.revision = 3;
  v.chunk_size = layered ? kVariableChunks : options.chunk_size;
  v.items = itemsForFormat(h.point_format, h.record_length);

  // Cut the records into chunks and code them in parallel.
  const std::size_t n = static_cast<std::size_t>(h.point_count);
  const std::size_t per_chunk = options.chunk_size;
  const std::size_t chunk_count = n == 0 ? 0 : (n + per_chunk - 1) / per_chunk;
  std::vector<std::string> coded(chunk_count);
  runParallel(chunk_count, options.threads, [&](std::size_t i) {
    const std::size_t first = i * per_chunk;
    const std::size_t count = std::min(per_chunk, n - first);
    const std::uint8_t* r = records + first * h.record_length;
    try {
      coded[i] = layered ? laz::encodeChunkLayered(v.items, r, count) : laz::encodeChunkPointwise(v.items, r, count);
    } catch (const laz::ChunkError& e) {
      fail(file, "cannot write chunk " + std::to_string(i + 1) + ": " + e.what());
    }
  });

  // Header, the VLRs (ours last), the chunk table offset, the chunks, the chunk table.
  std::string vlr_bytes;
  for (const LasVlr& vlr : vlrs) {
    if (vlr.data.size() > 0xFFFF) fail(file, "cannot write: VLR \"" + vlr.user_id + "\" has more than 65535 bytes");
    vlr_bytes += encodeVlr(vlr.user_id, vlr.record_id, vlr.description, vlr.data);
  }
  vlr_bytes += encodeVlr(kLaszipUserId, kLaszipRecordId, "MapStation LAZ", encodeLaszipVlr(v));
  h.header_size = static_cast<std::uint16_t>(las::headerSizeForMinor(h.version_minor));
  h.vlr_count = static_cast<std::uint32_t>(vlrs.size() + 1);
  h.offset_to_points = static_cast<std::uint32_t>(h.header_size + vlr_bytes.size());
  std::string header = las::encodeHeader(h);
  header[las::kPointFormat] = static_cast<char>(h.point_format | 0x80);

  std::vector<std::uint64_t> chunk_bytes(chunk_count);
  std::uint64_t table_at = std::uint64_t(h.offset_to_points) + 8;
  for (std::size_t i = 0; i < chunk_count; ++i) {
    chunk_bytes[i] = coded[i].size();
    if (chunk_bytes[i] > UINT32_MAX) fail(file, "cannot write: chunk " + std::to_string(i + 1) + " exceeds 4 GB");
    table_at += chunk_bytes[i];
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(table_at) + 64 + 8 * chunk_count);
  out += header;
  out += vlr_bytes;
  unsigned char word[8];
  storeLittleEndian<std::int64_t>(word, static_cast<std::int64_t>(table_at));
  out.append(reinterpret_cast<const char*>(word), 8);
  for (auto& chunk : coded) {
    out += chunk;
    std::string().swap(chunk);
  }
  storeLittleEndian<std::uint32_t>(word, 0);  // chunk table version
  storeLittleEndian<std::uint32_t>(word + 4, static_cast<std::uint32_t>(chunk_count));
  out.append(reinterpret_cast<const char*>(word), 8);
  laz::ArithmeticEncoder enc;
  laz::IntegerCompressor ic(32, 2);
  std::int32_t last_points = 0, last_bytes = 0;
  for (std::size_t i = 0; i < chunk_count; ++i) {
    if (v.chunk_size == kVariableChunks) {
      const auto points = static_cast<std::int32_t>(std::min(per_chunk, n - i * per_chunk));
      ic.compress(enc, last_points, points, 0);
      last_points = points;
    }
    const auto bytes = static_cast<std::int32_t>(static_cast<std::uint32_t>(chunk_bytes[i]));
    ic.compress(enc, last_bytes, bytes, 1);
    last_bytes = bytes;
  }
  out += enc.finish();
  writeFileAtomically(file, out);
}

// By-return counts from the records (return number: bits 0-2 of byte 14 in formats 0-5, bits
// 0-3 in formats 6-10), for a header that has none.
void countReturns(LasHeader& h, const std::uint8_t* records) {
  if (std::any_of(h.points_by_return.begin(), h.points_by_return.end(), [](std::uint64_t c) { return c != 0; })) return;
  const unsigned mask = h.point_format >= 6 ? 0x0F : 0x07;
  for (std::uint64_t i = 0; i < h.point_count; ++i) {
    const unsigned r = records[i * h.record_length + 14] & mask;
    if (r >= 1 && r <= 15) ++h.points_by_return[r - 1];
  }
}

}  // namespace

std::string LazWriteOptions::validate() const {
  if (chunk_size == 0 || chunk_size == kVariableChunks) return "LAZ chunk size must be 1 .. 4294967294 points";
  return {};
}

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

namespace {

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
                                   const LazReadOptions& options);

}  // namespace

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

namespace {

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

void writeLaz(const std::filesystem::path& file, const geometry::PointCloud& cloud, const LazWriteOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) fail(file, "cannot write: " + problem);
  const las::EncodedCloud encoded = las::encodeCloud(file, cloud, options.las);
  writeCompressed(file, encoded.header, {}, reinterpret_cast<const std::uint8_t*>(encoded.records.data()), options);
}

void writeLazRecords(const std::filesystem::path& file, const LasRecords& records, const LazWriteOptions& options) {
  LasHeader h = records.header;
  if (records.records.size() != h.point_count * h.record_length) {
    fail(file, "cannot write: " + std::to_string(records.records.size()) + " record bytes for " +
                   std::to_string(h.point_count) + " points of " + std::to_string(h.record_length) + " bytes");
  }
  countReturns(h, records.records.data());
  h.compressed = true;
  writeCompressed(file, h, records.vlrs, records.records.data(), options);
}

LazFileInfo describeLaz(const std::filesystem::path& file) { return describeOpened(openLaz(file)); }

}  // namespace mapstation::io
