#pragma once
// LAZ: LAS with LASzip-compressed point data, read and written by our own codec (no LASzip,
// laz-perf or PDAL). Point formats 0-3 use the pointwise chunked compressor (items point10,
// gpstime11, rgb12 and extra bytes, version 2) in fixed-size chunks; formats 6-8 the layered
// one (point14, rgb14, rgbnir14, byte14, version 3) in variable-size chunks. Chunks are coded
// independently, so both directions run on several threads.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/las.hpp"

namespace mapstation::io {

struct LazReadOptions {
  int threads = 0;  // chunks decoded at once; 0 = one per core
};

// Reads a LAZ file into a cloud, like readLas: coordinates, intensity, gps_time, RGB.
geometry::PointCloud readLaz(const std::filesystem::path& file, ReadReport* report = nullptr,
                             const LazReadOptions& options = {});

// A variable length record, kept as bytes.
struct LasVlr {
  std::string user_id;      // up to 16 characters
  std::uint16_t record_id = 0;
  std::string description;  // up to 32 characters
  std::string data;
};

// A file's header, VLRs and raw point records (every byte, extra bytes included): the exact
// contents, for lossless LAS <-> LAZ conversion and for tests.
struct LasRecords {
  LasHeader header;             // point_format without the compression bits
  std::vector<LasVlr> vlrs;     // every VLR except LASzip's own
  std::vector<std::uint8_t> records;  // point_count × record_length bytes
};

LasRecords readLazRecords(const std::filesystem::path& file, const LazReadOptions& options = {});
// The same from an uncompressed LAS file.
LasRecords readLasRecords(const std::filesystem::path& file);

struct LazWriteOptions {
  LasWriteOptions las;              // version, point format, scale (writeLaz only)
  std::uint32_t chunk_size = 50000;  // points per chunk
  int threads = 0;                   // chunks encoded at once; 0 = one per core
  std::string validate() const;      // empty when the options can be written
};

// Like writeLas, compressed. Written through a temporary file renamed into place.
void writeLaz(const std::filesystem::path& file, const geometry::PointCloud& cloud,
              const LazWriteOptions& options = {});
// Writes the records exactly as given with the header's version, format, record length, scale,
// offset, bounds, GPS time type, identifiers and by-return counts (counted from the records when
// the header has none), and the VLRs; `options.las` is not used.
void writeLazRecords(const std::filesystem::path& file, const LasRecords& records, const LazWriteOptions& options = {});

// What the LASzip VLR and the chunk table say, for `mapstation info`.
struct LazFileInfo {
  int compressor = 0;            // 2 pointwise chunked, 3 layered chunked
  std::string version;           // LASzip version that wrote it, e.g. "3.4r3"
  std::uint32_t chunk_size = 0;  // points per chunk; 0xFFFFFFFF = variable
  std::size_t chunk_count = 0;
  std::vector<std::string> items;  // e.g. "point10 v2 (20 B)"
};
LazFileInfo describeLaz(const std::filesystem::path& file);
// readLaz that also fills `info` (what describeLaz gives) from the same single read of the file.
geometry::PointCloud readLaz(const std::filesystem::path& file, LazFileInfo& info, ReadReport* report = nullptr,
                             const LazReadOptions& options = {});

}  // namespace mapstation::io
