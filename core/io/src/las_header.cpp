// Reading, validating and encoding the LAS public header block.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "las_layout.hpp"
#include "little_endian.hpp"
#include "mapstation/io/las.hpp"

namespace mapstation::io {
namespace las = detail::las;
using detail::loadLittleEndian;
using detail::storeLittleEndian;

namespace detail::las {

std::size_t headerSizeForMinor(int version_minor) {
  if (version_minor >= 4) return kHeaderSize14;
  if (version_minor == 3) return kHeaderSize13;
  return kHeaderSize12;
}

RecordLayout recordLayout(int point_format) {
  switch (point_format) {
    case 1: return {12, 20, -1};
    case 2: return {12, -1, 20};
    case 3: return {12, 20, 28};
    case 6: return {12, 22, -1};
    case 7:
    case 8: return {12, 22, 30};
    default: return {12, -1, -1};
  }
}

namespace {

void putText(std::string& out, std::size_t at, const std::string& text, std::size_t width) {
  for (std::size_t i = 0; i < width && i < text.size(); ++i) out[at + i] = text[i];
}

}  // namespace

std::string encodeHeader(const LasHeader& h) {
  std::string out(h.header_size, '\0');
  auto* b = reinterpret_cast<unsigned char*>(out.data());
  out.replace(kSignature, 4, "LASF");
  storeLittleEndian<std::uint16_t>(b + kGlobalEncoding, h.global_encoding);
  b[kVersionMajor] = static_cast<unsigned char>(h.version_major);
  b[kVersionMinor] = static_cast<unsigned char>(h.version_minor);
  putText(out, kSystemId, h.system_id, 32);
  putText(out, kSoftware, h.software, 32);
  storeLittleEndian<std::uint16_t>(b + kCreationDay, h.creation_day);
  storeLittleEndian<std::uint16_t>(b + kCreationYear, h.creation_year);
  storeLittleEndian<std::uint16_t>(b + kHeaderSizeField, h.header_size);
  storeLittleEndian<std::uint32_t>(b + kOffsetToPoints, h.offset_to_points);
  storeLittleEndian<std::uint32_t>(b + kVlrCount, h.vlr_count);
  b[kPointFormat] = static_cast<unsigned char>(h.point_format);
  storeLittleEndian<std::uint16_t>(b + kRecordLength, h.record_length);
  // LAS 1.4 keeps the 32-bit counts for old readers only for the legacy formats 0-5, and only
  // while the count fits; otherwise they must be 0. Every point we write is "return 1 of 1".
  const bool legacy_ok = h.point_format < 6 && h.point_count <= UINT32_MAX;
  const auto legacy = static_cast<std::uint32_t>(legacy_ok ? h.point_count : 0);
  storeLittleEndian<std::uint32_t>(b + kLegacyPointCount, legacy);
  const bool by_return_given =
      std::any_of(h.points_by_return.begin(), h.points_by_return.end(), [](std::uint64_t n) { return n != 0; });
  if (by_return_given) {
    for (int r = 0; r < 5; ++r) {
      const std::uint64_t n = h.points_by_return[static_cast<std::size_t>(r)];
      storeLittleEndian<std::uint32_t>(b + kLegacyPointsByReturn + 4 * r,
                                       static_cast<std::uint32_t>(legacy_ok && n <= UINT32_MAX ? n : 0));
    }
  } else {
    storeLittleEndian<std::uint32_t>(b + kLegacyPointsByReturn, legacy);
  }
  for (int k = 0; k < 3; ++k) {
    storeLittleEndian<double>(b + kScale + 8 * k, h.scale[k]);
    storeLittleEndian<double>(b + kOffset + 8 * k, h.offset[k]);
    storeLittleEndian<double>(b + kBounds + 16 * k, h.max[k]);
    storeLittleEndian<double>(b + kBounds + 16 * k + 8, h.min[k]);
  }
  if (h.header_size >= kHeaderSize14) {
    storeLittleEndian<std::uint64_t>(b + kPointCount64, h.point_count);
    if (by_return_given) {
      for (int r = 0; r < 15; ++r) {
        storeLittleEndian<std::uint64_t>(b + kPointsByReturn64 + 8 * r, h.points_by_return[static_cast<std::size_t>(r)]);
      }
    } else {
      storeLittleEndian<std::uint64_t>(b + kPointsByReturn64, h.point_count);
    }
  }
  // Waveform start (1.3) and EVLR start/count (1.4) stay 0: we write neither.
  return out;
}

}  // namespace detail::las

bool LasHeader::hasGpsTime() const { return las::recordLayout(point_format).gps_time >= 0; }
bool LasHeader::hasRgb() const { return las::recordLayout(point_format).rgb >= 0; }

std::size_t lasStandardRecordLength(int point_format) {
  switch (point_format) {
    case 0: return 20;
    case 1: return 28;
    case 2: return 26;
    case 3: return 34;
    case 6: return 30;
    case 7: return 36;
    case 8: return 38;
    default: return 0;
  }
}

bool lasFormatAllowed(int version_minor, int point_format, std::string* why) {
  auto refuse = [&](std::string reason) {
    if (why) *why = std::move(reason);
    return false;
  };
  if (version_minor < 0 || version_minor > 4) {
    return refuse("LAS 1." + std::to_string(version_minor) + " does not exist (1.0 to 1.4)");
  }
  if (point_format == 4 || point_format == 5 || point_format == 9 || point_format == 10) {
    return refuse("point format " + std::to_string(point_format) + " carries waveforms, which are not supported");
  }
  if (lasStandardRecordLength(point_format) == 0) {
    return refuse("point format " + std::to_string(point_format) + " is not a LAS point format (0-10)");
  }
  if (point_format >= 6 && version_minor < 4) {
    return refuse("point format " + std::to_string(point_format) + " needs LAS 1.4 (not 1." +
                  std::to_string(version_minor) + ")");
  }
  return true;
}

std::vector<std::string> lasFieldNames(const LasHeader& header) {
  std::vector<std::string> names = {"x", "y", "z", "intensity", "return_number", "number_of_returns",
                                    "classification", "scan_angle", "user_data", "point_source_id"};
  if (header.hasGpsTime()) names.push_back("gps_time");
  if (header.hasRgb()) names.insert(names.end(), {"red", "green", "blue"});
  if (header.point_format == 8) names.push_back("nir");
  const std::size_t standard = lasStandardRecordLength(header.point_format);
  if (header.record_length > standard) {
    names.push_back("extra_bytes(" + std::to_string(header.record_length - standard) + ")");
  }
  return names;
}

namespace {

std::string fixedText(const unsigned char* p, std::size_t width) {
  std::string s(reinterpret_cast<const char*>(p), width);
  s = s.substr(0, s.find('\0'));
  while (!s.empty() && (s.back() == ' ')) s.pop_back();
  return s;
}

std::string printable(const unsigned char* p, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = p[i];
    if (c >= 32 && c < 127) {
      s += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    }
  }
  return s;
}

// The VLRs sit between the header block and the point data; each must end before the points.
void checkVlrs(const std::filesystem::path& file, std::ifstream& in, const LasHeader& h) {
  const std::uint64_t gap = h.offset_to_points - h.header_size;
  if (h.vlr_count > gap / las::kVlrHeaderSize) {
    failAtByte(file, las::kVlrCount,
               std::to_string(h.vlr_count) + " VLRs cannot fit in the " + std::to_string(gap) +
                   " bytes between the header and the point data");
  }
  std::uint64_t at = h.header_size;
  for (std::uint32_t i = 0; i < h.vlr_count; ++i) {
    if (at + las::kVlrHeaderSize > h.offset_to_points) {
      failAtByte(file, at, "VLR " + std::to_string(i + 1) + " of " + std::to_string(h.vlr_count) +
                               " starts past the point data offset " + std::to_string(h.offset_to_points));
    }
    unsigned char vlr[las::kVlrHeaderSize];
    in.seekg(static_cast<std::streamoff>(at));
    in.read(reinterpret_cast<char*>(vlr), sizeof vlr);
    if (!in) failAtByte(file, at, "cannot read VLR " + std::to_string(i + 1));
    at += las::kVlrHeaderSize + loadLittleEndian<std::uint16_t>(vlr + las::kVlrLengthInHeader);
    if (at > h.offset_to_points) {
      failAtByte(file, at, "VLR " + std::to_string(i + 1) + " of " + std::to_string(h.vlr_count) +
                               " runs past the point data offset " + std::to_string(h.offset_to_points));
    }
  }
}

}  // namespace

