// A session from a ROS 1 / ROS 2 recording (see bag_session.hpp).
#include "mapstation/session/bag_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "mapstation/io/error.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/recording/bag.hpp"
#include "mapstation/recording/messages.hpp"
#include "mapstation/session/new_session.hpp"

namespace mapstation::session {
namespace {

namespace fs = std::filesystem;
using recording::BagTopic;
using recording::MessageKind;

std::string topicLine(const BagTopic& t) {
  return t.name + " (" + t.type + ", " + std::to_string(t.message_count) + " messages)";
}

std::string topicList(const std::vector<const BagTopic*>& topics) {
  std::string out;
  for (const BagTopic* t : topics) out += (out.empty() ? "" : ", ") + topicLine(*t);
  return out;
}

bool isImuKind(MessageKind kind) { return kind == MessageKind::Imu; }

// The topic named `wanted`, or the only one of the right kind. `what` is "LiDAR" or "IMU".
const BagTopic* chooseTopic(const recording::BagReader& bag, const std::string& wanted, bool (*fits)(MessageKind),
                            const std::string& what, const std::string& kinds, const std::string& flag,
                            bool required) {
  std::vector<const BagTopic*> all, candidates;
  for (const BagTopic& t : bag.topics()) {
    all.push_back(&t);
    if (fits(recording::messageKind(t.type))) candidates.push_back(&t);
  }
  if (!wanted.empty()) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const BagTopic* t) { return t->name == wanted; });
    if (it == all.end()) {
      io::fail(bag.file(), "has no topic '" + wanted + "' (" + flag + "); its topics: " +
                               (all.empty() ? std::string("none") : topicList(all)));
    }
    if (!fits(recording::messageKind((*it)->type))) {
      const std::string article = what == "IMU" ? "an " : "a ";
      io::fail(bag.file(), "topic '" + wanted + "' (" + (*it)->type + ") is not " + article + what + " topic (" + kinds +
                               ")" + (candidates.empty() ? std::string() : "; " + what + " topics: " + topicList(candidates)));
    }
    return *it;
  }
  // Topics without messages do not count as a choice when others have some.
  std::vector<const BagTopic*> with_messages;
  for (const BagTopic* t : candidates) {
    if (t->message_count > 0) with_messages.push_back(t);
  }
  if (!with_messages.empty()) candidates = with_messages;
  if (candidates.empty()) {
    if (!required) return nullptr;
    io::fail(bag.file(), "has no " + what + " topic (" + kinds + "); its topics: " +
                             (all.empty() ? std::string("none") : topicList(all)));
  }
  if (candidates.size() > 1) {
    io::fail(bag.file(), "has " + std::to_string(candidates.size()) + " " + what + " topics: " + topicList(candidates) +
                             "; choose one with " + flag);
  }
  return candidates.front();
}

std::string scanName(std::size_t index, const char* prefix = "") {
  char name[40];
  std::snprintf(name, sizeof name, "%s%06zu.pcd", prefix, index);
  return name;
}

// Removes a folder of ours when the work fails, unless it was kept (committed).
class TemporaryFolder {
 public:
  explicit TemporaryFolder(fs::path path) : path_(std::move(path)) {}
  ~TemporaryFolder() {
    if (!kept_) {
      std::error_code ignored;
      fs::remove_all(path_, ignored);
    }
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }
  void keep() { kept_ = true; }

 private:
  fs::path path_;
  bool kept_ = false;
};

struct WrittenScan {
  double stamp = 0.0;
  double t_begin = 0.0, t_end = 0.0;
  std::string frame_id;
  std::size_t arrival = 0;  // index of the file in the temporary folder
};

// Whether `session_file` is a session made by createSessionFromBag (settings.new.bag is set).
bool writtenFromBag(const fs::path& session_file) {
  std::error_code ec;
  if (!fs::exists(session_file, ec)) return false;
  try {
    const Session s = loadSession(session_file);
    return s.settings.contains("new") && s.settings["new"].is_object() && s.settings["new"].contains("bag");
  } catch (const io::IoError&) {
    return false;
  }
}

// The file every folder this code writes (scans.partial, then scans/, then scans.old) carries, so
// that a folder of that name someone else made is never removed.
constexpr const char* kOurMarker = ".mapstation-new-bag";

bool carriesMarker(const fs::path& folder) {
  std::error_code ec;
  return fs::is_regular_file(folder / kOurMarker, ec);
}

// Whether `session_file` is a bag session whose imu_file is imu.csv (so that imu.csv is ours).
bool imuWrittenFromBag(const fs::path& session_file) {
  if (!writtenFromBag(session_file)) return false;
  try {
    return loadSession(session_file).imu_file == kSessionImuFileName;
  } catch (const io::IoError&) {
    return false;
  }
}

