// The end of an MCAP file: both magics, the footer, the summary section and its CRC, and the
// Message Index records a Chunk Index points to (the data section is read by mcap_records.cpp).
#include <algorithm>
#include <array>
#include <cstring>

#include "mcap_fields.hpp"

namespace mapstation::recording::mcap {
namespace detail {

namespace {
void readExactly(Source& s, std::uint64_t offset, void* out, std::size_t n) { s.read(offset, out, n); }
}  // namespace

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

}  // namespace detail

namespace {
using namespace detail;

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

using detail::readU64;

bool hasIntactEnd(Source& s) {
  const std::uint64_t size = s.size();
  if (size < 8 + kRecordPrefix + 8 + kRecordPrefix + kFooterContent + 8) return false;
  std::array<std::uint8_t, kRecordPrefix + kFooterContent + 8> tail{};
  s.read(size - tail.size(), tail.data(), tail.size());
  return tail[0] == kFooter && readU64(tail.data() + 1) == kFooterContent &&
         std::memcmp(tail.data() + kRecordPrefix + kFooterContent, kMagic, 8) == 0;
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
