// The MCAP record-level reader against the format's conformance files (../shared/data/
// mcap_conformance): every record it reports must be the one the file's .json lists (the JSON
// has every record in order with chunks expanded, without Chunk and MessageIndex records), and
// truncated, byte-flipped and absurd-length copies must be refused with an IoError naming the
// file and a byte offset.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "io_error_expectations.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/recording/bag.hpp"
#include "mcap_records.hpp"
#include "test_data.hpp"

#include <atomic>
#include <new>

// The largest single allocation while `g_watch_allocations` is set: the chunk test below checks
// that a chunk's claimed size is not allocated up front.
// (GCC's -Wmismatched-new-delete sees the replaced pair's malloc/free as a mismatch; they match.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<bool> g_watch_allocations{false};
static std::atomic<std::size_t> g_largest_allocation{0};
void* operator new(std::size_t n) {
  if (g_watch_allocations.load(std::memory_order_relaxed)) {
    std::size_t seen = g_largest_allocation.load();
    while (n > seen && !g_largest_allocation.compare_exchange_weak(seen, n)) {
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace fs = std::filesystem;
using nlohmann::json;
using namespace mapstation;
namespace mcap = mapstation::recording::mcap;

namespace {

json n(std::uint64_t v) { return std::to_string(v); }
json bytesOf(const std::uint8_t* p, std::size_t size) {
  json a = json::array();
  for (std::size_t i = 0; i < size; ++i) a.push_back(std::to_string(p[i]));
  return a;
}
json bytesOf(const std::vector<std::uint8_t>& v) { return bytesOf(v.data(), v.size()); }
json mapOf(const mcap::StringMap& m) {
  json o = json::object();
  for (const auto& [k, v] : m) o[k] = v;
  return o;
}
json idMapOf(const std::map<std::uint16_t, std::uint64_t>& m) {
  json o = json::object();
  for (const auto& [k, v] : m) o[std::to_string(k)] = n(v);
  return o;
}

// Records in the conformance JSON's shape: {"type": T, "fields": [[name, value], ...]} by name.
class JsonRecords : public mcap::Visitor {
 public:
  json records = json::array();

  void header(const mcap::Header& r, std::uint64_t) override { add("Header", {{"library", r.library}, {"profile", r.profile}}); }
  void footer(const mcap::Footer& r, std::uint64_t) override {
    add("Footer", {{"summary_crc", n(r.summary_crc)}, {"summary_offset_start", n(r.summary_offset_start)}, {"summary_start", n(r.summary_start)}});
  }
  void schema(const mcap::Schema& r, std::uint64_t) override {
    add("Schema", {{"data", bytesOf(r.data)}, {"encoding", r.encoding}, {"id", n(r.id)}, {"name", r.name}});
  }
  void channel(const mcap::Channel& r, std::uint64_t) override {
    add("Channel", {{"id", n(r.id)}, {"message_encoding", r.message_encoding}, {"metadata", mapOf(r.metadata)},
                    {"schema_id", n(r.schema_id)}, {"topic", r.topic}});
  }
  bool message(const mcap::Message& r, std::uint64_t) override {
    add("Message", {{"channel_id", n(r.channel_id)}, {"data", bytesOf(r.data, r.size)}, {"log_time", n(r.log_time)},
                    {"publish_time", n(r.publish_time)}, {"sequence", n(r.sequence)}});
    return true;
  }
  void chunkIndex(const mcap::ChunkIndex& r, std::uint64_t) override {
    add("ChunkIndex", {{"chunk_length", n(r.chunk_length)}, {"chunk_start_offset", n(r.chunk_start_offset)},
                       {"compressed_size", n(r.compressed_size)}, {"compression", r.compression},
                       {"message_end_time", n(r.message_end_time)}, {"message_index_length", n(r.message_index_length)},
                       {"message_index_offsets", idMapOf(r.message_index_offsets)},
                       {"message_start_time", n(r.message_start_time)}, {"uncompressed_size", n(r.uncompressed_size)}});
  }
  bool wantsAttachmentData() const override { return true; }
  void attachment(const mcap::Attachment& r, std::uint64_t) override {
    add("Attachment", {{"create_time", n(r.create_time)}, {"data", bytesOf(r.data)}, {"log_time", n(r.log_time)},
                       {"media_type", r.media_type}, {"name", r.name}});
  }
  void attachmentIndex(const mcap::AttachmentIndex& r, std::uint64_t) override {
    add("AttachmentIndex", {{"create_time", n(r.create_time)}, {"data_size", n(r.data_size)}, {"length", n(r.length)},
                            {"log_time", n(r.log_time)}, {"media_type", r.media_type}, {"name", r.name}, {"offset", n(r.offset)}});
  }
  void statistics(const mcap::Statistics& r, std::uint64_t) override {
    add("Statistics", {{"attachment_count", n(r.attachment_count)}, {"channel_count", n(r.channel_count)},
                       {"channel_message_counts", idMapOf(r.channel_message_counts)}, {"chunk_count", n(r.chunk_count)},
                       {"message_count", n(r.message_count)}, {"message_end_time", n(r.message_end_time)},
                       {"message_start_time", n(r.message_start_time)}, {"metadata_count", n(r.metadata_count)},
                       {"schema_count", n(r.schema_count)}});
  }
  void metadata(const mcap::Metadata& r, std::uint64_t) override { add("Metadata", {{"metadata", mapOf(r.metadata)}, {"name", r.name}}); }
  void metadataIndex(const mcap::MetadataIndex& r, std::uint64_t) override {
    add("MetadataIndex", {{"length", n(r.length)}, {"name", r.name}, {"offset", n(r.offset)}});
  }
  void summaryOffset(const mcap::SummaryOffset& r, std::uint64_t) override {
    add("SummaryOffset", {{"group_length", n(r.group_length)}, {"group_opcode", n(r.group_opcode)}, {"group_start", n(r.group_start)}});
  }
  void dataEnd(const mcap::DataEnd& r, std::uint64_t) override { add("DataEnd", {{"data_section_crc", n(r.data_section_crc)}}); }

 private:
  void add(const char* type, std::vector<std::pair<std::string, json>> fields) {
    json f = json::array();
    for (auto& [name, value] : fields) f.push_back(json::array({name, value}));
    records.push_back({{"type", type}, {"fields", f}});
  }
};

// Offsets of the top-level records and of the chunks (for the absurd-length copies).
class Offsets : public mcap::Visitor {
 public:
  std::vector<std::uint64_t> records, chunks;
  void header(const mcap::Header&, std::uint64_t at) override { records.push_back(at); }
  void schema(const mcap::Schema&, std::uint64_t at) override { add(at); }
  void channel(const mcap::Channel&, std::uint64_t at) override { add(at); }
  bool message(const mcap::Message&, std::uint64_t at) override { add(at); return true; }
  bool chunk(const mcap::Chunk&, std::uint64_t at) override { chunks.push_back(at); records.push_back(at); in_chunk_ = true; return true; }
  void chunkEnd(std::uint64_t) override { in_chunk_ = false; }
  void dataEnd(const mcap::DataEnd&, std::uint64_t at) override { records.push_back(at); }
  void statistics(const mcap::Statistics&, std::uint64_t at) override { records.push_back(at); }
  void summaryOffset(const mcap::SummaryOffset&, std::uint64_t at) override { records.push_back(at); }

 private:
  void add(std::uint64_t at) { if (!in_chunk_) records.push_back(at); }
  bool in_chunk_ = false;
};

std::string slurp(const fs::path& p) { return io::readWholeFile(p); }

std::vector<fs::path> conformanceFiles(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file() && e.path().extension() == ".mcap") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool isLfsPointer(const std::string& bytes) { return bytes.rfind("version https://git-lfs", 0) == 0; }

// Reads `bytes` as `name`; "" when it is accepted, else the IoError's location (or a failure).
std::string refusal(const std::string& name, std::string bytes) {
  mcap::MemorySource source(name, std::move(bytes));
  mcap::Visitor nothing;
  try {
    mcap::readRecords(source, nothing);
  } catch (const io::IoError& e) {
    EXPECT_EQ(e.file(), name);
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
    return e.location().empty() ? "(no location)" : e.location();
  }
  return "";
}

// The conformance files to read, each with its JSON beside it: the shared file when it holds
// content, else (some copies of the shared data hold Git LFS pointers) the file rebuilt from its
// JSON by rebuild_mcap_conformance.py. The rebuilt bytes carry the JSON's data section and summary
// CRCs, which the reader checks, and the script fails unless each rebuilt file has the SHA-256 and
// size its LFS pointer names: what is read is byte for byte the suite's original file.
struct ConformanceSet {
  std::vector<fs::path> files;
  std::size_t rebuilt = 0;
};
const ConformanceSet& conformanceSet(const fs::path& root) {
  static const ConformanceSet set = [&] {
    ConformanceSet s;
    const fs::path rebuilt = test::freshTempDir("mcap_conformance_rebuilt");
    bool rebuilt_done = false;
    for (const fs::path& file : conformanceFiles(root)) {
      if (!fs::exists(fs::path(file).replace_extension(".json"))) continue;
      if (!isLfsPointer(slurp(file))) {
        s.files.push_back(file);
        continue;
      }
      if (!rebuilt_done) {
        const std::string command = "/usr/bin/python3 " + std::string(MAPSTATION_MCAP_CONFORMANCE_REBUILDER) + " " +
                                    root.string() + " " + rebuilt.string() + " > /dev/null";
        if (std::system(command.c_str()) != 0) throw std::runtime_error("rebuild_mcap_conformance.py failed");
        rebuilt_done = true;
      }
      s.files.push_back(rebuilt / fs::relative(file, root));
      ++s.rebuilt;
    }
    return s;
  }();
  return set;
}

// What the robustness tests cut and flip: the MCAP files write_ros2_bags.py writes (zstd, lz4 and
// uncompressed chunks, unchunked, attachment, metadata, with and without summary) and the
// conformance files that hold content.
const std::vector<std::pair<std::string, std::string>>& robustnessCorpus() {
  static const std::vector<std::pair<std::string, std::string>> corpus = [] {
    std::vector<std::pair<std::string, std::string>> c;
    const fs::path dir = test::freshTempDir("mcap_generated");
    if (std::system(("/usr/bin/python3 " + std::string(MAPSTATION_ROS2_BAG_WRITER) + " " + dir.string()).c_str()) != 0) {
      throw std::runtime_error("write_ros2_bags.py failed");
    }
    for (const char* name : {"zstd.mcap", "lz4.mcap", "plain.mcap", "unchunked.mcap", "unchunked_summary.mcap"}) {
      c.emplace_back((dir / name).string(), slurp(dir / name));
    }
    if (const auto root = test::sharedDataRoot(); root && fs::exists(*root / "mcap_conformance")) {
      for (const fs::path& f : conformanceSet(*root / "mcap_conformance").files) c.emplace_back(f.string(), slurp(f));
    }
    return c;
  }();
  return corpus;
}

}  // namespace

TEST(McapConformance, EveryFileReadsAsItsJsonSays) {
  MAPSTATION_SHARED_DATA_OR_SKIP(root, "mcap_conformance");
  const ConformanceSet& set = conformanceSet(root);
  ASSERT_GE(set.files.size(), 400u);
  for (const fs::path& file : set.files) {
    SCOPED_TRACE(file.string());
    const json expected = json::parse(slurp(fs::path(file).replace_extension(".json")))["records"];
    mcap::FileSource source(file);
    JsonRecords got;
    ASSERT_NO_THROW(mcap::readRecords(source, got));
    ASSERT_EQ(got.records.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(got.records[i], expected[i]) << "record " << i;
    // The summary as the bag reader sees it holds the summary's channels.
    const mcap::Summary summary = mcap::readSummary(source);
    std::size_t summary_channels = 0;
    bool after_end = false;
    for (const json& r : expected) {
      if (r["type"] == "DataEnd") after_end = true;
      if (after_end && r["type"] == "Channel") ++summary_channels;
    }
    EXPECT_EQ(summary.channels.size(), summary_channels);
  }
  if (set.rebuilt > 0) {
    std::cout << "[ info ] " << set.rebuilt << " of " << set.files.size()
              << " shared conformance files are Git LFS pointers: read as rebuilt from their JSON\n";
  }
}

// The ROS 2 MCAP files of write_ros2_bags.py at the record level: every message (channel,
// sequence, log and publish time, bytes), the attachment and the metadata as written.
TEST(McapConformance, GeneratedRos2FilesAtRecordLevel) {
  const fs::path dir = test::freshTempDir("mcap_generated_records");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + std::string(MAPSTATION_ROS2_BAG_WRITER) + " " + dir.string()).c_str()), 0);
  const json expected = json::parse(slurp(dir / "expected.json"));
  for (const char* name : {"zstd.mcap", "lz4.mcap", "plain.mcap", "unchunked.mcap", "unchunked_summary.mcap"}) {
    SCOPED_TRACE(name);
    mcap::FileSource source(dir / name);
    JsonRecords got;
    ASSERT_NO_THROW(mcap::readRecords(source, got));
    std::vector<json> messages, attachments, metadata;
    for (const json& r : got.records) {
      if (r["type"] == "Message") messages.push_back(r["fields"]);
      if (r["type"] == "Attachment") attachments.push_back(r["fields"]);
      if (r["type"] == "Metadata") metadata.push_back(r["fields"]);
    }
    ASSERT_EQ(messages.size(), expected["messages"].size());
    std::map<std::string, std::uint32_t> sequence;
    for (std::size_t i = 0; i < messages.size(); ++i) {
      const json& want = expected["messages"][i];
      const std::string topic = want["topic"];
      const std::uint64_t log_time = want["log_time"];
      std::string hex;
      for (const json& b : messages[i][1][1]) {
        char h[3];
        std::snprintf(h, sizeof h, "%02x", std::stoi(b.get<std::string>()));
        hex += h;
      }
      EXPECT_EQ(messages[i][0][1], topic == "/livox/points" ? "1" : "2") << i;
      EXPECT_EQ(hex, want["data"]) << i;
      EXPECT_EQ(messages[i][2][1], n(log_time)) << i;
      EXPECT_EQ(messages[i][3][1], n(log_time - 1000)) << i;
      EXPECT_EQ(messages[i][4][1], n(++sequence[topic])) << i;
    }
    const bool extras = std::string(name) == "zstd.mcap";
    ASSERT_EQ(attachments.size(), extras ? 1u : 0u);
    ASSERT_EQ(metadata.size(), extras ? 1u : 0u);
    if (extras) {
      EXPECT_EQ(attachments[0][4][1], "calibration.yaml");
      EXPECT_EQ(attachments[0][3][1], "application/yaml");
      EXPECT_EQ(attachments[0][1][1].size(), 26u);
      EXPECT_EQ(metadata[0][0][1], json({{"ros_distro", "jazzy"}, {"storage", "mcap"}}));
    }
  }
}

TEST(McapRobustness, TruncatedCopiesAreRefusedNamingFileAndOffset) {
  std::size_t cuts = 0;
  for (const auto& [name, bytes] : robustnessCorpus()) {
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
      const std::string where = refusal(name, bytes.substr(0, cut));
      ASSERT_EQ(where.rfind("byte ", 0), 0u) << name << " cut at " << cut << ": " << where;
      ++cuts;
    }
  }
  EXPECT_GT(cuts, 30000u);
  std::cout << "[ info ] " << cuts << " truncated copies of " << robustnessCorpus().size() << " files refused\n";
}

