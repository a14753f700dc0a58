// The MCAP record parsers: each record's fields in the order of the specification, read through
// Fields (mcap_fields.hpp), which checks every length and names the field that does not fit.
#include "mcap_fields.hpp"

namespace mapstation::recording::mcap::detail {
namespace {

Header parseHeader(Fields& f) {
  Header h;
  f.read("profile", h.profile).read("library", h.library);
  return h;
}
Schema parseSchema(Fields& f) {
  Schema s;
  f.read("id", s.id).read("name", s.name).read("encoding", s.encoding).read("data", s.data);
  return s;
}
Channel parseChannel(Fields& f) {
  Channel c;
  f.read("id", c.id).read("schema_id", c.schema_id).read("topic", c.topic);
  f.read("message_encoding", c.message_encoding).read("metadata", c.metadata);
  return c;
}
// The message data is what follows the fixed fields: a view, not a copy.
Message parseMessage(Fields& f) {
  Message m;
  f.read("channel_id", m.channel_id).read("sequence", m.sequence);
  f.read("log_time", m.log_time).read("publish_time", m.publish_time);
  m.data = f.here();
  m.size = f.left();
  return m;
}
ChunkIndex parseChunkIndex(Fields& f) {
  ChunkIndex c;
  f.read("message_start_time", c.message_start_time).read("message_end_time", c.message_end_time);
  f.read("chunk_start_offset", c.chunk_start_offset).read("chunk_length", c.chunk_length);
  f.read("message_index_offsets", c.message_index_offsets).read("message_index_length", c.message_index_length);
  f.read("compression", c.compression);
  f.read("compressed_size", c.compressed_size).read("uncompressed_size", c.uncompressed_size);
  return c;
}
AttachmentIndex parseAttachmentIndex(Fields& f) {
  AttachmentIndex a;
  f.read("offset", a.offset).read("length", a.length).read("log_time", a.log_time);
  f.read("create_time", a.create_time).read("data_size", a.data_size);
  f.read("name", a.name).read("media_type", a.media_type);
  return a;
}
Statistics parseStatistics(Fields& f) {
  Statistics s;
  f.read("message_count", s.message_count).read("schema_count", s.schema_count);
  f.read("channel_count", s.channel_count).read("attachment_count", s.attachment_count);
  f.read("metadata_count", s.metadata_count).read("chunk_count", s.chunk_count);
  f.read("message_start_time", s.message_start_time).read("message_end_time", s.message_end_time);
  f.read("channel_message_counts", s.channel_message_counts);
  return s;
}
Metadata parseMetadata(Fields& f) {
  Metadata m;
  f.read("name", m.name).read("metadata", m.metadata);
  return m;
}
MetadataIndex parseMetadataIndex(Fields& f) {
  MetadataIndex m;
  f.read("offset", m.offset).read("length", m.length).read("name", m.name);
  return m;
}
SummaryOffset parseSummaryOffset(Fields& f) {
  SummaryOffset s;
  f.read("group_opcode", s.group_opcode).read("group_start", s.group_start).read("group_length", s.group_length);
  return s;
}

}  // namespace

Footer parseFooter(Fields& f) {
  Footer r;
  f.read("summary_start", r.summary_start).read("summary_offset_start", r.summary_offset_start);
  f.read("summary_crc", r.summary_crc);
  return r;
}
MessageIndex parseMessageIndex(Fields& f) {
  MessageIndex m;
  f.read("channel_id", m.channel_id).read("records", m.records);
  return m;
}
// `data_size` is the attachment's data length.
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

}  // namespace mapstation::recording::mcap::detail

namespace mapstation::recording::mcap {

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

}  // namespace mapstation::recording::mcap
