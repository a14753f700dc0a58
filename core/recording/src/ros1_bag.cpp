// The ROS 1 bag reader (format 2.0). With an index (the bag header's index_pos pointing at the
// connection and chunk info records rosbag writes when it closes a bag), topics, counts and time
// spans come from the index, and reading visits only the chunks holding wanted topics. Without
// one (index_pos 0: a recording that was never closed; or a file cut off before its index) the
// chunks are scanned in order, and a record cut off at the end of the file ends the recording with
// a warning. The file is read record by record, one chunk in memory at a time.
#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "bag_formats.hpp"
#include "mapstation/io/error.hpp"
#include "ros1_chunk.hpp"
#include "ros1_file.hpp"
#include "ros1_index.hpp"
#include "ros1_records.hpp"

namespace mapstation::recording::detail {
namespace {

using namespace ros1;
namespace fs = std::filesystem;

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::uint64_t kFirstRecord = sizeof(kMagic) - 1;

// Called for each message: its connection, receive time, bytes and location (see BagMessage).
using MessageVisit = std::function<bool(std::uint32_t conn, std::int64_t time_ns, const std::uint8_t* data,
                                        std::size_t size, std::uint64_t location)>;

class Ros1Bag final : public BagReader {
 public:
  explicit Ros1Bag(const fs::path& file) : path_(file), file_(file) {
    std::vector<std::uint8_t> magic;
    guarded(0, [&] { file_.read(0, kFirstRecord, magic); });
    if (std::string(magic.begin(), magic.end()) != kMagic) io::failAtByte(path_, 0, "is not a ROS 1 bag (no '#ROSBAG V2.0')");
    FileRecord header;
    guarded(kFirstRecord, [&] { header = file_.record(kFirstRecord); });
    if (header.op != kBagHeader) {
      io::failAtByte(path_, kFirstRecord, std::string("expected the bag header record, found a ") + opName(header.op) + " record");
    }
    std::uint64_t index_pos = 0;
    std::uint32_t conn_count = 0, chunk_count = 0;
    guarded(kFirstRecord, [&] {
      index_pos = header.fields.u64("index_pos");
      conn_count = header.fields.u32("conn_count");
      chunk_count = header.fields.u32("chunk_count");
    });
    first_record_ = header.end();
    if (index_pos == 0) {
      warnings_.push_back("the bag has no index (index_pos 0: the recording was not closed, e.g. rosbag record was "
                          "stopped without finishing the bag); its chunks were scanned");
    } else if (index_pos >= file_.size()) {
      warnings_.push_back("the bag was cut off before its index (the index would start at byte " +
                          std::to_string(index_pos) + ", the file is " + std::to_string(file_.size()) +
                          " bytes); its chunks were scanned");
    } else if (index_pos < first_record_) {
      io::failAtByte(path_, kFirstRecord, "the bag header's index_pos " + std::to_string(index_pos) +
                                              " points inside the bag header");
    } else if (!readIndex(index_pos, conn_count, chunk_count)) {
      warnings_.push_back("the bag's index at byte " + std::to_string(index_pos) +
                          " is cut off; its chunks were scanned");
    } else {
      indexed_ = true;
      return;
    }
    resetTopics();
    scanned_end_ = file_.size();
    walk(true, [&](std::uint32_t conn, std::int64_t t, const std::uint8_t*, std::size_t, std::uint64_t) {
      BagTopic& topic = topics_[conn_topic_.at(conn)];
      if (topic.message_count == 0 || t < topic.first_time_ns) topic.first_time_ns = t;
      if (topic.message_count == 0 || t > topic.last_time_ns) topic.last_time_ns = t;
      ++topic.message_count;
      return true;
    });
  }

