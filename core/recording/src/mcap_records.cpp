// MCAP records (see mcap_records.hpp), following the MCAP specification: little-endian integers,
// strings and maps with a uint32 byte length, records as <opcode><uint64 length><content>.
#include "mcap_records.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <memory>

#include "mapstation/io/error.hpp"

namespace mapstation::recording::mcap {
namespace {

std::string num(std::uint64_t v) { return std::to_string(v); }

// The fields of one record held in memory; every read is checked against what is left, and a
// failure names the record and where it starts in the file.
class Fields {
 public:
  Fields(const Source& source, std::uint64_t at, std::uint8_t opcode, const std::uint8_t* data, std::size_t size)
      : source_(source), at_(at), opcode_(opcode), p_(data), end_(data + size) {}

  [[noreturn]] void fail(const std::string& what) const {
    io::failAtByte(source_.name(), at_, std::string(opcodeName(opcode_)) + " record: " + what);
  }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* here() const { return p_; }

  template <typename T>
  T integer(const char* field) {
    need(sizeof(T), field);
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>(v | (static_cast<std::uint64_t>(p_[i]) << (8 * i)));
    p_ += sizeof(T);
    return v;
  }
  std::string string(const char* field) {
    const std::size_t n = length32(field);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  std::vector<std::uint8_t> bytes(std::uint64_t n, const char* field) {
    need(n, field);
    std::vector<std::uint8_t> b(p_, p_ + n);
    p_ += n;
    return b;
  }
  StringMap stringMap(const char* field) {
    Fields inner = sub(length32(field));
    StringMap m;
    while (inner.left() > 0) {
      std::string key = inner.string(field);
      m[std::move(key)] = inner.string(field);
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> idMap(const char* field) {
    Fields inner = sub(length32(field));
    std::map<std::uint16_t, std::uint64_t> m;
    while (inner.left() > 0) {
      const auto key = inner.integer<std::uint16_t>(field);
      m[key] = inner.integer<std::uint64_t>(field);
    }
    return m;
  }
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pairs(const char* field) {
    const std::size_t n = length32(field);
    if (n % 16 != 0) fail("field '" + std::string(field) + "' holds " + num(n) + " bytes, not a whole number of 16-byte entries");
    Fields inner = sub(n);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> v;
    v.reserve(n / 16);
    while (inner.left() > 0) {
      const auto a = inner.integer<std::uint64_t>(field);
      v.emplace_back(a, inner.integer<std::uint64_t>(field));
    }
    return v;
  }

 private:
  void need(std::uint64_t n, const char* field) const {
    if (n > left()) {
      fail("field '" + std::string(field) + "' needs " + num(n) + " bytes but only " + num(left()) +
           " are left in the record");
    }
  }
  std::size_t length32(const char* field) {
    const auto n = integer<std::uint32_t>(field);
    need(n, field);
    return n;
  }
  Fields sub(std::size_t n) {
    Fields inner(source_, at_, opcode_, p_, n);
    p_ += n;
    return inner;
  }

  const Source& source_;
  std::uint64_t at_;
  std::uint8_t opcode_;
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

Header parseHeader(Fields& f) {
  Header h;
  h.profile = f.string("profile");
  h.library = f.string("library");
  return h;
}
Footer parseFooter(Fields& f) {
  Footer r;
  r.summary_start = f.integer<std::uint64_t>("summary_start");
  r.summary_offset_start = f.integer<std::uint64_t>("summary_offset_start");
  r.summary_crc = f.integer<std::uint32_t>("summary_crc");
  return r;
}
Schema parseSchema(Fields& f) {
  Schema s;
  s.id = f.integer<std::uint16_t>("id");
  s.name = f.string("name");
  s.encoding = f.string("encoding");
  s.data = f.bytes(f.integer<std::uint32_t>("data"), "data");
  return s;
}
Channel parseChannel(Fields& f) {
  Channel c;
  c.id = f.integer<std::uint16_t>("id");
  c.schema_id = f.integer<std::uint16_t>("schema_id");
  c.topic = f.string("topic");
  c.message_encoding = f.string("message_encoding");
  c.metadata = f.stringMap("metadata");
  return c;
}
Message parseMessage(Fields& f) {
  Message m;
  m.channel_id = f.integer<std::uint16_t>("channel_id");
  m.sequence = f.integer<std::uint32_t>("sequence");
  m.log_time = f.integer<std::uint64_t>("log_time");
  m.publish_time = f.integer<std::uint64_t>("publish_time");
  m.data = f.here();
  m.size = f.left();
  return m;
}
MessageIndex parseMessageIndex(Fields& f) {
  MessageIndex m;
  m.channel_id = f.integer<std::uint16_t>("channel_id");
  m.records = f.pairs("records");
  return m;
}
ChunkIndex parseChunkIndex(Fields& f) {
  ChunkIndex c;
  c.message_start_time = f.integer<std::uint64_t>("message_start_time");
  c.message_end_time = f.integer<std::uint64_t>("message_end_time");
  c.chunk_start_offset = f.integer<std::uint64_t>("chunk_start_offset");
  c.chunk_length = f.integer<std::uint64_t>("chunk_length");
  c.message_index_offsets = f.idMap("message_index_offsets");
  c.message_index_length = f.integer<std::uint64_t>("message_index_length");
  c.compression = f.string("compression");
  c.compressed_size = f.integer<std::uint64_t>("compressed_size");
  c.uncompressed_size = f.integer<std::uint64_t>("uncompressed_size");
  return c;
}
AttachmentIndex parseAttachmentIndex(Fields& f) {
  AttachmentIndex a;
  a.offset = f.integer<std::uint64_t>("offset");
  a.length = f.integer<std::uint64_t>("length");
  a.log_time = f.integer<std::uint64_t>("log_time");
  a.create_time = f.integer<std::uint64_t>("create_time");
  a.data_size = f.integer<std::uint64_t>("data_size");
  a.name = f.string("name");
  a.media_type = f.string("media_type");
  return a;
}
Statistics parseStatistics(Fields& f) {
  Statistics s;
  s.message_count = f.integer<std::uint64_t>("message_count");
  s.schema_count = f.integer<std::uint16_t>("schema_count");
  s.channel_count = f.integer<std::uint32_t>("channel_count");
  s.attachment_count = f.integer<std::uint32_t>("attachment_count");
  s.metadata_count = f.integer<std::uint32_t>("metadata_count");
  s.chunk_count = f.integer<std::uint32_t>("chunk_count");
  s.message_start_time = f.integer<std::uint64_t>("message_start_time");
  s.message_end_time = f.integer<std::uint64_t>("message_end_time");
  s.channel_message_counts = f.idMap("channel_message_counts");
  return s;
}
Metadata parseMetadata(Fields& f) {
  Metadata m;
  m.name = f.string("name");
  m.metadata = f.stringMap("metadata");
  return m;
}
MetadataIndex parseMetadataIndex(Fields& f) {
  MetadataIndex m;
  m.offset = f.integer<std::uint64_t>("offset");
  m.length = f.integer<std::uint64_t>("length");
  m.name = f.string("name");
  return m;
}
SummaryOffset parseSummaryOffset(Fields& f) {
  SummaryOffset s;
  s.group_opcode = f.integer<std::uint8_t>("group_opcode");
  s.group_start = f.integer<std::uint64_t>("group_start");
  s.group_length = f.integer<std::uint64_t>("group_length");
  return s;
}
// The CRC covers every field before it; `data_size` is the attachment's data length.
Attachment parseAttachment(Fields& f, const std::uint8_t* record_start, bool keep_data) {
  Attachment a;
  a.log_time = f.integer<std::uint64_t>("log_time");
  a.create_time = f.integer<std::uint64_t>("create_time");
  a.name = f.string("name");
  a.media_type = f.string("media_type");
  a.data_size = f.integer<std::uint64_t>("data");
  if (a.data_size > f.left()) {
    f.fail("field 'data' needs " + num(a.data_size) + " bytes but only " + num(f.left()) + " are left in the record");
  }
  a.data = f.bytes(a.data_size, "data");
  const std::size_t covered = static_cast<std::size_t>(f.here() - record_start);
  a.crc = f.integer<std::uint32_t>("crc");
  if (a.crc != 0) {
    const std::uint32_t actual = crc32(record_start, covered);
    if (actual != a.crc) f.fail("CRC mismatch (stored " + num(a.crc) + ", computed " + num(actual) + ")");
  }
  if (!keep_data) a.data.clear();
  return a;
}

// Dispatches a record held in memory to the visitor; false when a message visit stopped.
// Chunk, Attachment, Footer and DataEnd are handled by the caller.
bool dispatch(Fields& f, std::uint8_t opcode, Visitor& v, std::uint64_t at) {
  switch (opcode) {
    case kHeader: v.header(parseHeader(f), at); break;
    case kSchema: v.schema(parseSchema(f), at); break;
    case kChannel: v.channel(parseChannel(f), at); break;
    case kMessage: return v.message(parseMessage(f), at);
    case kMessageIndex: v.messageIndex(parseMessageIndex(f), at); break;
    case kChunkIndex: v.chunkIndex(parseChunkIndex(f), at); break;
    case kAttachmentIndex: v.attachmentIndex(parseAttachmentIndex(f), at); break;
    case kStatistics: v.statistics(parseStatistics(f), at); break;
    case kMetadata: v.metadata(parseMetadata(f), at); break;
    case kMetadataIndex: v.metadataIndex(parseMetadataIndex(f), at); break;
    case kSummaryOffset: v.summaryOffset(parseSummaryOffset(f), at); break;
    default: break;  // unknown opcodes are skipped
  }
  return true;
}

bool isKnown(std::uint8_t opcode) { return opcode >= kHeader && opcode <= kDataEnd; }

// The most a compressed size can expand to: zstd's densest block (a 4-byte RLE block) gives
// 128 KiB, LZ4's densest sequence about 255 bytes per byte.
std::uint64_t expansionLimit(const std::string& compression, std::uint64_t compressed) {
  const std::uint64_t slack = 1u << 20;
  if (compression == "zstd") return compressed > (std::numeric_limits<std::uint64_t>::max() >> 16) ? compressed : compressed * 32768 + slack;
  if (compression == "lz4") return compressed * 256 + slack;
  return compressed;
}

void readExactly(Source& s, std::uint64_t offset, void* out, std::size_t n) { s.read(offset, out, n); }

std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Both magics and the footer; returns the footer's offset.
std::uint64_t checkEnds(Source& s, Footer& footer) {
  const std::uint64_t size = s.size();
  std::array<std::uint8_t, 8> magic{};
  if (size < 8) io::failAtByte(s.name(), 0, "is too short for an MCAP file (" + num(size) + " bytes)");
  readExactly(s, 0, magic.data(), 8);
  if (std::memcmp(magic.data(), kMagic, 8) != 0) io::failAtByte(s.name(), 0, "does not start with the MCAP magic");
  const std::uint64_t minimum = 8 + kRecordPrefix + 8 + kRecordPrefix + kFooterContent + 8;
  if (size < minimum) {
    io::failAtByte(s.name(), size, "ends after " + num(size) + " bytes, too short to hold the MCAP header, footer and closing magic (truncated?)");
  }
  readExactly(s, size - 8, magic.data(), 8);
  if (std::memcmp(magic.data(), kMagic, 8) != 0) {
    io::failAtByte(s.name(), size, "does not end with the MCAP magic: the file is truncated (or the recorder did not close it)");
  }
  const std::uint64_t at = size - 8 - kRecordPrefix - kFooterContent;
  std::array<std::uint8_t, kRecordPrefix + kFooterContent> rec{};
  readExactly(s, at, rec.data(), rec.size());
  if (rec[0] != kFooter || readU64(rec.data() + 1) != kFooterContent) {
    io::failAtByte(s.name(), at, "no Footer record before the closing magic (truncated or corrupt)");
  }
  Fields f(s, at, kFooter, rec.data() + kRecordPrefix, kFooterContent);
  footer = parseFooter(f);
  if (footer.summary_start != 0 && (footer.summary_start < 8 + kRecordPrefix || footer.summary_start > at)) {
    f.fail("summary_start " + num(footer.summary_start) + " is outside the file's records");
  }
  if (footer.summary_offset_start != 0 &&
      (footer.summary_offset_start < std::max<std::uint64_t>(footer.summary_start, 8 + kRecordPrefix) || footer.summary_offset_start > at)) {
    f.fail("summary_offset_start " + num(footer.summary_offset_start) + " is outside the summary");
  }
  return at;
}

// The summary CRC: every byte from the summary's start (the footer's when there is none) through
// the footer's summary_offset_start field.
void checkSummaryCrc(Source& s, const Footer& footer, std::uint64_t footer_at, const ReadOptions& options) {
  if (footer.summary_crc == 0) return;
  const std::uint64_t start = footer.summary_start != 0 ? footer.summary_start : footer_at;
  const std::uint64_t end = footer_at + kRecordPrefix + 16;
  if (end - start > options.max_record_bytes) {
    io::failAtByte(s.name(), start, "summary section of " + num(end - start) + " bytes is larger than the limit");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(end - start));
  readExactly(s, start, bytes.data(), bytes.size());
  const std::uint32_t actual = crc32(bytes.data(), bytes.size());
  if (actual != footer.summary_crc) {
    io::failAtByte(s.name(), footer_at, "Footer record: summary CRC mismatch (stored " + num(footer.summary_crc) +
                                            ", computed " + num(actual) + ")");
  }
}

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
    c.message_start_time = ff.integer<std::uint64_t>("message_start_time");
    c.message_end_time = ff.integer<std::uint64_t>("message_end_time");
    c.uncompressed_size = ff.integer<std::uint64_t>("uncompressed_size");
    c.uncompressed_crc = ff.integer<std::uint32_t>("uncompressed_crc");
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
    const std::vector<std::uint8_t>& records = decompress(ff, c);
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

  // Decompresses into uncompressed_, which grows with the output (first about 4x the compressed
  // bytes, then doubling, never past the declared size + 1 byte to notice more), so a small
  // chunk claiming a large size costs no more memory than it really decompresses to.
  const std::vector<std::uint8_t>& decompress(const Fields& ff, const Chunk& c) {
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

  Source& s_;
  Visitor& v_;
  const ReadOptions& o_;
  Stream in_;
  std::vector<std::uint8_t> compressed_, uncompressed_;
};

// Collects the summary section's records.
class SummaryCollector : public Visitor {
 public:
  explicit SummaryCollector(Summary& s) : s_(s) {}
  void schema(const Schema& r, std::uint64_t) override { s_.schemas.push_back(r); }
  void channel(const Channel& r, std::uint64_t) override { s_.channels.push_back(r); }
  void statistics(const Statistics& r, std::uint64_t) override { s_.statistics = r; }
  void chunkIndex(const ChunkIndex& r, std::uint64_t) override { s_.chunk_indexes.push_back(r); }
  void attachmentIndex(const AttachmentIndex& r, std::uint64_t) override { s_.attachment_indexes.push_back(r); }
  void metadataIndex(const MetadataIndex& r, std::uint64_t) override { s_.metadata_indexes.push_back(r); }

 private:
  Summary& s_;
};

}  // namespace

bool hasIntactEnd(Source& s) {
  const std::uint64_t size = s.size();
  if (size < 8 + kRecordPrefix + 8 + kRecordPrefix + kFooterContent + 8) return false;
  std::array<std::uint8_t, kRecordPrefix + kFooterContent + 8> tail{};
  s.read(size - tail.size(), tail.data(), tail.size());
  return tail[0] == kFooter && readU64(tail.data() + 1) == kFooterContent &&
         std::memcmp(tail.data() + kRecordPrefix + kFooterContent, kMagic, 8) == 0;
}

const char* opcodeName(std::uint8_t opcode) {
  switch (opcode) {
    case kHeader: return "Header";
    case kFooter: return "Footer";
    case kSchema: return "Schema";
    case kChannel: return "Channel";
    case kMessage: return "Message";
    case kChunk: return "Chunk";
    case kMessageIndex: return "MessageIndex";
    case kChunkIndex: return "ChunkIndex";
    case kAttachment: return "Attachment";
    case kAttachmentIndex: return "AttachmentIndex";
    case kStatistics: return "Statistics";
    case kMetadata: return "Metadata";
    case kMetadataIndex: return "MetadataIndex";
    case kSummaryOffset: return "SummaryOffset";
    case kDataEnd: return "DataEnd";
  }
  return "unknown";
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

FileSource::FileSource(const std::filesystem::path& file) : Source(file) {
  size_ = io::fileSizeOrFail(file);
  in_.open(file, std::ios::binary);
  if (!in_) io::fail(file, "cannot be opened for reading");
}

void FileSource::read(std::uint64_t offset, void* out, std::size_t n) {
  if (n == 0) return;  // `out` may be the null data() of an empty buffer
  if (offset > size_ || n > size_ - offset) io::failAtByte(name(), offset, "read past the end of the file");
  if (offset != position_) {  // sequential reads keep the stream's buffer
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
  }
  in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in_.gcount()) != n) {
    position_ = std::numeric_limits<std::uint64_t>::max();
    io::failAtByte(name(), offset, "cannot read " + num(n) + " bytes (I/O error or the file shrank)");
  }
  position_ = offset + n;
}

void MemorySource::read(std::uint64_t offset, void* out, std::size_t n) {
  if (offset > bytes_.size() || n > bytes_.size() - offset) io::failAtByte(name(), offset, "read past the end of the file");
  if (n > 0) std::memcpy(out, bytes_.data() + offset, n);
}

bool readRecords(Source& source, Visitor& visitor, const ReadOptions& options) {
  Reader reader(source, visitor, options);
  return reader.run();
}

Summary readSummary(Source& source, const ReadOptions& options) {
  Summary s;
  s.footer_offset = checkEnds(source, s.footer);
  checkSummaryCrc(source, s.footer, s.footer_offset, options);
  if (s.footer.summary_start == 0) return s;
  s.present = true;
  const std::uint64_t start = s.footer.summary_start, end = s.footer_offset;
  if (end - start > options.max_record_bytes) {
    io::failAtByte(source.name(), start, "summary section of " + num(end - start) + " bytes is larger than the limit");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(end - start));
  source.read(start, bytes.data(), bytes.size());
  SummaryCollector collect(s);
  std::size_t i = 0;
  while (i < bytes.size()) {
    const std::uint64_t at = start + i;
    if (bytes.size() - i < kRecordPrefix) io::failAtByte(source.name(), at, "a summary record is cut off by the footer");
    const std::uint8_t opcode = bytes[i];
    const std::uint64_t len = readU64(bytes.data() + i + 1);
    if (len > bytes.size() - i - kRecordPrefix) {
      io::failAtByte(source.name(), at, std::string(opcodeName(opcode)) + " record declares " + num(len) + " bytes, running into the footer");
    }
    if (opcode == 0) io::failAtByte(source.name(), at, "opcode 0 in the summary section (corrupt)");
    Fields f(source, at, opcode, bytes.data() + i + kRecordPrefix, static_cast<std::size_t>(len));
    switch (opcode) {
      case kSchema: case kChannel: case kStatistics: case kChunkIndex: case kAttachmentIndex: case kMetadataIndex:
      case kSummaryOffset: dispatch(f, opcode, collect, at); break;
      default:
        if (isKnown(opcode)) f.fail("not allowed in the summary section");
    }
    i += static_cast<std::size_t>(kRecordPrefix + len);
  }
  return s;
}

MessageIndex readMessageIndex(Source& source, std::uint64_t offset, const ReadOptions& options) {
  std::uint8_t prefix[kRecordPrefix];
  if (offset > source.size() || source.size() - offset < kRecordPrefix) {
    io::failAtByte(source.name(), offset, "a Message Index offset past the end of the file");
  }
  source.read(offset, prefix, kRecordPrefix);
  const std::uint64_t len = readU64(prefix + 1);
  if (prefix[0] != kMessageIndex) io::failAtByte(source.name(), offset, "expected a MessageIndex record here (a Chunk Index points to it)");
  if (len > source.size() - offset - kRecordPrefix || len > options.max_record_bytes) {
    io::failAtByte(source.name(), offset, "MessageIndex record declares " + num(len) + " bytes, past the end of the file");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(len));
  source.read(offset + kRecordPrefix, bytes.data(), bytes.size());
  Fields f(source, offset, kMessageIndex, bytes.data(), bytes.size());
  return parseMessageIndex(f);
}

}  // namespace mapstation::recording::mcap
