// Decompressing an MCAP chunk's records (zstd or lz4), with limits that make a chunk lying about
// its sizes fail before it costs memory.
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <limits>
#include <memory>

#include "mcap_fields.hpp"

namespace mapstation::recording::mcap::detail {

// The most a compressed size can expand to: zstd's densest block (a 4-byte RLE block) gives
// 128 KiB, LZ4's densest sequence about 255 bytes per byte.
std::uint64_t expansionLimit(const std::string& compression, std::uint64_t compressed) {
  const std::uint64_t slack = 1u << 20;
  if (compression == "zstd") return compressed > (std::numeric_limits<std::uint64_t>::max() >> 16) ? compressed : compressed * 32768 + slack;
  if (compression == "lz4") return compressed * 256 + slack;
  return compressed;
}

// Decompresses into uncompressed_, which grows with the output (first about 4x the compressed
// bytes, then doubling, never past the declared size + 1 byte to notice more), so a small
// chunk claiming a large size costs no more memory than it really decompresses to.
const std::vector<std::uint8_t>& decompressChunk(const Fields& ff, const Chunk& c, const std::vector<std::uint8_t>& compressed_,
                                               std::vector<std::uint8_t>& uncompressed_) {
  if (c.compression.empty()) return compressed_;
  const std::size_t expected = static_cast<std::size_t>(c.uncompressed_size);
  const std::size_t first = std::min(expected + 1, std::max<std::size_t>(std::size_t(64) << 10, 4 * compressed_.size()));
  if (uncompressed_.size() < first) uncompressed_.resize(first);
  auto grow = [&] {
    if (uncompressed_.size() > expected) return false;
    uncompressed_.resize(std::min(uncompressed_.size() * 2, expected + 1));
    return true;
  };
  std::size_t out_pos = 0;
  if (c.compression == "zstd") {
    const unsigned long long frames = ZSTD_getFrameContentSize(compressed_.data(), compressed_.size());
    if (frames == ZSTD_CONTENTSIZE_ERROR) ff.fail("the chunk's records do not start with a zstd frame");
    if (frames != ZSTD_CONTENTSIZE_UNKNOWN && frames > c.uncompressed_size) {
      ff.fail("the zstd frame says it holds " + num(frames) + " bytes, not the declared " + num(c.uncompressed_size));
    }
    std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> ds(ZSTD_createDStream(), &ZSTD_freeDStream);
    if (!ds) ff.fail("cannot create a zstd decompressor");
    ZSTD_inBuffer in{compressed_.data(), compressed_.size(), 0};
    std::size_t last = 1;
    while (true) {
      ZSTD_outBuffer out{uncompressed_.data(), uncompressed_.size(), out_pos};
      last = ZSTD_decompressStream(ds.get(), &out, &in);
      if (ZSTD_isError(last)) ff.fail(std::string("zstd decompression failed: ") + ZSTD_getErrorName(last));
      out_pos = out.pos;
      if (out_pos == uncompressed_.size()) {
        if (!grow()) ff.fail("zstd records decompress to more than the declared " + num(c.uncompressed_size) + " bytes");
        continue;
      }
      if (in.pos == in.size) break;  // all input consumed and the output not full: done
    }
    if (last != 0) ff.fail("zstd frame is cut off");
    if (out_pos != expected) {
      ff.fail("zstd records decompress to " + num(out_pos) + " bytes, not the declared " + num(c.uncompressed_size));
    }
    uncompressed_.resize(expected);
    return uncompressed_;
  }
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) ff.fail("cannot create an LZ4 decompressor");
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(dctx, &LZ4F_freeDecompressionContext);
  std::size_t in_pos = 0;
  while (true) {
    std::size_t in_size = compressed_.size() - in_pos, out_size = uncompressed_.size() - out_pos;
    const std::size_t hint = LZ4F_decompress(dctx, uncompressed_.data() + out_pos, &out_size, compressed_.data() + in_pos, &in_size, nullptr);
    if (LZ4F_isError(hint)) ff.fail(std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint));
    in_pos += in_size;
    out_pos += out_size;
    if (hint == 0) break;  // frame complete
    if (out_pos == uncompressed_.size()) {
      if (!grow()) ff.fail("lz4 records decompress to more than the declared " + num(c.uncompressed_size) + " bytes");
    } else if (in_pos == compressed_.size() && out_size == 0) {
      ff.fail("lz4 frame is cut off");
    }
  }
  if (out_pos != expected) {
    ff.fail("lz4 records decompress to " + num(out_pos) + " bytes, not the declared " + num(c.uncompressed_size));
  }
  uncompressed_.resize(expected);
  return uncompressed_;
}

}  // namespace mapstation::recording::mcap::detail