bool finiteSample(const geometry::ImuSample& s) {
  return std::isfinite(s.t) && s.gyro.allFinite() && s.acc.allFinite();
}

}  // namespace

std::string BagSessionOptions::validate() const {
  if (session_dir.empty()) return "no session folder given";
  if (bag.empty()) return "no recording given";
  return "";
}

std::string BagSessionResult::summary() const {
  std::ostringstream s;
  s << (replaced_existing ? "replaced " : "created ") << session_file.string() << "\n";
  s << "  recording: " << bag_format << "\n";
  s << "  scans: " << session.scans.size() << " from " << lidar_topic << " (" << lidar_type << "), " << points
    << " points, written as " << kBagScanFolder << "/*.pcd";
  if (dropped_non_finite) s << "; " << dropped_non_finite << " NaN/Inf points left out";
  if (empty_messages) s << "; " << empty_messages << " messages without points skipped";
  s << "\n";
  s << "  per-point time: " << scans_with_point_time << " of " << session.scans.size() << " scans\n";
  if (!session.scans.empty()) {
    char span[96];
    std::snprintf(span, sizeof span, "%.3f .. %.3f s", session.scans.front().t_begin, session.scans.back().t_end);
    s << "  scan times: " << span;
    if (reordered) s << " (" << reordered << " messages stored out of stamp order, sorted)";
    s << "\n";
  }
  if (duplicate_stamps) {
    s << "  warning: " << duplicate_stamps << " scans left out: their stamp repeats the scan before (the first kept)\n";
  }
  if (imu_topic.empty()) s << "  IMU: none" << (imu_skipped ? " (--no-imu)" : "") << "\n";
  else s << "  IMU: " << imu_samples << " samples from " << imu_topic << " written to " << session.imu_file << "\n";
  if (dropped_imu_non_finite) {
    s << "  warning: " << dropped_imu_non_finite << " IMU samples with NaN/Inf values left out\n";
  }
  if (replaced_existing) {
    s << "  the old session.json is kept as session.json.bak; its scans/ (and imu.csv) were replaced, so it no "
         "longer matches them\n";
  }
  return s.str();
}

