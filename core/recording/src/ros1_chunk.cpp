// Chunk decompression. The output grows as the stream produces it (never beyond the size the
// chunk header gives, plus one byte to notice a stream that says more), so a small damaged chunk
// claiming a large size costs no more memory than it really decompresses to.
#include "ros1_chunk.hpp"

#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <memory>

#include "ros1_records.hpp"

namespace mapstation::recording::detail::ros1 {
namespace {

constexpr std::size_t kFirstGuess = 64u << 10;

// Grows `out` for more output; false when it already holds one byte more than `expected`.
bool grow(std::vector<std::uint8_t>& out, std::size_t expected) {
  if (out.size() > expected) return false;
  out.resize(std::min(std::max(out.size() * 2, kFirstGuess), expected + 1));
  return true;
}

// The first size of the output buffer: what the chunk most likely needs, at most what it claims.
void prepare(std::vector<std::uint8_t>& out, std::size_t size, std::size_t expected) {
  const std::size_t guess = std::min(expected + 1, std::max(kFirstGuess, 4 * size));
  if (out.size() < guess) out.resize(guess);
}

[[noreturn]] void failSize(const char* codec, std::size_t got, std::size_t expected, bool more) {
  throw RecordError(std::string("the ") + codec + " chunk decompresses to " + (more ? "more than " : "") +
                    std::to_string(got) + " bytes, but its header says " + std::to_string(expected));
}

std::size_t bz2(const std::uint8_t* data, std::size_t size, std::size_t expected, std::vector<std::uint8_t>& out) {
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) throw RecordError("cannot start the bz2 decompressor");
  std::unique_ptr<bz_stream, void (*)(bz_stream*)> guard(&s, [](bz_stream* p) { BZ2_bzDecompressEnd(p); });
  prepare(out, size, expected);
  std::size_t produced = 0;
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(data));
  s.avail_in = static_cast<unsigned>(size);
  for (;;) {
    s.next_out = reinterpret_cast<char*>(out.data() + produced);
    s.avail_out = static_cast<unsigned>(out.size() - produced);
    const int rc = BZ2_bzDecompress(&s);
    produced = out.size() - s.avail_out;
    if (rc == BZ_STREAM_END) break;
    if (rc != BZ_OK) throw RecordError("the bz2 chunk data is corrupt (libbz2 error " + std::to_string(rc) + ")");
    if (s.avail_out == 0) {
      if (!grow(out, expected)) failSize("bz2", produced, expected, true);
    } else if (s.avail_in == 0) {
      throw RecordError("the bz2 chunk data ends before its stream does (" + std::to_string(produced) +
                        " bytes decompressed)");
    }
  }
  if (produced != expected) failSize("bz2", produced, expected, produced > expected);
  return produced;
}

std::size_t lz4(const std::uint8_t* data, std::size_t size, std::size_t expected, std::vector<std::uint8_t>& out) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    throw RecordError("cannot start the LZ4 decompressor");
  }
  std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> guard(ctx, LZ4F_freeDecompressionContext);
  prepare(out, size, expected);
  std::size_t produced = 0, consumed = 0;
  bool frame_open = false;
  while (consumed < size || frame_open) {
    std::size_t dst = out.size() - produced, src = size - consumed;
    const std::size_t hint = LZ4F_decompress(ctx, out.data() + produced, &dst, data + consumed, &src, nullptr);
    if (LZ4F_isError(hint)) throw RecordError(std::string("the lz4 chunk data is corrupt: ") + LZ4F_getErrorName(hint));
    produced += dst;
    consumed += src;
    frame_open = hint != 0;
    if (!frame_open) continue;  // a frame ended; another may follow
    if (produced == out.size()) {
      if (!grow(out, expected)) failSize("lz4", produced, expected, true);
    } else if (consumed == size && dst == 0) {
      throw RecordError("the lz4 chunk data ends inside its frame (" + std::to_string(produced) +
                        " bytes decompressed)");
    }
  }
  if (produced != expected) failSize("lz4", produced, expected, produced > expected);
  return produced;
}

}  // namespace

std::size_t decompressChunk(const std::string& compression, const std::uint8_t* data, std::size_t size,
                            std::size_t uncompressed_size, std::vector<std::uint8_t>& out) {
  if (uncompressed_size > kMaxChunkBytes) {
    throw RecordError("the chunk says it holds " + std::to_string(uncompressed_size) + " bytes, more than the " +
                      std::to_string(kMaxChunkBytes >> 20) + " MiB MapStation reads in one chunk");
  }
  if (compression == "bz2") return bz2(data, size, uncompressed_size, out);
  if (compression == "lz4") return lz4(data, size, uncompressed_size, out);
  throw RecordError("the chunk uses compression '" + compression + "' (none, bz2 or lz4 expected)");
}

}  // namespace mapstation::recording::detail::ros1
