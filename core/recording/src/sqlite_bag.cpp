// ROS 2 bags in SQLite3 storage (rosbag2's .db3, Foxy to Jazzy), opened read-only: the topics
// table (id, name, type, serialization_format, offered_qos_profiles[, type_description_hash]),
// the messages table (id, topic_id, timestamp, data) and, from Jazzy on, message_definitions
// (topic_type, encoding, encoded_message_definition). Counts and time spans come from SQL
// aggregates; messages are streamed row by row in timestamp order.
#include <sqlite3.h>

#include <algorithm>
#include <map>
#include <set>

#include "bag_formats.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::recording::detail {
namespace {

namespace fs = std::filesystem;

class Statement {
 public:
  Statement(sqlite3* db, const fs::path& file, const std::string& sql) : file_(file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      const std::string message = sqlite3_errmsg(db);
      sqlite3_finalize(stmt_);
      stmt_ = nullptr;
      io::fail(file, "is not a readable rosbag2 SQLite3 bag (" + message + ")");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // True while there is a row; a failure names `where` (e.g. the last row read).
  bool step(const std::string& where = "") {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw io::IoError(file_, where, std::string("SQLite3 error while reading the bag: ") + sqlite3_errmsg(sqlite3_db_handle(stmt_)) +
                                        " (the file is corrupt or truncated)");
  }
  sqlite3_int64 integer(int column) const { return sqlite3_column_int64(stmt_, column); }
  int type(int column) const { return sqlite3_column_type(stmt_, column); }
  std::string text(int column) const {
    const auto* p = sqlite3_column_text(stmt_, column);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
  }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  fs::path file_;
  sqlite3_stmt* stmt_ = nullptr;
};

class SqliteBag final : public BagReader {
 public:
  explicit SqliteBag(const fs::path& file) : file_(file) {
    // Read-only, and never creating anything: the user's bag stays as it is.
    if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      io::fail(file, "cannot be opened as an SQLite3 database (" + message + ")");
    }
    try {
      load();
    } catch (...) {
      sqlite3_close(db_);
      db_ = nullptr;
      throw;
    }
  }
  ~SqliteBag() override { sqlite3_close(db_); }

  BagFormat format() const override { return BagFormat::Ros2Sqlite; }
  const fs::path& file() const override { return file_; }
  const std::vector<BagTopic>& topics() const override { return topics_; }

  void readMessages(const std::vector<std::string>& topic_names,
                    const std::function<bool(const BagMessage&)>& visit) override {
    std::string ids;
    for (const auto& [id, index] : topic_index_) {
      const std::string& name = topics_[index].name;
      if (!topic_names.empty() && std::find(topic_names.begin(), topic_names.end(), name) == topic_names.end()) continue;
      ids += (ids.empty() ? "" : ",") + std::to_string(id);
    }
    if (ids.empty()) return;
    Statement q(db_, file_, "SELECT id, topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids + ") ORDER BY " +
                                (timestamp_index_ ? "timestamp, id" : "id"));
    std::string last = "";
    while (q.step(last)) {
      const sqlite3_int64 row = q.integer(0);
      const std::string where = "row " + std::to_string(row);
      last = "after " + where;
      const auto it = topic_index_.find(q.integer(1));
      if (it == topic_index_.end()) throw io::IoError(file_, where, "message on an unknown topic id");
      if (q.type(3) != SQLITE_BLOB && q.type(3) != SQLITE_NULL) {
        throw io::IoError(file_, where, "message data is not a blob");
      }
      if (q.type(2) != SQLITE_INTEGER) throw io::IoError(file_, where, "message timestamp is not an integer");
      BagMessage m;
      m.topic = &topics_[it->second];
      m.log_time_ns = q.integer(2);
      m.data = static_cast<const std::uint8_t*>(sqlite3_column_blob(q.get(), 3));
      m.size = static_cast<std::size_t>(sqlite3_column_bytes(q.get(), 3));
      m.location = static_cast<std::uint64_t>(row);
      if (!visit(m)) return;
    }
  }

 private:
  void load() {
    std::set<std::string> tables, indexes_on_timestamp;
    {
      Statement q(db_, file_, "SELECT type, name, tbl_name, sql FROM sqlite_master");
      while (q.step()) {
        if (q.text(0) == "table") tables.insert(q.text(1));
        if (q.text(0) == "index" && q.text(2) == "messages" && q.text(3).find("timestamp") != std::string::npos) timestamp_index_ = true;
      }
    }
    if (!tables.count("topics") || !tables.count("messages")) {
      io::fail(file_, "is an SQLite3 database but not a rosbag2 bag (it has no 'topics' and 'messages' tables)");
    }
    std::map<std::string, std::string> definitions;  // type -> ros2msg definition (Jazzy and later)
    if (tables.count("message_definitions")) {
      Statement q(db_, file_, "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions");
      while (q.step()) {
        if (q.text(1) == "ros2msg") definitions[q.text(0)] = q.text(2);
      }
    }
    {
      Statement q(db_, file_, "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
      while (q.step()) {
        if (q.text(3) != "cdr") continue;  // rosbag2 writes CDR; anything else is not ours to decode
        BagTopic t;
        t.name = q.text(1);
        t.type = q.text(2);
        t.encoding = MessageEncoding::Cdr;
        t.format = BagFormat::Ros2Sqlite;
        const auto d = definitions.find(t.type);
        if (d != definitions.end()) t.definition = d->second;
        topic_index_[q.integer(0)] = topics_.size();
        topics_.push_back(std::move(t));
      }
    }
    Statement q(db_, file_, "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id");
    while (q.step()) {
      const auto it = topic_index_.find(q.integer(0));
      if (it == topic_index_.end()) continue;
      BagTopic& t = topics_[it->second];
      t.message_count = static_cast<std::uint64_t>(q.integer(1));
      t.first_time_ns = q.integer(2);
      t.last_time_ns = q.integer(3);
    }
  }

  fs::path file_;
  sqlite3* db_ = nullptr;
  bool timestamp_index_ = false;
  std::vector<BagTopic> topics_;
  std::map<sqlite3_int64, std::size_t> topic_index_;
};

}  // namespace

std::unique_ptr<BagReader> openSqliteBag(const std::filesystem::path& file) { return std::make_unique<SqliteBag>(file); }

}  // namespace mapstation::recording::detail
