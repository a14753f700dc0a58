#pragma once
// Our own decoder of the data after a PCD header (ascii, binary, binary_compressed), driven by the
// header `validatePcdFile` accepted. PCL is not involved: its reader re-parses the header its own
// way and writes the point data with its own offsets, so any disagreement with our validator
// became memory corruption in uninstrumented code. Here every offset comes from our PcdHeader and
// every read is bounds-checked.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "pcd_header.hpp"

namespace mapstation::io::detail {

// x, y, z (required) and, when present, intensity and time, from `file` laid out as `header` says.
// Values of any PCD type (I/U/F, 1/2/4/8 bytes) become doubles; a field with COUNT > 1 gives its
// first value; non-finite points are kept (the caller drops and counts them).
geometry::PointCloud decodePcdBody(const std::filesystem::path& file, const PcdHeader& header);

// Decompresses an LZF stream (liblzf's format, which PCL's binary_compressed uses) that must yield
// exactly `out_size` bytes and use up all of `in`. Fails (IoError naming `file` and the byte, as
// `in_offset` + position in `in`) on any back-reference before the start, run past either end,
// or a size other than `out_size`.
std::vector<unsigned char> lzfDecompress(const std::filesystem::path& file, std::uint64_t in_offset,
                                         const unsigned char* in, std::size_t in_size, std::size_t out_size);

}  // namespace mapstation::io::detail
