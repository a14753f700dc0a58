// Opening a LAZ file: the VLRs, the LASzip VLR (which compressor, which items) and the chunk table
// (where each chunk starts and how many points it holds), each checked so that a damaged file
// fails naming the byte before anything is decoded (laz_read.cpp decodes the chunks).
#include <algorithm>
#include <fstream>

#include "huge_pages.hpp"
#include "las_layout.hpp"
#include "laz_arithmetic.hpp"
#include "laz_container.hpp"
#include "little_endian.hpp"

namespace mapstation::io::detail::laz_file {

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

namespace {

// The fewest bytes a chunk of n points can take is tiny (identical points cost a small fraction
// of a bit each), but not zero: this bound lets a corrupt count fail before it allocates.
constexpr std::uint64_t kMaxPointsPerByte = 4096;

std::string trimmedText(const unsigned char* p, std::size_t width) {
  std::string s(reinterpret_cast<const char*>(p), width);
  return s.substr(0, s.find('\0'));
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

}  // namespace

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

}  // namespace mapstation::io::detail::laz_file