LasHeader readLasHeader(const std::filesystem::path& file) {
  const std::uint64_t size = fileSizeOrFail(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  unsigned char b[las::kHeaderSize14] = {};
  const std::size_t got = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof b));
  in.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(got));
  if (static_cast<std::size_t>(in.gcount()) != got) fail(file, "cannot read the LAS header");

  if (got < 4 || std::string(reinterpret_cast<const char*>(b), 4) != "LASF") {
    failAtByte(file, las::kSignature,
               "bad signature '" + printable(b, std::min<std::size_t>(got, 4)) + "', expected 'LASF': not a LAS file");
  }
  if (got < las::kHeaderSize12) {
    fail(file, "the file has " + std::to_string(size) + " bytes, fewer than the " +
                   std::to_string(las::kHeaderSize12) + "-byte LAS header (truncated?)");
  }
  LasHeader h;
  h.version_major = b[las::kVersionMajor];
  h.version_minor = b[las::kVersionMinor];
  if (h.version_major != 1 || h.version_minor > 4) {
    failAtByte(file, las::kVersionMajor, "unsupported LAS version " + std::to_string(h.version_major) + "." +
                                             std::to_string(h.version_minor) + " (1.0 to 1.4 are read)");
  }
  h.global_encoding = loadLittleEndian<std::uint16_t>(b + las::kGlobalEncoding);
  h.system_id = fixedText(b + las::kSystemId, 32);
  h.software = fixedText(b + las::kSoftware, 32);
  h.creation_day = loadLittleEndian<std::uint16_t>(b + las::kCreationDay);
  h.creation_year = loadLittleEndian<std::uint16_t>(b + las::kCreationYear);
  h.header_size = loadLittleEndian<std::uint16_t>(b + las::kHeaderSizeField);
  h.offset_to_points = loadLittleEndian<std::uint32_t>(b + las::kOffsetToPoints);
  h.vlr_count = loadLittleEndian<std::uint32_t>(b + las::kVlrCount);

  const std::size_t minimum_header = las::headerSizeForMinor(h.version_minor);
  if (h.header_size < minimum_header || h.header_size > size) {
    failAtByte(file, las::kHeaderSizeField,
               "header size " + std::to_string(h.header_size) + " is invalid for LAS 1." +
                   std::to_string(h.version_minor) + " (at least " + std::to_string(minimum_header) +
                   ", at most the file size " + std::to_string(size) + ")");
  }
  if (h.offset_to_points < h.header_size || h.offset_to_points > size) {
    failAtByte(file, las::kOffsetToPoints,
               "offset to point data " + std::to_string(h.offset_to_points) + " is outside the file (header " +
                   std::to_string(h.header_size) + " bytes, file " + std::to_string(size) + " bytes)");
  }

  const unsigned format_byte = b[las::kPointFormat];
  // LASzip marks compressed point data by setting bit 7 of the format id (old writers bit 6).
  h.compressed = (format_byte & 0xC0) != 0;
  h.point_format = static_cast<int>(format_byte & 0x3F);
  std::string why;
  if (!lasFormatAllowed(h.version_minor, h.point_format, &why)) failAtByte(file, las::kPointFormat, why);
  h.record_length = loadLittleEndian<std::uint16_t>(b + las::kRecordLength);
  const std::size_t standard = lasStandardRecordLength(h.point_format);
  if (h.record_length < standard) {
    failAtByte(file, las::kRecordLength,
               "point record length " + std::to_string(h.record_length) + " is smaller than the " +
                   std::to_string(standard) + " bytes of point format " + std::to_string(h.point_format));
  }

  const std::uint64_t legacy = loadLittleEndian<std::uint32_t>(b + las::kLegacyPointCount);
  for (int r = 0; r < 5; ++r) {
    h.points_by_return[static_cast<std::size_t>(r)] = loadLittleEndian<std::uint32_t>(b + las::kLegacyPointsByReturn + 4 * r);
  }
  if (h.version_minor >= 4) {
    const std::uint64_t count64 = loadLittleEndian<std::uint64_t>(b + las::kPointCount64);
    if (count64 != 0) {
      for (int r = 0; r < 15; ++r) {
        h.points_by_return[static_cast<std::size_t>(r)] = loadLittleEndian<std::uint64_t>(b + las::kPointsByReturn64 + 8 * r);
      }
    }
  }
  h.point_count = legacy;
  std::size_t count_field = las::kLegacyPointCount;
  if (h.version_minor >= 4) {
    const std::uint64_t count64 = loadLittleEndian<std::uint64_t>(b + las::kPointCount64);
    if (count64 != 0 && legacy != 0 && count64 != legacy) {
      failAtByte(file, las::kPointCount64,
                 "64-bit point count " + std::to_string(count64) + " disagrees with the legacy count " +
                     std::to_string(legacy));
    }
    if (count64 != 0) h.point_count = count64, count_field = las::kPointCount64;
  }

  for (int k = 0; k < 3; ++k) {
    h.scale[k] = loadLittleEndian<double>(b + las::kScale + 8 * k);
    h.offset[k] = loadLittleEndian<double>(b + las::kOffset + 8 * k);
    h.max[k] = loadLittleEndian<double>(b + las::kBounds + 16 * k);
    h.min[k] = loadLittleEndian<double>(b + las::kBounds + 16 * k + 8);
    if (!std::isfinite(h.scale[k]) || h.scale[k] == 0.0) {
      failAtByte(file, las::kScale + 8 * k, "scale factor " + std::to_string(h.scale[k]) + " is zero or not finite");
    }
    if (!std::isfinite(h.offset[k])) failAtByte(file, las::kOffset + 8 * k, "offset is not finite");
    if (!std::isfinite(h.max[k]) || !std::isfinite(h.min[k])) {
      failAtByte(file, las::kBounds + 16 * k, "bounds are not finite");
    }
  }

  checkVlrs(file, in, h);

  if (h.compressed) return h;  // the LAZ reader checks the count against its chunk table
  // Every record must be in the file. Where it is not, name the first record that is cut off.
  const std::uint64_t available = size - h.offset_to_points;
  const std::uint64_t whole = available / h.record_length;
  if (h.point_count > whole) {
    const std::uint64_t needed_hi = h.point_count > UINT64_MAX / h.record_length ? 0 : h.point_count * h.record_length;
    failAtByte(file, h.offset_to_points + whole * h.record_length,
               "the file ends inside or before point record " + std::to_string(whole + 1) + " of " +
                   std::to_string(h.point_count) + ": point count (header byte " + std::to_string(count_field) +
                   ") × record length " + std::to_string(h.record_length) + " needs " +
                   (needed_hi ? std::to_string(needed_hi) : std::string("more than 2^64")) + " bytes, only " +
                   std::to_string(available) + " follow the point data offset " +
                   std::to_string(h.offset_to_points) + " (count too large or file truncated)");
  }
  return h;
}

}  // namespace mapstation::io