  BagFormat format() const override { return BagFormat::Ros1; }
  const fs::path& file() const override { return path_; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  std::vector<std::string> warnings() const override { return warnings_; }

  void readMessages(const std::vector<std::string>& topic_names,
                    const std::function<bool(const BagMessage&)>& visit) override {
    std::set<std::size_t> wanted;
    for (std::size_t i = 0; i < topics_.size(); ++i) {
      if (topic_names.empty() || std::find(topic_names.begin(), topic_names.end(), topics_[i].name) != topic_names.end()) {
        wanted.insert(i);
      }
    }
    if (wanted.empty()) return;
    const MessageVisit each = [&](std::uint32_t conn, std::int64_t t, const std::uint8_t* data, std::size_t size,
                                  std::uint64_t location) {
      const auto it = conn_topic_.find(conn);
      if (it == conn_topic_.end() || !wanted.count(it->second)) return true;
      BagMessage m;
      m.topic = &topics_[it->second];
      m.log_time_ns = t;
      m.data = data;
      m.size = size;
      m.location = location;
      return visit(m);
    };
    if (!indexed_) {
      walk(false, each);
      return;
    }
    for (const ChunkInfo& chunk : chunks_) {
      const bool needed = std::any_of(chunk.counts.begin(), chunk.counts.end(), [&](const auto& c) {
        const auto it = conn_topic_.find(c.first);
        return it != conn_topic_.end() && wanted.count(it->second) && c.second > 0;
      });
      if (!needed) continue;
      FileRecord record;
      guarded(chunk.position, [&] { record = file_.record(chunk.position); });
      if (record.op != kChunk) {
        io::failAtByte(path_, chunk.position, std::string("the index names a chunk here but the record is a ") +
                                                  opName(record.op) + " record");
      }
      if (!walkChunk(record, false, each)) return;
    }
  }

 private:
  // Runs `f`, turning record problems into an io::IoError at byte `offset`.
  template <typename F>
  void guarded(std::uint64_t offset, F&& f) {
    try {
      f();
    } catch (const RecordError& e) {
      io::failAtByte(path_, offset, e.what());
    }
  }

  void resetTopics() {
    for (BagTopic& t : topics_) t.message_count = 0, t.first_time_ns = t.last_time_ns = 0;
  }

  void addConnection(std::uint32_t id, const std::uint8_t* data, std::size_t size) {
    if (conn_topic_.count(id)) return;  // connection records repeat (in each chunk and the index)
    const Fields header(data, size);
    const std::string topic = header.text("topic");
    const std::string type = header.text("type");
    std::size_t index = topics_.size();
    for (std::size_t i = 0; i < topics_.size(); ++i) {
      if (topics_[i].name == topic) index = i;
    }
    if (index == topics_.size()) {
      BagTopic t;
      t.name = topic;
      t.type = type;
      t.encoding = MessageEncoding::Ros1;
      t.format = BagFormat::Ros1;
      t.definition = header.textOr("message_definition", "");
      topics_.push_back(std::move(t));
    } else if (topics_[index].type != type) {
      warnings_.push_back("topic " + topic + " has connections of two types (" + topics_[index].type + " and " + type +
                          "); its messages are decoded as " + topics_[index].type);
    }
    conn_topic_[id] = index;
  }

  // The index: connection records, then chunk info records, to the end of the file. False when
  // the file ends inside it (the caller scans instead); a malformed record is an error.
  bool readIndex(std::uint64_t index_pos, std::uint32_t conn_count, std::uint32_t chunk_count) {
    std::vector<std::uint8_t> data;
    std::uint64_t at = index_pos;
    std::uint32_t connections = 0;
    try {
      while (at < file_.size()) {
        const FileRecord r = file_.record(at);
        file_.read(r.data_offset, r.data_size, data);
        if (r.op == kConnection) {
          addConnection(r.fields.u32("conn"), data.data(), data.size());
          ++connections;
        } else if (r.op == kChunkInfo) {
          chunks_.push_back(parseChunkInfo(r.fields, data));
        } else {
          throw RecordError(std::string("the index holds a ") + opName(r.op) + " record (connection and chunk info expected)");
        }
        at = r.end();
      }
    } catch (const RecordTruncated&) {
      conn_topic_.clear(), topics_.clear(), chunks_.clear();
      return false;
    } catch (const RecordError& e) {
      io::failAtByte(path_, at, std::string("in the index: ") + e.what());
    }
    if (connections < conn_count || chunks_.size() < chunk_count) {
      conn_topic_.clear(), topics_.clear(), chunks_.clear();
      return false;
    }
    std::sort(chunks_.begin(), chunks_.end(), [](const ChunkInfo& a, const ChunkInfo& b) { return a.position < b.position; });
    // One chunk named twice (a damaged index) is read once.
    chunks_.erase(std::unique(chunks_.begin(), chunks_.end(),
                              [](const ChunkInfo& a, const ChunkInfo& b) { return a.position == b.position; }),
                  chunks_.end());
    // Per connection: the earliest chunk end and latest chunk start among its chunks.
    std::map<std::uint32_t, std::pair<std::int64_t, std::int64_t>> bounds;
    std::set<std::size_t> spanned;  // topics whose exact span is known
    for (const ChunkInfo& c : chunks_) {
      for (const auto& [conn, count] : c.counts) {
        const auto it = conn_topic_.find(conn);
        if (it == conn_topic_.end()) {
          io::failAtByte(path_, index_pos, "a chunk info names connection " + std::to_string(conn) +
                                               ", which the index does not define");
        }
        BagTopic& t = topics_[it->second];
        if (count == 0) continue;
        auto& [earliest_end, latest_start] = bounds.try_emplace(conn, c.end_ns, c.start_ns).first->second;
        earliest_end = std::min(earliest_end, c.end_ns);
        latest_start = std::max(latest_start, c.start_ns);
        t.first_time_ns = t.message_count == 0 ? c.start_ns : std::min(t.first_time_ns, c.start_ns);
        t.last_time_ns = t.message_count == 0 ? c.end_ns : std::max(t.last_time_ns, c.end_ns);
        t.message_count += count;
      }
      if (c.position < first_record_ || c.position >= index_pos) {
        io::failAtByte(path_, index_pos, "a chunk info points at byte " + std::to_string(c.position) +
                                             ", outside the chunks");
      }
    }
    for (const auto& [conn, span] : connectionSpans(file_, chunks_, bounds)) {
      BagTopic& t = topics_[conn_topic_.at(conn)];
      if (spanned.insert(conn_topic_.at(conn)).second) {
        t.first_time_ns = span.first, t.last_time_ns = span.second;
      } else {
        t.first_time_ns = std::min(t.first_time_ns, span.first), t.last_time_ns = std::max(t.last_time_ns, span.second);
      }
    }
    return true;
  }

  // A message data record (in a chunk or, in a bag never closed, in the file).
  bool message(const Fields& fields, const std::uint8_t* data, std::size_t size, std::uint64_t location,
               const MessageVisit& visit) {
    const std::uint32_t conn = fields.u32("conn");
    if (!conn_topic_.count(conn)) {
      throw RecordError("a message of connection " + std::to_string(conn) + ", which no connection record before it defines");
    }
    return visit(conn, fields.timeNs("time"), data, size, location);
  }

  // The records of one chunk. False when `visit` stopped.
  bool walkChunk(const FileRecord& chunk, bool collect_connections, const MessageVisit& visit) {
    std::string compression;
    const std::uint8_t* bytes = nullptr;
    std::size_t size = 0;
    try {
      compression = chunk.fields.text("compression");
      const std::uint32_t uncompressed = chunk.fields.u32("size");
      file_.read(chunk.data_offset, chunk.data_size, compressed_);
      if (compression == "none") {
        if (uncompressed != chunk.data_size) {
          throw RecordError("the uncompressed chunk's size field " + std::to_string(uncompressed) +
                            " differs from its " + std::to_string(chunk.data_size) + " bytes of data");
        }
        bytes = compressed_.data(), size = compressed_.size();
      } else {
        size = decompressChunk(compression, compressed_.data(), compressed_.size(), uncompressed, decompressed_);
        bytes = decompressed_.data();
      }
    } catch (const RecordError& e) {
      throw io::IoError(path_, "chunk at byte " + std::to_string(chunk.offset), e.what());
    }
    std::size_t at = 0;
    try {
      while (at < size) {
        const Record r = parseRecord(bytes, size, at);
        if (r.op == kConnection) {
          if (collect_connections) addConnection(r.fields.u32("conn"), bytes + r.data_offset, r.data_size);
        } else if (r.op == kMessageData) {
          if (!message(r.fields, bytes + r.data_offset, r.data_size, chunk.offset, visit)) return false;
        } else {
          throw RecordError(std::string("a ") + opName(r.op) + " record (op " + std::to_string(r.op) +
                            ") inside a chunk");
        }
        at = r.end;
      }
    } catch (const RecordError& e) {
      throw io::IoError(path_, "chunk at byte " + std::to_string(chunk.offset) + ", byte " + std::to_string(at) +
                                   " of its " + std::to_string(size) + " bytes (" + compression + ")",
                        e.what());
    }
    return true;
  }

  // Every record from the first after the bag header, in file order. The first (counting) pass
  // collects the connections and tolerates a recording cut off at the end: it remembers where,
  // and later passes stop there.
  void walk(bool first_pass, const MessageVisit& visit) {
    std::uint64_t at = first_record_;
    bool unfinished_chunk = false;  // rosbag writes a chunk's sizes when it closes the chunk
    std::vector<std::uint8_t> data;
    while (at < scanned_end_) {
      FileRecord r;
      try {
        r = file_.record(at);
      } catch (const RecordError& e) {
        const bool truncated = dynamic_cast<const RecordTruncated*>(&e) != nullptr;
        if (first_pass && (truncated || unfinished_chunk)) {
          warnings_.push_back(std::string("the recording ends inside a record at byte ") + std::to_string(at) + " (" +
                              (truncated ? "the file was cut off" : "an unfinished compressed chunk") +
                              "): the messages before it are read");
          scanned_end_ = at;
          return;
        }
        io::failAtByte(path_, at, e.what());
      }
      unfinished_chunk = false;
      switch (r.op) {
        case kChunk:
          if (r.data_size == 0 && r.fields.textOr("size", "") == std::string(4, '\0')) {
            unfinished_chunk = true;  // its records follow in the file, or compressed data we cannot use
            break;
          }
          if (!walkChunk(r, first_pass, visit)) return;
          break;
        case kConnection:
        case kMessageData:
          guarded(at, [&] {
            file_.read(r.data_offset, r.data_size, data);
            if (r.op == kConnection) {
              if (first_pass) addConnection(r.fields.u32("conn"), data.data(), data.size());
            } else if (!message(r.fields, data.data(), data.size(), at, visit)) {
              at = scanned_end_;
            }
          });
          if (at == scanned_end_) return;
          break;
        case kIndexData:
        case kChunkInfo:
          break;
        default:
          io::failAtByte(path_, at, std::string("a ") + opName(r.op) + " record (op " + std::to_string(r.op) +
                                        ") where chunks are expected");
      }
      at = r.end();
    }
  }

  fs::path path_;
  BagFile file_;
  std::vector<BagTopic> topics_;
  std::map<std::uint32_t, std::size_t> conn_topic_;  // connection id -> topics_ index
  std::vector<ChunkInfo> chunks_;
  std::vector<std::string> warnings_;
  std::vector<std::uint8_t> compressed_, decompressed_;  // one chunk's, reused
  std::uint64_t first_record_ = 0;
  std::uint64_t scanned_end_ = 0;
  bool indexed_ = false;
};

}  // namespace

std::unique_ptr<BagReader> openRos1Bag(const std::filesystem::path& file) { return std::make_unique<Ros1Bag>(file); }

}  // namespace mapstation::recording::detail