BagSessionResult createSessionFromBag(const BagSessionOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument(problem);
  std::error_code ec;
  BagSessionResult result;
  result.session_file = options.session_dir / kSessionFileName;
  result.replaced_existing = existingSessionMayBeReplaced(options.session_dir, options.force);
  const fs::path scan_folder = options.session_dir / kBagScanFolder;
  const fs::path partial_folder = options.session_dir / (std::string(kBagScanFolder) + ".partial");
  const fs::path old_scans = options.session_dir / (std::string(kBagScanFolder) + ".old");
  // Left behind by an interrupted run: removed only when they carry our marker.
  for (const fs::path& leftover : {partial_folder, old_scans}) {
    if (fs::exists(leftover, ec) && !carriesMarker(leftover)) {
      io::fail(leftover, "already exists and was not made by `new --bag` (no " + std::string(kOurMarker) +
                             " in it); move it away or choose another session folder");
    }
  }
  if (fs::exists(scan_folder, ec)) {
    if (!options.force) io::fail(scan_folder, "already exists (use --force to replace it)");
    // --force replaces scans/ only when an earlier `new --bag` wrote it: it may hold someone's
    // own scan files otherwise.
    if (!writtenFromBag(result.session_file)) {
      io::fail(scan_folder, "already exists and was not written by `new --bag` (its session.json does not say so); "
                            "move it away or choose another session folder");
    }
  }

  // Checked before anything is written: the recording opens, the topics exist and fit.
  const std::unique_ptr<recording::BagReader> bag = recording::openBag(options.bag);
  const BagTopic* lidar = chooseTopic(*bag, options.lidar_topic, recording::isLidarKind, "LiDAR",
                                      "sensor_msgs/PointCloud2 or livox_ros_driver(2)/CustomMsg", "--lidar-topic", true);
  const BagTopic* imu = options.no_imu ? nullptr
                                       : chooseTopic(*bag, options.imu_topic, isImuKind, "IMU", "sensor_msgs/Imu",
                                                     "--imu-topic", false);
  result.imu_skipped = options.no_imu;
  const fs::path imu_file = options.session_dir / kSessionImuFileName;
  const fs::path imu_partial = options.session_dir / (std::string(kSessionImuFileName) + ".partial");
  const fs::path imu_old = options.session_dir / (std::string(kSessionImuFileName) + ".old");
  if (imu && fs::exists(imu_file, ec) && !(options.force && imuWrittenFromBag(result.session_file))) {
    io::fail(imu_file, options.force ? "already exists and was not written by `new --bag` (no bag session names it); "
                                       "move it away, give --no-imu or choose another session folder"
                                     : "already exists (use --force to replace it, or --no-imu)");
  }
  const recording::MessageDecoder lidar_decoder(*lidar, bag->file());
  std::optional<recording::MessageDecoder> imu_decoder;
  if (imu) imu_decoder.emplace(*imu, bag->file());
  result.bag_format = recording::bagFormatName(bag->format());
  result.lidar_topic = lidar->name;
  result.lidar_type = lidar->type;
  if (imu) result.imu_topic = imu->name;

  const bool had_folder = fs::exists(options.session_dir, ec);
  fs::create_directories(options.session_dir, ec);
  if (ec) io::fail(options.session_dir, "cannot create the session folder: " + ec.message());
  // A folder we made is removed again if the work fails (fs::remove takes empty folders only).
  struct RemoveIfEmpty {
    fs::path folder;
    bool active;
    ~RemoveIfEmpty() {
      std::error_code ignored;
      if (active) fs::remove(folder, ignored);
    }
  } new_folder{options.session_dir, !had_folder};
  TemporaryFolder incoming(partial_folder);
  fs::remove_all(incoming.path(), ec);  // ours (checked above)
  fs::create_directories(incoming.path(), ec);
  if (ec) io::fail(incoming.path(), "cannot create the folder: " + ec.message());
  {
    std::ofstream marker(incoming.path() / kOurMarker);
    marker << "written by mapstation new --bag; this folder may be replaced by the next `new --bag --force`\n";
    if (!marker) io::fail(incoming.path() / kOurMarker, "cannot write");
  }

  std::vector<WrittenScan> written;
  geometry::ImuStream imu_samples;
  std::size_t lidar_messages = 0;
  std::vector<std::string> topics = {lidar->name};
  if (imu) topics.push_back(imu->name);
  io::CloudWriteOptions pcd;
  pcd.pcd_encoding = io::PcdEncoding::Binary;
  bag->readMessages(topics, [&](const recording::BagMessage& message) {
    if (message.topic == lidar) {
      recording::LidarScan scan = lidar_decoder.decodeLidar(message);
      ++lidar_messages;
      result.dropped_non_finite += scan.dropped_non_finite + scan.cloud.removeNonFinite();
      if (scan.cloud.empty()) {
        ++result.empty_messages;
      } else {
        WrittenScan w;
        w.stamp = w.t_begin = w.t_end = scan.stamp;
        w.frame_id = scan.frame_id;
        w.arrival = written.size();
        if (scan.cloud.hasTime()) {
          // Per-point time as the offset from the earliest point; the scan spans its points.
          double first = INFINITY, last = -INFINITY;
          for (double t : scan.cloud.time) {
            if (!std::isfinite(t)) continue;
            first = std::min(first, t);
            last = std::max(last, t);
          }
          if (first <= last) {
            for (double& t : scan.cloud.time) t -= first;
            w.t_begin = scan.stamp + first;
            w.t_end = scan.stamp + last;
            ++result.scans_with_point_time;
          } else {
            scan.cloud.time.clear();  // no finite time at all: as without
          }
        }
        result.points += scan.cloud.size();
        io::writePointCloud(incoming.path() / scanName(w.arrival, "m"), scan.cloud, pcd);
        written.push_back(std::move(w));
      }
      if (options.progress && lidar->message_count > 0 &&
          (lidar_messages % 10 == 0 || lidar_messages == lidar->message_count)) {
        options.progress->report(std::min(1.0, double(lidar_messages) / double(lidar->message_count)),
                                 "scan " + std::to_string(lidar_messages) + " of " + std::to_string(lidar->message_count));
      }
    } else if (imu && message.topic == imu) {
      const geometry::ImuSample sample = imu_decoder->decodeImu(message);
      if (finiteSample(sample)) imu_samples.push_back(sample);
      else ++result.dropped_imu_non_finite;
    }
    return true;
  });
  if (written.empty()) io::fail(bag->file(), "topic '" + lidar->name + "' holds no message with a finite point");
  result.warnings = bag->warnings();

  // Numbered in stamp order (stable: equal stamps keep the stored order).
  for (std::size_t i = 1; i < written.size(); ++i) result.reordered += written[i].stamp < written[i - 1].stamp;
  std::stable_sort(written.begin(), written.end(),
                   [](const WrittenScan& a, const WrittenScan& b) { return a.stamp < b.stamp; });
  // A scan whose stamp repeats the one before is left out (the first kept): the odometry needs
  // strictly increasing times.
  {
    std::vector<WrittenScan> kept;
    for (WrittenScan& w : written) {
      if (!kept.empty() && w.stamp == kept.back().stamp) {
        ++result.duplicate_stamps;
        fs::remove(incoming.path() / scanName(w.arrival, "m"), ec);
        continue;
      }
      kept.push_back(std::move(w));
    }
    written = std::move(kept);
  }
  for (std::size_t i = 0; i < written.size(); ++i) {
    fs::rename(incoming.path() / scanName(written[i].arrival, "m"), incoming.path() / scanName(i), ec);
    if (ec) io::fail(incoming.path() / scanName(written[i].arrival, "m"), "cannot rename: " + ec.message());
  }
  std::stable_sort(imu_samples.begin(), imu_samples.end(),
                   [](const geometry::ImuSample& a, const geometry::ImuSample& b) { return a.t < b.t; });

  Session& s = result.session;
  s.name = fs::absolute(options.session_dir).lexically_normal().filename().string();
  if (s.name.empty()) s.name = fs::absolute(options.session_dir).lexically_normal().parent_path().filename().string();
  for (std::size_t i = 0; i < written.size(); ++i) {
    Scan scan;
    scan.id = static_cast<ScanId>(i);
    scan.file = std::string(kBagScanFolder) + "/" + scanName(i);
    scan.t_begin = written[i].t_begin;
    scan.t_end = written[i].t_end;
    scan.sensor_id = written[i].frame_id;
    s.scans.push_back(std::move(scan));
  }
  nlohmann::json origin = {{"bag", fs::absolute(options.bag).lexically_normal().string()},
                           {"bag_format", result.bag_format},
                           {"lidar_topic", lidar->name},
                           {"lidar_type", lidar->type},
                           {"point_time", "offset_from_t_begin"}};
  if (imu && !imu_samples.empty()) origin["imu_topic"] = imu->name;
  s.settings["new"] = std::move(origin);

  if (imu && imu_samples.empty()) result.imu_topic.clear();  // an IMU topic without messages: no IMU
  // Commit: imu.csv.partial and scans.partial are written; the old imu.csv and scans/ (ours, under
  // --force) step aside as .old, the new ones move into place, then session.json is saved. A
  // failure anywhere puts the old ones back, so the old session.json never names a new file.
  struct RemoveFile {
    fs::path file;
    ~RemoveFile() {
      std::error_code ignored;
      if (!file.empty()) fs::remove(file, ignored);
    }
  } partial_imu;
  if (!imu_samples.empty()) {
    partial_imu.file = imu_partial;
    io::writeImu(imu_partial, imu_samples, io::ImuFormat::HdmappingCsv);
    s.imu_file = kSessionImuFileName;
    result.imu_samples = imu_samples.size();
  }
  const bool had_scans = fs::exists(scan_folder, ec);
  const bool replace_imu = !imu_samples.empty() && fs::exists(imu_file, ec);
  bool moved_scans = false, moved_imu = false, placed_imu = false;
  const auto restore = [&] {
    std::error_code ignored;
    if (placed_imu) fs::remove(imu_file, ignored);
    if (moved_imu) fs::rename(imu_old, imu_file, ignored);
    if (moved_scans) fs::rename(old_scans, scan_folder, ignored);
  };
  if (had_scans) {
    fs::remove_all(old_scans, ec);  // ours (checked above)
    fs::rename(scan_folder, old_scans, ec);
    if (ec) io::fail(scan_folder, "cannot move the old scans aside: " + ec.message());
    moved_scans = true;
  }
  fs::rename(incoming.path(), scan_folder, ec);
  if (ec) {
    restore();
    io::fail(scan_folder, "cannot move the scans into place: " + ec.message());
  }
  try {
    if (replace_imu) {
      fs::rename(imu_file, imu_old, ec);
      if (ec) io::fail(imu_file, "cannot move the old IMU file aside: " + ec.message());
      moved_imu = true;
    }
    if (!imu_samples.empty()) {
      fs::rename(imu_partial, imu_file, ec);
      if (ec) io::fail(imu_file, "cannot move the IMU file into place: " + ec.message());
      placed_imu = true;
      partial_imu.file.clear();
    }
    saveSession(s, options.session_dir);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(scan_folder, ignored);
    restore();
    throw;
  }
  incoming.keep();  // it is scans/ now
  if (had_scans) fs::remove_all(old_scans, ec);
  if (moved_imu) fs::remove(imu_old, ec);
  new_folder.active = false;
  return result;
}

}  // namespace mapstation::session
