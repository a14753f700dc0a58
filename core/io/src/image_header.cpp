#include "image_header.hpp"

#include <cctype>
#include <fstream>
#include <string>

#include "mapstation/io/error.hpp"

namespace mapstation::io::detail {
namespace {

constexpr std::uint64_t kDeflateMaxRatio = 1032;

std::string sizeText(std::uint64_t w, std::uint64_t h) { return std::to_string(w) + " × " + std::to_string(h); }

void checkPixelCount(const std::filesystem::path& image, std::uint64_t w, std::uint64_t h) {
  if (w == 0 || h == 0) fail(image, "the image header claims an empty image (" + sizeText(w, h) + ")");
  if (w > kMaxGridImagePixels || h > kMaxGridImagePixels || w * h > kMaxGridImagePixels) {
    fail(image, "the image header claims " + sizeText(w, h) + " pixels, more than the " +
                    std::to_string(kMaxGridImagePixels) + " a grid map may have");
  }
}

// Netpbm: magic, then width, height and (except P1/P4) maxval as decimal numbers separated by
// whitespace and '#' comments; one whitespace byte ends the header of the raw forms.
struct NetpbmReader {
  const std::string& head;
  std::size_t pos = 2;
  bool number(std::uint64_t& out) {
    for (;;) {
      while (pos < head.size() && std::isspace(static_cast<unsigned char>(head[pos]))) ++pos;
      if (pos < head.size() && head[pos] == '#') {
        while (pos < head.size() && head[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    if (pos >= head.size() || !std::isdigit(static_cast<unsigned char>(head[pos]))) return false;
    out = 0;
    while (pos < head.size() && std::isdigit(static_cast<unsigned char>(head[pos]))) {
      if (out > (std::uint64_t(1) << 40)) return false;  // absurd; reported as malformed
      out = out * 10 + static_cast<std::uint64_t>(head[pos++] - '0');
    }
    return true;
  }
};

void checkNetpbm(const std::filesystem::path& image, const std::string& head, std::uint64_t file_bytes) {
  const char kind = head[1];
  const bool bitmap = kind == '1' || kind == '4';  // PBM: no maxval, one bit a pixel when raw
  const std::uint64_t channels = (kind == '3' || kind == '6') ? 3 : 1;
  NetpbmReader r{head};
  std::uint64_t w = 0, h = 0, maxval = 1;
  if (!r.number(w) || !r.number(h) || (!bitmap && !r.number(maxval))) {
    fail(image, std::string("malformed P") + kind + " header (expected width, height" + (bitmap ? ")" : " and maxval)"));
  }
  if (maxval == 0 || maxval > 65535) fail(image, "maxval " + std::to_string(maxval) + " is outside 1..65535");
  checkPixelCount(image, w, h);
  const std::uint64_t values = w * h * channels;
  const std::uint64_t data_start = r.pos + 1;  // the single whitespace byte after the header
  const std::uint64_t available = file_bytes > data_start ? file_bytes - data_start : 0;
  if (kind == '4') {
    const std::uint64_t bytes = (w + 7) / 8 * h;
    if (bytes > available) {
      fail(image, "the header claims " + sizeText(w, h) + " pixels (" + std::to_string(bytes) +
                      " bytes) but only " + std::to_string(available) + " bytes follow it");
    }
  } else if (kind == '1') {
    if (values > available) {  // P1 digits need not be separated: at least a byte a pixel
      fail(image, "the header claims " + sizeText(w, h) + " pixels but the file holds at most " +
                      std::to_string(available) + " values");
    }
  } else if (kind == '5' || kind == '6') {
    const std::uint64_t bytes = values * (maxval > 255 ? 2 : 1);
    if (bytes > available) {
      fail(image, "the header claims " + sizeText(w, h) + " pixels (" + std::to_string(bytes) +
                      " bytes) but only " + std::to_string(available) + " bytes follow it");
    }
  } else if (values > (available + 1) / 2) {  // each ASCII value is a digit and a separator
    fail(image, "the header claims " + sizeText(w, h) + " pixels but the file holds at most " +
                    std::to_string((available + 1) / 2) + " values");
  }
}

std::uint64_t bigEndian32(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(s[at + i]);
  return v;
}

void checkPng(const std::filesystem::path& image, const std::string& head, std::uint64_t file_bytes) {
  if (head.size() < 33 || head.compare(12, 4, "IHDR") != 0) fail(image, "PNG without an IHDR header chunk");
  const std::uint64_t w = bigEndian32(head, 16), h = bigEndian32(head, 20);
  const unsigned bit_depth = static_cast<unsigned char>(head[24]), colour = static_cast<unsigned char>(head[25]);
  checkPixelCount(image, w, h);
  const unsigned channels = colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 1;
  const std::uint64_t row_bytes = 1 + (w * channels * (bit_depth == 0 ? 8 : bit_depth) + 7) / 8;
  const std::uint64_t raw = row_bytes * h;
  if (raw > file_bytes * kDeflateMaxRatio) {
    fail(image, "the PNG header claims " + sizeText(w, h) + " pixels (" + std::to_string(raw) +
                    " bytes) but " + std::to_string(file_bytes) + " compressed bytes cannot hold them");
  }
}

}  // namespace

void checkGridImageHeader(const std::filesystem::path& image) {
  const std::uint64_t file_bytes = fileSizeOrFail(image);
  std::ifstream in(image, std::ios::binary);
  if (!in) fail(image, "cannot open for reading");
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.size() >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6') {
    checkNetpbm(image, head, file_bytes);
  } else if (head.size() >= 8 && head.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    checkPng(image, head, file_bytes);
  }
}

}  // namespace mapstation::io::detail
