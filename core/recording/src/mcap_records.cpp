// MCAP records (see mcap_records.hpp), following the MCAP specification: little-endian integers,
// strings and maps with a uint32 byte length, records as <opcode><uint64 length><content>.
// This file reads the data section in order (readRecords); the records' fields are parsed by
// mcap_record_parsers.cpp, the file's end and summary by mcap_summary.cpp.
#include <cstring>

#include "mcap_fields.hpp"

namespace mapstation::recording::mcap {
namespace {
using namespace detail;

// Sequential reading with a running CRC of everything read (for DataEnd's data section CRC).
class Stream {
 public:
  Stream(Source& s, bool crc) : s_(s), crc_on_(crc) {}
  std::uint64_t pos() const { return pos_; }
  std::uint32_t crc() const { return crc_; }
  bool crcOn() const { return crc_on_; }
  void crcOff() { crc_on_ = false; }
  void take(void* out, std::size_t n) {
    s_.read(pos_, out, n);
    if (crc_on_) crc_ = crc32(static_cast<const std::uint8_t*>(out), n, crc_);
    pos_ += n;
  }
  void skip(std::uint64_t n) {
    if (crc_on_) {
      std::vector<std::uint8_t> block(static_cast<std::size_t>(std::min<std::uint64_t>(n, 1 << 16)));
      while (n > 0) {
        const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, block.size()));
        take(block.data(), k);
        n -= k;
      }
    } else {
      pos_ += n;
    }
  }

 private:
  Source& s_;
  std::uint64_t pos_ = 0;
  std::uint32_t crc_ = 0;
  bool crc_on_;
};

class Reader {
 public:
  Reader(Source& s, Visitor& v, const ReadOptions& o) : s_(s), v_(v), o_(o), in_(s, o.check_data_section_crc) {}

  bool run() {
    Footer footer;
    // A cut-off file (read_cut_off_file) ends where its bytes end, without footer or closing magic.
    const bool cut = o_.read_cut_off_file && !hasIntactEnd(s_);
    std::uint8_t magic[8];
    if (cut) {
      if (s_.size() < 8) io::failAtByte(s_.name(), 0, "is too short for an MCAP file (" + num(s_.size()) + " bytes)");
      s_.read(0, magic, 8);
      if (std::memcmp(magic, kMagic, 8) != 0) io::failAtByte(s_.name(), 0, "does not start with the MCAP magic");
    }
    const std::uint64_t footer_at = cut ? s_.size() : checkEnds(s_, footer);
    in_.take(magic, 8);
    bool first = true, data_end = false;
    std::uint64_t summary_first = 0, offsets_first = 0;
    while (true) {
      const std::uint64_t at = in_.pos();
      const std::uint32_t crc_before = in_.crc();
      if (cut && footer_at - at < kRecordPrefix) {
        v_.cutOff(at, at == footer_at ? "" : "record");
        return true;
      }
      if (at > footer_at || (at != footer_at && footer_at - at < kRecordPrefix)) {
        fail(at, "a record is cut off by the footer (corrupt lengths)");
      }
      std::uint8_t prefix[kRecordPrefix];
      in_.take(prefix, kRecordPrefix);
      const std::uint8_t opcode = prefix[0];
      const std::uint64_t length = readU64(prefix + 1);
      if (cut && (opcode == kFooter || length > footer_at - at - kRecordPrefix)) {
        v_.cutOff(at, opcodeName(opcode));
        return true;
      }
      if (at == footer_at) {
        if (opcode != kFooter) fail(at, "expected the Footer record here");
        if (!data_end) fail(at, "no DataEnd record before the Footer (the data section must end with one)");
        v_.footer(footer, at);
        {
          if (footer.summary_start != summary_first) {
            fail(at, "Footer record: summary_start " + num(footer.summary_start) + " but the summary section starts at " + num(summary_first));
          }
          if (footer.summary_offset_start != offsets_first) {
            fail(at, "Footer record: summary_offset_start " + num(footer.summary_offset_start) +
                         " but the summary offset section starts at " + num(offsets_first));
          }
        }
        checkSummaryCrc(s_, footer, footer_at, o_);
        return true;
      }
      if (length > footer_at - at - kRecordPrefix) {
        fail(at, std::string(opcodeName(opcode)) + " record (opcode " + num(opcode) + ") declares " + num(length) +
                     " bytes, running past the end of the records at byte " + num(footer_at) + " (truncated or corrupt)");
      }
      if (opcode == 0) fail(at, "opcode 0 is not a valid record (corrupt file)");
      if (first && opcode != kHeader) fail(at, "the first record is not a Header (opcode " + num(opcode) + ")");
      first = false;
      if (data_end) {
        if (opcode == kSummaryOffset) {
          if (offsets_first == 0) offsets_first = at;
        } else if (summary_first == 0) {
          summary_first = at;
        }
      }
      switch (opcode) {
        case kFooter: fail(at, "a Footer record before the end of the file");
        case kChunk:
          if (!chunk(at, length)) return false;
          break;
        case kAttachment: attachment(at, length); break;
        case kDataEnd: {
          auto buf = content(at, opcode, length);
          Fields f(s_, at, opcode, buf.data(), buf.size());
          DataEnd d;
          d.data_section_crc = f.integer<std::uint32_t>("data_section_crc");
          if (in_.crcOn() && d.data_section_crc != 0 && d.data_section_crc != crc_before) {
            f.fail("data section CRC mismatch (stored " + num(d.data_section_crc) + ", computed " + num(crc_before) + ")");
          }
          in_.crcOff();
          data_end = true;
          v_.dataEnd(d, at);
          break;
        }
        default:
          if (!isKnown(opcode)) {
            in_.skip(length);
            break;
          }
          auto buf = content(at, opcode, length);
          Fields f(s_, at, opcode, buf.data(), buf.size());
          if (!dispatch(f, opcode, v_, at)) return false;
      }
    }
  }

