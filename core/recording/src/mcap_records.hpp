#pragma once
// MCAP at the record level, written from the MCAP specification (format version 0): the records
// as plain structs, a byte source (a file, or memory for tests), a sequential reader that visits
// every record in file order with chunks expanded, and the footer + summary section read from the
// end of the file. Every failure is an io::IoError naming the file and the byte offset of the
// record at fault; lengths are checked against what is left before any allocation.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/recording/bag.hpp"

namespace mapstation::recording::mcap {

enum Opcode : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kAttachment = 0x09, kAttachmentIndex = 0x0A,
  kStatistics = 0x0B, kMetadata = 0x0C, kMetadataIndex = 0x0D, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};
const char* opcodeName(std::uint8_t opcode);  // "Schema", ..., "unknown"

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::uint64_t kRecordPrefix = 9;  // opcode (1) + content length (8)
constexpr std::uint64_t kFooterContent = 20;

using StringMap = std::map<std::string, std::string>;

struct Header { std::string profile, library; };
struct Footer { std::uint64_t summary_start = 0, summary_offset_start = 0; std::uint32_t summary_crc = 0; };
struct Schema { std::uint16_t id = 0; std::string name, encoding; std::vector<std::uint8_t> data; };
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  StringMap metadata;
};
// A view into the reader's buffer, valid during the visit only.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};
struct Chunk {
  std::uint64_t message_start_time = 0, message_end_time = 0, uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::uint64_t records_size = 0;  // compressed size of the records field
};
struct MessageIndex { std::uint16_t channel_id = 0; std::vector<std::pair<std::uint64_t, std::uint64_t>> records; };
struct ChunkIndex {
  std::uint64_t message_start_time = 0, message_end_time = 0, chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct Attachment {
  std::uint64_t log_time = 0, create_time = 0;
  std::string name, media_type;
  std::vector<std::uint8_t> data;  // empty unless the visitor asked for attachment data
  std::uint64_t data_size = 0;
  std::uint32_t crc = 0;
};
struct AttachmentIndex {
  std::uint64_t offset = 0, length = 0, log_time = 0, create_time = 0, data_size = 0;
  std::string name, media_type;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
struct Metadata { std::string name; StringMap metadata; };
struct MetadataIndex { std::uint64_t offset = 0, length = 0; std::string name; };
struct SummaryOffset { std::uint8_t group_opcode = 0; std::uint64_t group_start = 0, group_length = 0; };
struct DataEnd { std::uint32_t data_section_crc = 0; };

// CRC-32 (IEEE 802.3, as zlib), the checksum MCAP uses; `crc` continues a running value.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

// Where the bytes come from; `name` is the file every error names.
class Source {
 public:
  explicit Source(std::filesystem::path name) : name_(std::move(name)) {}
  virtual ~Source() = default;
  const std::filesystem::path& name() const { return name_; }
  virtual std::uint64_t size() const = 0;
  // Exactly `n` bytes at `offset` (the caller checked offset + n <= size()).
  virtual void read(std::uint64_t offset, void* out, std::size_t n) = 0;

 private:
  std::filesystem::path name_;
};

class FileSource : public Source {
 public:
  explicit FileSource(const std::filesystem::path& file);
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, void* out, std::size_t n) override;

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t position_ = ~std::uint64_t{0};  // where the stream is, to avoid needless seeks
};

class MemorySource : public Source {
 public:
  MemorySource(std::filesystem::path name, std::string bytes) : Source(std::move(name)), bytes_(std::move(bytes)) {}
  std::uint64_t size() const override { return bytes_.size(); }
  void read(std::uint64_t offset, void* out, std::size_t n) override;

 private:
  std::string bytes_;
};

struct ReadOptions {
  // A chunk's compressed and uncompressed records are held in memory one chunk at a time; larger
  // chunks are refused (writers use 1-16 MiB; the fuzzer lowers this to stay in its memory limit).
  std::uint64_t max_chunk_bytes = 1ull << 30;
  // Any other record read into memory (schemas, the summary section, attachments when wanted).
  std::uint64_t max_record_bytes = 1ull << 30;
  // Checks DataEnd's CRC of the whole data section: needs every byte read, so chunks the visitor
  // skips turn it off. Chunk, attachment and summary CRCs are always checked when non-zero.
  bool check_data_section_crc = true;
  // A file without its footer and closing magic (a recorder that was killed) is read up to its
  // last complete record, and Visitor::cutOff says where it ends, instead of being refused.
  bool read_cut_off_file = false;
};

// Receives the records in file order. Records inside a chunk come between chunk() and
// chunkEnd(); `offset` is where the record starts in the file (inside a chunk: the chunk's).
class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void header(const Header&, std::uint64_t) {}
  virtual void footer(const Footer&, std::uint64_t) {}
  virtual void schema(const Schema&, std::uint64_t) {}
  virtual void channel(const Channel&, std::uint64_t) {}
  virtual bool message(const Message&, std::uint64_t) { return true; }  // false stops the read
  virtual bool chunk(const Chunk&, std::uint64_t) { return true; }      // false skips its records
  virtual void chunkEnd(std::uint64_t) {}
  virtual void messageIndex(const MessageIndex&, std::uint64_t) {}
  virtual void chunkIndex(const ChunkIndex&, std::uint64_t) {}
  virtual bool wantsAttachmentData() const { return false; }
  virtual void attachment(const Attachment&, std::uint64_t) {}
  virtual void attachmentIndex(const AttachmentIndex&, std::uint64_t) {}
  virtual void statistics(const Statistics&, std::uint64_t) {}
  virtual void metadata(const Metadata&, std::uint64_t) {}
  virtual void metadataIndex(const MetadataIndex&, std::uint64_t) {}
  virtual void summaryOffset(const SummaryOffset&, std::uint64_t) {}
  virtual void dataEnd(const DataEnd&, std::uint64_t) {}
  // With read_cut_off_file: the file ends inside the `record` starting at `offset` (an empty
  // `record`: the file ends at `offset`, between records).
  virtual void cutOff(std::uint64_t, const std::string&) {}
};

// Whether the file ends with a Footer record and the closing magic.
bool hasIntactEnd(Source& source);

// Reads the file from the leading magic to the trailing one, every record in order (chunks
// decompressed and expanded, unknown opcodes skipped, padding after known fields ignored), and
// checks the structure, the lengths, the footer against what was read and every CRC. Returns
// false when the visitor stopped it.
bool readRecords(Source& source, Visitor& visitor, const ReadOptions& options = {});

// The end of the file: both magics and the footer checked, then the summary section (when the
// footer points to one) read and its CRC checked.
struct Summary {
  Footer footer;
  std::uint64_t footer_offset = 0;
  bool present = false;  // the footer points to a summary section
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<MetadataIndex> metadata_indexes;
};
Summary readSummary(Source& source, const ReadOptions& options = {});

// One Message Index record at `offset` (from a Chunk Index), checked to be one.
MessageIndex readMessageIndex(Source& source, std::uint64_t offset, const ReadOptions& options = {});

}  // namespace mapstation::recording::mcap

namespace mapstation::recording::detail {
// openBag's MCAP reader with other memory limits (the fuzz target lowers them; the data section
// CRC option is ignored: the bag reader skips chunks it does not need).
std::unique_ptr<BagReader> openMcapBag(const std::filesystem::path& file, const mcap::ReadOptions& limits);
}  // namespace mapstation::recording::detail
