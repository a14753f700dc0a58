// Writing LAZ: the records cut into chunks coded in parallel, then the header, the VLRs with the
// LASzip VLR last, the chunks and the chunk table, written atomically.
#include <algorithm>
#include <cstring>

#include "las_layout.hpp"
#include "laz_arithmetic.hpp"
#include "laz_container.hpp"
#include "laz_parallel.hpp"
#include "little_endian.hpp"
#include "mapstation/io/atomic_file.hpp"

namespace mapstation::io {
namespace las = detail::las;
namespace laz = detail::laz;
using detail::storeLittleEndian;
using namespace detail::laz_file;

namespace {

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

}  // namespace mapstation::io
