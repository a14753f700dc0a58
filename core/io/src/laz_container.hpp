#pragma once
// The LAZ container as it is read from disk and shared by the reader (laz_read.cpp), the opener
// (laz_open.cpp: VLRs, the LASzip VLR, the chunk table) and the writer (laz_write.cpp): the
// LASzip constants, the parsed LASzip VLR, where each chunk lies, and a whole opened file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "laz_chunk_codec.hpp"
#include "mapstation/io/laz.hpp"

namespace mapstation::io::detail::laz_file {

inline constexpr char kLaszipUserId[] = "laszip encoded";
constexpr std::uint16_t kLaszipRecordId = 22204;
constexpr std::uint32_t kVariableChunks = 0xFFFFFFFFu;
constexpr int kPointwiseChunked = 2, kLayeredChunked = 3;

inline const unsigned char* bytesOf(const std::string& s) { return reinterpret_cast<const unsigned char*>(s.data()); }

// The LASzip item name ("point10", "rgb14", ...) for messages and describeLaz.
std::string itemName(laz::ItemType type);

struct LaszipVlr {
  int compressor = 0;
  int coder = 0;
  int version_major = 0, version_minor = 0, revision = 0;
  std::uint32_t options = 0;
  std::uint32_t chunk_size = 0;
  std::vector<laz::Item> items;
};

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

// The VLRs between the header and the point data, except the LASzip VLR, whose offset and data go
// to `laszip_at` / `laszip_data` when given (and found).
std::vector<LasVlr> readVlrs(const std::filesystem::path& file, const std::string& bytes, const LasHeader& h,
                             std::uint64_t* laszip_at, std::string* laszip_data);

// The whole file in one read (the chunks are decoded from memory, in parallel).
std::string readFileBytes(const std::filesystem::path& file);

// Header, VLRs, LASzip VLR and chunk table checked; the chunks are not decoded yet.
OpenedLaz openLaz(const std::filesystem::path& file);

}  // namespace mapstation::io::detail::laz_file
