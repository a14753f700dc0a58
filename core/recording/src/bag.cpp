// Recognising a recording and choosing its reader; the `info` description every format shares.
#include "mapstation/recording/bag.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "bag_formats.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::recording {
namespace {

enum class Magic { None, Ros1, Mcap, Sqlite };

// The first bytes of each storage: ROS 1 bag version line, MCAP magic, SQLite3 header string.
constexpr char kRos1Magic[] = "#ROSBAG V2.0\n";
constexpr unsigned char kMcapMagic[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr char kSqliteMagic[] = "SQLite format 3";  // followed by a NUL

Magic magicOf(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Magic::None;
  std::array<char, 16> head{};
  in.read(head.data(), head.size());
  const auto got = static_cast<std::size_t>(in.gcount());
  if (got >= sizeof(kRos1Magic) - 1 && std::memcmp(head.data(), kRos1Magic, sizeof(kRos1Magic) - 1) == 0) {
    return Magic::Ros1;
  }
  if (got >= sizeof(kMcapMagic) && std::memcmp(head.data(), kMcapMagic, sizeof(kMcapMagic)) == 0) return Magic::Mcap;
  if (got >= sizeof(kSqliteMagic) && std::memcmp(head.data(), kSqliteMagic, sizeof(kSqliteMagic)) == 0) {
    return Magic::Sqlite;
  }
  return Magic::None;
}

// The storage files of a ROS 2 bag folder (rosbag2 writes NAME_0.db3 or NAME_0.mcap, split bags
// add _1, _2 ...; we read one file, so a split bag is refused naming its parts).
std::vector<std::filesystem::path> storageFilesIn(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = entry.path().extension().string();
    if (ext == ".db3" || ext == ".mcap") found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::filesystem::path storageFileOf(const std::filesystem::path& path) {
  if (!std::filesystem::is_directory(path)) return path;
  const auto files = storageFilesIn(path);
  if (files.empty()) {
    io::fail(path, "is a folder without a .db3 or .mcap file (a ROS 2 bag folder holds metadata.yaml and one)");
  }
  if (files.size() > 1) {
    std::string names;
    for (const auto& f : files) names += (names.empty() ? "" : ", ") + f.filename().string();
    io::fail(path, "holds " + std::to_string(files.size()) + " storage files (" + names +
                       "); a split bag is not read yet: give one of them");
  }
  return files.front();
}

std::string seconds(double ns) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << ns * 1e-9;
  return s.str();
}

// b - a in nanoseconds, without overflow for any pair of stamps a bag may hold.
double span(std::int64_t a, std::int64_t b) { return double(b) - double(a); }

}  // namespace

const char* bagFormatName(BagFormat format) {
  switch (format) {
    case BagFormat::Ros1: return "ROS 1 bag";
    case BagFormat::Ros2Sqlite: return "ROS 2 bag (SQLite3)";
    case BagFormat::Ros2Mcap: return "ROS 2 bag (MCAP)";
  }
  return "?";
}

bool looksLikeBag(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return std::filesystem::exists(path / "metadata.yaml", ec) || storageFilesIn(path).size() == 1;
  }
  return magicOf(path) != Magic::None;
}

std::unique_ptr<BagReader> openBag(const std::filesystem::path& path) {
  const std::filesystem::path file = storageFileOf(path);
  io::fileSizeOrFail(file);  // "does not exist" / "is not a file" before anything else
  switch (magicOf(file)) {
    case Magic::Ros1: return detail::openRos1Bag(file);
    case Magic::Mcap: return detail::openMcapBag(file);
    case Magic::Sqlite: return detail::openSqliteBag(file);
    case Magic::None: break;
  }
  io::failAtByte(file, 0,
                 "is not a recording MapStation reads (expected a ROS 1 bag '#ROSBAG V2.0', an MCAP file or a "
                 "ROS 2 SQLite3 bag)");
}

std::string describeBag(const BagReader& bag) {
  std::ostringstream out;
  std::int64_t first = 0, last = 0;
  std::uint64_t messages = 0;
  for (const BagTopic& t : bag.topics()) {
    if (t.message_count == 0) continue;
    first = messages == 0 ? t.first_time_ns : std::min(first, t.first_time_ns);
    last = messages == 0 ? t.last_time_ns : std::max(last, t.last_time_ns);
    messages += t.message_count;
  }
  out << "file: " << bag.file().string() << "\n";
  out << "format: " << bagFormatName(bag.format()) << "\n";
  out << "messages: " << messages << " on " << bag.topics().size() << " topics\n";
  if (messages > 0) {
    out << "time span: " << seconds(double(first)) << " .. " << seconds(double(last)) << " s (" << seconds(span(first, last))
        << " s)\n";
  }
  for (const BagTopic& t : bag.topics()) {
    out << "topic: " << t.name << "  " << t.type << "  " << t.message_count << " messages";
    if (t.message_count > 1 && t.last_time_ns > t.first_time_ns) {
      const double rate = double(t.message_count - 1) / (span(t.first_time_ns, t.last_time_ns) * 1e-9);
      out << "  " << std::fixed << std::setprecision(1) << rate << " Hz";
      out.unsetf(std::ios::fixed);
    }
    out << "\n";
  }
  for (const std::string& w : bag.warnings()) out << "warning: " << w << "\n";
  return out.str();
}

}  // namespace mapstation::recording