 private:
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) { io::failAtByte(s_.name(), at, what); }

  std::vector<std::uint8_t> content(std::uint64_t at, std::uint8_t opcode, std::uint64_t length) {
    if (length > o_.max_record_bytes) {
      fail(at, std::string(opcodeName(opcode)) + " record of " + num(length) + " bytes is larger than the limit of " +
                   num(o_.max_record_bytes));
    }
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(length));
    in_.take(buf.data(), buf.size());
    return buf;
  }

  void attachment(std::uint64_t at, std::uint64_t length) {
    if (!v_.wantsAttachmentData() && !in_.crcOn()) {
      in_.skip(length);
      return;
    }
    auto buf = content(at, kAttachment, length);
    Fields f(s_, at, kAttachment, buf.data(), buf.size());
    v_.attachment(parseAttachment(f, buf.data(), v_.wantsAttachmentData()), at);
  }

  bool chunk(std::uint64_t at, std::uint64_t length) {
    constexpr std::uint64_t kFixed = 8 + 8 + 8 + 4 + 4;
    if (length < kFixed + 8) fail(at, "Chunk record of " + num(length) + " bytes is too short");
    std::uint8_t fixed[kFixed];
    in_.take(fixed, kFixed);
    Fields ff(s_, at, kChunk, fixed, kFixed);
    Chunk c;
    ff.read("message_start_time", c.message_start_time).read("message_end_time", c.message_end_time);
    ff.read("uncompressed_size", c.uncompressed_size).read("uncompressed_crc", c.uncompressed_crc);
    const auto name_size = ff.integer<std::uint32_t>("compression");
    std::uint64_t used = kFixed;
    if (name_size > length - used - 8) ff.fail("field 'compression' of " + num(name_size) + " bytes runs past the record");
    c.compression.resize(name_size);
    in_.take(c.compression.data(), name_size);
    used += name_size;
    std::uint8_t size_bytes[8];
    in_.take(size_bytes, 8);
    used += 8;
    c.records_size = readU64(size_bytes);
    if (c.records_size > length - used) {
      ff.fail("field 'records' declares " + num(c.records_size) + " bytes but only " + num(length - used) + " are left in the record");
    }
    const std::uint64_t padding = length - used - c.records_size;
    if (!v_.chunk(c, at)) {
      in_.crcOff();
      in_.skip(c.records_size + padding);
      return true;
    }
    if (c.compression != "" && c.compression != "zstd" && c.compression != "lz4") {
      ff.fail("compression '" + c.compression + "' is not supported (MCAP readers know none, zstd and lz4)");
    }
    if (c.records_size > o_.max_chunk_bytes || c.uncompressed_size > o_.max_chunk_bytes) {
      ff.fail("chunk of " + num(c.records_size) + " compressed / " + num(c.uncompressed_size) +
              " uncompressed bytes is larger than the limit of " + num(o_.max_chunk_bytes));
    }
    if (c.compression.empty() && c.uncompressed_size != c.records_size) {
      ff.fail("uncompressed chunk declares uncompressed_size " + num(c.uncompressed_size) + " but holds " + num(c.records_size) + " bytes");
    }
    if (c.uncompressed_size > expansionLimit(c.compression, c.records_size)) {
      ff.fail("uncompressed_size " + num(c.uncompressed_size) + " is more than " + c.compression + " can expand " +
              num(c.records_size) + " bytes to");
    }
    compressed_.resize(static_cast<std::size_t>(c.records_size));
    in_.take(compressed_.data(), compressed_.size());
    const std::vector<std::uint8_t>& records = decompressChunk(ff, c, compressed_, uncompressed_);
    if (c.uncompressed_crc != 0) {
      const std::uint32_t actual = crc32(records.data(), static_cast<std::size_t>(c.uncompressed_size));
      if (actual != c.uncompressed_crc) {
        ff.fail("CRC mismatch of the uncompressed records (stored " + num(c.uncompressed_crc) + ", computed " + num(actual) + ")");
      }
    }
    const std::size_t n = static_cast<std::size_t>(c.uncompressed_size);
    std::size_t i = 0;
    while (i < n) {
      if (n - i < kRecordPrefix) ff.fail("a record inside the chunk is cut off at offset " + num(i) + " of its records");
      const std::uint8_t opcode = records[i];
      const std::uint64_t len = readU64(records.data() + i + 1);
      if (len > n - i - kRecordPrefix) {
        ff.fail(std::string(opcodeName(opcode)) + " record at offset " + num(i) + " of the chunk's records declares " + num(len) +
                " bytes, past the chunk's end");
      }
      if (opcode == 0) ff.fail("opcode 0 at offset " + num(i) + " of the chunk's records (corrupt chunk)");
      if (opcode == kSchema || opcode == kChannel || opcode == kMessage) {
        Fields f(s_, at, opcode, records.data() + i + kRecordPrefix, static_cast<std::size_t>(len));
        if (!dispatch(f, opcode, v_, at)) return false;
      } else if (isKnown(opcode)) {
        ff.fail(std::string("a ") + opcodeName(opcode) + " record inside the chunk (offset " + num(i) + "); chunks hold only Schema, Channel and Message records");
      }
      i += static_cast<std::size_t>(kRecordPrefix + len);
    }
    in_.skip(padding);
    v_.chunkEnd(at);
    return true;
  }

  Source& s_;
  Visitor& v_;
  const ReadOptions& o_;
  Stream in_;
  std::vector<std::uint8_t> compressed_, uncompressed_;
};

}  // namespace

bool readRecords(Source& source, Visitor& visitor, const ReadOptions& options) {
  Reader reader(source, visitor, options);
  return reader.run();
}

}  // namespace mapstation::recording::mcap