TEST(McapRobustness, FlippedBytesAreRefused) {
  // Every byte of these files is covered by a CRC (data section, chunk, attachment, summary) or
  // is structure the reader checks, so any flip must be refused.
  for (const auto& [name, bytes] : robustnessCorpus()) {
    EXPECT_EQ(refusal(name, bytes), "") << name;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      std::string copy = bytes;
      copy[i] = static_cast<char>(copy[i] ^ 0x5A);
      const std::string where = refusal(name, copy);
      ASSERT_EQ(where.rfind("byte ", 0), 0u) << name << " flipped at " << i << ": '" << where << "'";
    }
  }
}

// A compressed chunk claiming as much as its codec could expand it to (zstd 32768x) is refused
// after decompressing what it really holds, without allocating the claim.
TEST(McapRobustness, ClaimedUncompressedSizeIsNotAllocatedUpFront) {
  auto load64 = [](const std::string& s, std::uint64_t at) {
    std::uint64_t v = 0;
    for (int k = 7; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
    return v;
  };
  auto put64 = [](std::string& s, std::uint64_t at, std::uint64_t v) {
    for (int k = 0; k < 8; ++k) s[at + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
  };
  std::size_t chunks = 0;
  for (const auto& [name, bytes] : robustnessCorpus()) {
    const bool zstd = name.find("zstd.mcap") != std::string::npos, lz4 = name.find("lz4.mcap") != std::string::npos;
    if (!zstd && !lz4) continue;
    mcap::MemorySource source(name, bytes);
    Offsets offsets;
    mcap::readRecords(source, offsets);
    for (std::uint64_t at : offsets.chunks) {
      const std::uint64_t compression_length = load64(bytes, at + 9 + 28) & 0xFFFFFFFFu;
      const std::uint64_t records_size = load64(bytes, at + 9 + 32 + compression_length);
      const std::uint64_t claim = std::min<std::uint64_t>(std::uint64_t{1} << 30, records_size * (zstd ? 32768 : 256));
      std::string copy = bytes;
      put64(copy, at + 9 + 16, claim);
      g_largest_allocation = 0;
      g_watch_allocations = true;
      const std::string where = refusal(name, copy);
      g_watch_allocations = false;
      EXPECT_EQ(where.rfind("byte ", 0), 0u) << name << " chunk at " << at;
      // (the file's copy and the first output buffer, at least 64 KiB, are allowed for)
      const std::uint64_t allowed = std::max<std::uint64_t>(claim / 4, copy.size() + (std::uint64_t{1} << 20));
      EXPECT_LT(g_largest_allocation.load(), allowed) << name << " chunk at " << at << " claiming " << claim;
      ++chunks;
    }
  }
  EXPECT_GT(chunks, 1u);
}

TEST(McapRobustness, AbsurdLengthsAreRefusedWithoutHugeAllocations) {
  auto put64 = [](std::string& s, std::uint64_t at, std::uint64_t v) {
    for (int k = 0; k < 8; ++k) s[at + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
  };
  std::size_t copies = 0;
  for (const auto& [name, bytes] : robustnessCorpus()) {
    mcap::MemorySource source(name, bytes);
    Offsets offsets;
    mcap::readRecords(source, offsets);
    for (std::uint64_t absurd : {std::uint64_t{1} << 40, ~std::uint64_t{0}, ~std::uint64_t{0} - 8, std::uint64_t{1} << 62}) {
      for (std::uint64_t at : offsets.records) {
        std::string copy = bytes;
        put64(copy, at + 1, absurd);  // the record's content length
        EXPECT_EQ(refusal(name, copy).rfind("byte ", 0), 0u) << name << " record at " << at;
        ++copies;
      }
      for (std::uint64_t at : offsets.chunks) {
        for (std::uint64_t field : {9u + 16u, 9u + 28u}) {  // uncompressed_size, compression length
          std::string copy = bytes;
          put64(copy, at + field, absurd);
          EXPECT_EQ(refusal(name, copy).rfind("byte ", 0), 0u) << name << " chunk at " << at;
          ++copies;
        }
      }
    }
  }
  EXPECT_GT(copies, 100u);
}
