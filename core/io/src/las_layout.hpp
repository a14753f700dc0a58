#pragma once
// Byte layout of the LAS public header block and point records (ASPRS LAS 1.4 R15, tables 3
// and 7-15; 1.2 and 1.3 are prefixes of the 1.4 header). Shared by the header and point code.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "mapstation/io/las.hpp"

namespace mapstation::io::detail::las {

// Header block sizes: 1.0-1.2 end after the bounds, 1.3 adds the waveform start, 1.4 the EVLRs
// and 64-bit counts.
constexpr std::size_t kHeaderSize12 = 227;
constexpr std::size_t kHeaderSize13 = 235;
constexpr std::size_t kHeaderSize14 = 375;
std::size_t headerSizeForMinor(int version_minor);

// Header field offsets.
constexpr std::size_t kSignature = 0;
constexpr std::size_t kGlobalEncoding = 6;
constexpr std::size_t kVersionMajor = 24, kVersionMinor = 25;
constexpr std::size_t kSystemId = 26, kSoftware = 58;  // char[32] each
constexpr std::size_t kCreationDay = 90, kCreationYear = 92;
constexpr std::size_t kHeaderSizeField = 94;
constexpr std::size_t kOffsetToPoints = 96;
constexpr std::size_t kVlrCount = 100;
constexpr std::size_t kPointFormat = 104;
constexpr std::size_t kRecordLength = 105;
constexpr std::size_t kLegacyPointCount = 107;
constexpr std::size_t kLegacyPointsByReturn = 111;  // uint32[5]
constexpr std::size_t kScale = 131, kOffset = 155;  // double[3] each
constexpr std::size_t kBounds = 179;  // max x, min x, max y, min y, max z, min z
constexpr std::size_t kWaveformStart = 227;       // 1.3+
constexpr std::size_t kEvlrStart = 235, kEvlrCount = 243;  // 1.4
constexpr std::size_t kPointCount64 = 247;
constexpr std::size_t kPointsByReturn64 = 255;  // uint64[15]
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::size_t kVlrLengthInHeader = 20;  // uint16 "record length after header"

// Where the per-point fields sit in a record of a given format.
struct RecordLayout {
  std::size_t intensity = 12;
  int gps_time = -1;  // byte offset, or -1 when the format has none
  int rgb = -1;
};
RecordLayout recordLayout(int point_format);

// The header block as written: `header_size` bytes.
std::string encodeHeader(const LasHeader& header);

// Point records <-> PointCloud, shared by the LAS and LAZ readers and writers.
// Sizes the cloud's fields for `count` points of the header's format.
void prepareCloud(const LasHeader& header, std::size_t count, geometry::PointCloud& cloud);
// Fills cloud entries [first, first + count) from `count` consecutive records. A non-finite
// gps_time fails naming its byte (`file_offset` is where the first record is in the file) or,
// for compressed data (`file_offset` = kNoOffset), the point's number.
constexpr std::uint64_t kNoOffset = UINT64_MAX;
void decodeRecords(const std::filesystem::path& file, const LasHeader& header, const unsigned char* records,
                   std::size_t count, std::size_t first, std::uint64_t file_offset, geometry::PointCloud& cloud);

// A cloud as writeLas stores it: the header (version, format, scale, offset, bounds, count; no
// VLRs yet, so offset_to_points = header_size) and the records. Fails like writeLas.
struct EncodedCloud {
  LasHeader header;
  std::string records;
};
EncodedCloud encodeCloud(const std::filesystem::path& file, const geometry::PointCloud& cloud,
                         const LasWriteOptions& options);

}  // namespace mapstation::io::detail::las
