// ROS 2 bags in MCAP storage (and any MCAP file with ros1 / cdr channels) as a BagReader, on top
// of the record-level reader (mcap_records.hpp). Topics come from the Schema and Channel records;
// counts and times from the summary (Statistics, then the Message Index records of the first and
// last chunks of each channel) when the file has one, else from one scan of the file. Messages
// stream through the file a chunk at a time; chunks without a wanted channel are skipped unread.
#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "bag_formats.hpp"
#include "mapstation/io/error.hpp"
#include "mcap_records.hpp"

namespace mapstation::recording::detail {
namespace {

namespace fs = std::filesystem;

// The schema encodings whose data is a .msg-style definition the decoders parse.
bool textDefinition(const std::string& encoding) { return encoding == "ros2msg" || encoding == "ros1msg"; }

bool supportedEncoding(const std::string& message_encoding, MessageEncoding& out) {
  if (message_encoding == "cdr") {
    out = MessageEncoding::Cdr;
    return true;
  }
  if (message_encoding == "ros1") {
    out = MessageEncoding::Ros1;
    return true;
  }
  return false;  // json, protobuf, flatbuffer ...: not messages MapStation decodes
}

// Everything the scan of a summary-less file learns.
class ScanVisitor : public mcap::Visitor {
 public:
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::map<std::uint16_t, mcap::Channel> channels;
  struct Counts { std::uint64_t n = 0; std::uint64_t first = 0, last = 0; };
  std::map<std::uint16_t, Counts> counts;
  std::uint64_t messages = 0;
  std::optional<std::pair<std::uint64_t, std::string>> cut;  // where a cut-off file ends

  void schema(const mcap::Schema& s, std::uint64_t) override {
    if (s.id != 0) schemas.emplace(s.id, s);
  }
  void channel(const mcap::Channel& c, std::uint64_t) override { channels.emplace(c.id, c); }
  bool message(const mcap::Message& m, std::uint64_t) override {
    Counts& c = counts[m.channel_id];
    c.first = c.n == 0 ? m.log_time : std::min(c.first, m.log_time);
    c.last = c.n == 0 ? m.log_time : std::max(c.last, m.log_time);
    ++c.n;
    ++messages;
    return true;
  }
  void cutOff(std::uint64_t at, const std::string& record) override { cut = std::pair{at, record}; }
};

class McapBag final : public BagReader {
 public:
  McapBag(const fs::path& file, const mcap::ReadOptions& limits) : file_(file), source_(file), options_(limits) {
    options_.check_data_section_crc = false;  // messages are read chunk by chunk, some skipped
    if (!mcap::hasIntactEnd(source_)) {
      // A recorder that was killed leaves no footer: read what was written, up to the last complete record.
      options_.read_cut_off_file = true;
      fromScan();
      return;
    }
    const mcap::Summary summary = mcap::readSummary(source_, options_);
    if (!fromSummary(summary)) {
      fromScan();
      warnings_.push_back(summary.present ? "the summary section does not index every message: the topics come from a scan of the whole file"
                                          : "no summary section: the topics come from a scan of the whole file");
    }
    chunk_channels_.clear();
    for (const mcap::ChunkIndex& ci : summary.chunk_indexes) {
      if (ci.message_index_offsets.empty()) continue;
      std::vector<std::uint16_t> ids;
      for (const auto& entry : ci.message_index_offsets) ids.push_back(entry.first);
      chunk_channels_[ci.chunk_start_offset] = std::move(ids);
    }
  }

  BagFormat format() const override { return BagFormat::Ros2Mcap; }
  const fs::path& file() const override { return file_; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  std::vector<std::string> warnings() const override { return warnings_; }

  void readMessages(const std::vector<std::string>& topic_names,
                    const std::function<bool(const BagMessage&)>& visit) override {
    std::vector<bool> wanted(1u << 16, false);
    for (const auto& [id, index] : channel_topic_) {
      const std::string& name = topics_[index].name;
      wanted[id] = topic_names.empty() || std::find(topic_names.begin(), topic_names.end(), name) != topic_names.end();
    }
    class Streamer : public mcap::Visitor {
     public:
      Streamer(const McapBag& bag, const std::vector<bool>& wanted, const std::function<bool(const BagMessage&)>& visit)
          : bag_(bag), wanted_(wanted), visit_(visit) {}
      bool chunk(const mcap::Chunk&, std::uint64_t at) override {
        const auto it = bag_.chunk_channels_.find(at);
        if (it == bag_.chunk_channels_.end()) return true;  // not indexed: read it
        return std::any_of(it->second.begin(), it->second.end(), [&](std::uint16_t id) { return wanted_[id]; });
      }
      bool message(const mcap::Message& m, std::uint64_t at) override {
        if (!wanted_[m.channel_id]) return true;
        BagMessage out;
        out.topic = &bag_.topics_[bag_.channel_topic_.at(m.channel_id)];
        out.log_time_ns = static_cast<std::int64_t>(m.log_time);
        out.data = m.data;
        out.size = m.size;
        out.location = at;
        return visit_(out);
      }

     private:
      const McapBag& bag_;
      const std::vector<bool>& wanted_;
      const std::function<bool(const BagMessage&)>& visit_;
    } streamer(*this, wanted, visit);
    if (std::none_of(wanted.begin(), wanted.end(), [](bool w) { return w; })) return;
    mcap::readRecords(source_, streamer, options_);
  }

 private:
  // One topic per distinct (topic, schema name, encoding) of the channels MapStation can decode.
  void addChannel(const mcap::Channel& c, const mcap::Schema* schema) {
    MessageEncoding encoding;
    if (!supportedEncoding(c.message_encoding, encoding)) {
      warnings_.push_back("topic " + c.topic + " (channel " + std::to_string(c.id) + ") is left out: its message encoding '" +
                          c.message_encoding + "' is not one MapStation decodes (cdr, ros1)");
      return;
    }
    BagTopic t;
    t.name = c.topic;
    t.encoding = encoding;
    t.format = BagFormat::Ros2Mcap;
    if (schema) {
      t.type = schema->name;
      if (textDefinition(schema->encoding)) t.definition.assign(schema->data.begin(), schema->data.end());
    }
    for (std::size_t i = 0; i < topics_.size(); ++i) {
      if (topics_[i].name == t.name && topics_[i].type == t.type && topics_[i].encoding == t.encoding) {
        channel_topic_[c.id] = i;
        return;
      }
    }
    channel_topic_[c.id] = topics_.size();
    topics_.push_back(std::move(t));
  }

  void countInto(std::uint16_t channel, std::uint64_t n, std::uint64_t first, std::uint64_t last) {
    const auto it = channel_topic_.find(channel);
    if (it == channel_topic_.end() || n == 0) return;
    BagTopic& t = topics_[it->second];
    const auto f = static_cast<std::int64_t>(first), l = static_cast<std::int64_t>(last);
    t.first_time_ns = t.message_count == 0 ? f : std::min(t.first_time_ns, f);
    t.last_time_ns = t.message_count == 0 ? l : std::max(t.last_time_ns, l);
    t.message_count += n;
  }

  // Uses the summary when it lists the channels, per-channel counts and indexed chunks; false
  // when something needed is missing (then the file is scanned).
  bool fromSummary(const mcap::Summary& s) {
    if (!s.present || !s.statistics) return false;
    const mcap::Statistics& st = *s.statistics;
    if (st.message_count > 0 && st.channel_message_counts.empty()) return false;
    if (st.chunk_count != s.chunk_indexes.size()) return false;  // indexes missing
    if (st.message_count > 0 && s.chunk_indexes.empty()) return false;  // messages outside chunks: no index times
    std::uint64_t listed = 0;
    for (const auto& entry : st.channel_message_counts) listed += entry.second;
    if (listed != st.message_count) return false;
    for (const mcap::ChunkIndex& ci : s.chunk_indexes) {
      if (ci.message_index_offsets.empty()) return false;
      if (ci.chunk_start_offset > s.footer_offset || ci.chunk_length > s.footer_offset - ci.chunk_start_offset) {
        io::failAtByte(file_, ci.chunk_start_offset, "a Chunk Index points past the end of the records");
      }
    }
    std::map<std::uint16_t, const mcap::Schema*> schemas;
    for (const mcap::Schema& sc : s.schemas) schemas[sc.id] = &sc;
    std::set<std::uint16_t> channel_ids;
    for (const mcap::Channel& c : s.channels) {
      if (!channel_ids.insert(c.id).second) continue;
      const auto it = schemas.find(c.schema_id);
      if (c.schema_id != 0 && it == schemas.end()) {
        io::failAtByte(file_, s.footer.summary_start, "channel " + std::to_string(c.id) + " names schema " +
                                                          std::to_string(c.schema_id) + ", which the summary does not hold");
      }
      addChannel(c, c.schema_id == 0 ? nullptr : it->second);
    }
    for (const auto& [channel, n] : st.channel_message_counts) {
      if (n == 0 || channel_topic_.count(channel) == 0) continue;
      if (!channel_ids.count(channel)) return false;
      const auto times = channelTimes(s, channel);
      if (!times) return false;  // on no indexed chunk: outside chunks
      countInto(channel, n, times->first, times->second);
    }
    return true;
  }

  // First and last log time of one channel from the Message Index records of the chunks that
  // hold it: chunks in order of their start (end) time until none can hold an earlier (later) one.
  std::optional<std::pair<std::uint64_t, std::uint64_t>> channelTimes(const mcap::Summary& s, std::uint16_t channel) {
    std::vector<const mcap::ChunkIndex*> chunks;
    for (const mcap::ChunkIndex& ci : s.chunk_indexes) {
      if (ci.message_index_offsets.count(channel)) chunks.push_back(&ci);
    }
    auto timesIn = [&](const mcap::ChunkIndex& ci) {
      const mcap::MessageIndex mi = mcap::readMessageIndex(source_, ci.message_index_offsets.at(channel), options_);
      if (mi.channel_id != channel) {
        io::failAtByte(file_, ci.message_index_offsets.at(channel), "Message Index of channel " + std::to_string(mi.channel_id) +
                                                                        " where the Chunk Index says channel " + std::to_string(channel));
      }
      std::uint64_t lo = std::numeric_limits<std::uint64_t>::max(), hi = 0;
      for (const auto& r : mi.records) {
        lo = std::min(lo, r.first);
        hi = std::max(hi, r.first);
      }
      return std::pair{lo, hi};
    };
    std::uint64_t first = std::numeric_limits<std::uint64_t>::max(), last = 0;
    std::sort(chunks.begin(), chunks.end(), [](auto* a, auto* b) { return a->message_start_time < b->message_start_time; });
    for (const mcap::ChunkIndex* ci : chunks) {
      if (ci->message_start_time >= first) break;
      first = std::min(first, timesIn(*ci).first);
    }
    std::sort(chunks.begin(), chunks.end(), [](auto* a, auto* b) { return a->message_end_time > b->message_end_time; });
    for (const mcap::ChunkIndex* ci : chunks) {
      if (ci->message_end_time <= last) break;
      last = std::max(last, timesIn(*ci).second);
    }
    if (first == std::numeric_limits<std::uint64_t>::max()) return std::nullopt;
    return std::pair{first, last};
  }

  void fromScan() {
    topics_.clear();
    channel_topic_.clear();
    warnings_.clear();
    ScanVisitor scan;
    mcap::readRecords(source_, scan, options_);
    if (scan.cut) {
      const auto& [at, record] = *scan.cut;
      warnings_.push_back("the file has no MCAP footer (the recording was cut off: the recorder did not close it): " +
                          (record.empty() ? "it ends at byte " + std::to_string(at)
                                          : "it ends inside a " + record + " record that starts at byte " + std::to_string(at)) +
                          "; the " + std::to_string(scan.messages) + " messages before are read");
    }
    for (const auto& [id, c] : scan.channels) {
      const auto it = scan.schemas.find(c.schema_id);
      addChannel(c, it == scan.schemas.end() ? nullptr : &it->second);
    }
    for (const auto& [id, c] : scan.counts) {
      if (!scan.channels.count(id)) io::fail(file_, "messages on channel " + std::to_string(id) + ", which no Channel record defines");
      countInto(id, c.n, c.first, c.last);
    }
  }

  fs::path file_;
  mcap::FileSource source_;
  mcap::ReadOptions options_;
  std::vector<BagTopic> topics_;
  std::vector<std::string> warnings_;
  std::map<std::uint16_t, std::size_t> channel_topic_;
  std::map<std::uint64_t, std::vector<std::uint16_t>> chunk_channels_;  // chunk offset -> its channels
};

}  // namespace

std::unique_ptr<BagReader> openMcapBag(const std::filesystem::path& file, const mcap::ReadOptions& limits) {
  return std::make_unique<McapBag>(file, limits);
}

std::unique_ptr<BagReader> openMcapBag(const std::filesystem::path& file) { return openMcapBag(file, mcap::ReadOptions{}); }

}  // namespace mapstation::recording::detail
