// Benchmark (not a test): how fast core/recording reads recorded bags, from opening the file to
// decoded scans and IMU samples, as `mapstation new --bag` reads them: openBag, then readMessages
// over every topic, each LiDAR message through MessageDecoder::decodeLidar and each IMU message
// through decodeImu. The bags are written first by the test writers (write_bench_bags.py, run with
// /usr/bin/python3: ROS 1 bags by Debian's rosbag, MCAP and SQLite3 by write_ros2_bags.py's
// serializers), a seeded drive of PointCloud2 scans and IMU samples, the same drive in every bag.
//   bag_read_bench --work DIR [--scans 100] [--points 24000] [--repeats 3]
// For each bag: the best of --repeats runs (wall clock) of the container alone (readMessages,
// bytes untouched) and of reading + decoding, with that run's CPU time; the files are read once
// before timing, so they are in the page cache (disk speed is not measured). Fails (exit 1) when a
// bag yields other counts than written.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mapstation/recording/bag.hpp"
#include "mapstation/recording/messages.hpp"

namespace fs = std::filesystem;
namespace rec = mapstation::recording;

namespace {

double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct Expected {
  std::string file;
  std::size_t scans = 0, imu = 0, points = 0;
};

struct Pass {
  double open_s = 0.0, total_s = 0.0, cpu_s = 0.0;
  std::size_t lidar = 0, imu = 0, other = 0, points = 0, bytes = 0;
  double checksum = 0.0;  // keeps the decoded values alive
};

// One pass over the bag: open it, read every message, decode them when `decode`.
Pass readBag(const fs::path& path, bool decode) {
  Pass p;
  const double cpu0 = cpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<rec::BagReader> bag = rec::openBag(path);
  p.open_s = secondsSince(t0);
  std::map<const rec::BagTopic*, rec::MessageDecoder> decoders;
  for (const rec::BagTopic& topic : bag->topics()) {
    if (rec::messageKind(topic.type) != rec::MessageKind::Other) decoders.emplace(&topic, rec::MessageDecoder(topic, path));
  }
  bag->readMessages({}, [&](const rec::BagMessage& m) {
    p.bytes += m.size;
    const auto it = decoders.find(m.topic);
    const rec::MessageKind kind = it == decoders.end() ? rec::MessageKind::Other : it->second.kind();
    if (rec::isLidarKind(kind)) {
      ++p.lidar;
      if (decode) {
        const rec::LidarScan scan = it->second.decodeLidar(m);
        p.points += scan.cloud.points.size();
        if (!scan.cloud.points.empty()) p.checksum += scan.cloud.points.back().x() + scan.cloud.time.back();
      }
    } else if (kind == rec::MessageKind::Imu) {
      ++p.imu;
      if (decode) p.checksum += it->second.decodeImu(m).gyro.z();
    } else {
      ++p.other;
    }
    return true;
  });
  p.total_s = secondsSince(t0);
  p.cpu_s = cpuSeconds() - cpu0;
  return p;
}

Pass best(const fs::path& path, bool decode, int repeats) {
  Pass b;
  for (int k = 0; k < repeats; ++k) {
    const Pass p = readBag(path, decode);
    if (k == 0 || p.total_s < b.total_s) b = p;
  }
  return b;
}

std::string describeFormat(const fs::path& path) {
  const std::string stem = path.stem().string();
  std::string compression = stem.substr(stem.rfind('_') + 1);  // drive_lz4.bag: lz4
  if (compression == "none" || compression == "plain") compression = "uncompressed";
  if (path.extension() == ".bag") return "ROS 1 bag, " + compression + " chunks";
  if (path.extension() == ".mcap") return "MCAP, " + compression + " chunks";
  return "ROS 2 SQLite3 (Jazzy)";
}

}  // namespace

int main(int argc, char** argv) {
  fs::path work;
  int scans = 100, points = 24000, repeats = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", a.c_str());
      return 2;
    }
    if (a == "--work") work = argv[++i];
    else if (a == "--scans") scans = std::atoi(argv[++i]);
    else if (a == "--points") points = std::atoi(argv[++i]);
    else if (a == "--repeats") repeats = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bag_read_bench --work DIR [--scans 100] [--points 24000] [--repeats 3]\n");
      return 2;
    }
  }
  if (work.empty()) {
    std::fprintf(stderr, "usage: bag_read_bench --work DIR [--scans 100] [--points 24000] [--repeats 3]\n");
    return 2;
  }
  fs::create_directories(work);
  const fs::path listing = work / "bags.txt";
  const std::string command = std::string("/usr/bin/python3 '") + MAPSTATION_BENCH_BAG_WRITER + "' '" + work.string() +
                              "' --scans " + std::to_string(scans) + " --points " + std::to_string(points) + " > '" +
                              listing.string() + "'";
  const auto write_start = std::chrono::steady_clock::now();
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "bag_read_bench: the bag writer failed: %s (it needs /usr/bin/python3 with python3-rosbag, "
                 "python3-sensor-msgs and numpy)\n", command.c_str());
    return 1;
  }
  const double write_s = secondsSince(write_start);
  std::vector<Expected> bags;
  {
    std::ifstream in(listing);
    Expected e;
    while (in >> e.file >> e.scans >> e.imu >> e.points) bags.push_back(e);
  }
  if (bags.empty()) {
    std::fprintf(stderr, "bag_read_bench: %s lists no bags\n", listing.c_str());
    return 1;
  }
  std::printf("writer=tests/recording/write_bench_bags.py (ROS 1: Debian's rosbag; ROS 2: write_ros2_bags.py), seed 1, "
              "%.1f s to write them all\n", write_s);
  std::printf("drive=%d PointCloud2 scans of %d points (x y z intensity time float32, ring uint16; 24 bytes a point), "
              "sensor_msgs/Imu at 200 Hz\n", scans, points);
  std::printf("read=openBag + readMessages over every topic (bytes untouched)\n");
  std::printf("decode=the same + MessageDecoder::decodeLidar / decodeImu on every message\n");
  std::printf("timing=best of %d runs (wall clock), with that run's CPU time; files in the page cache; 1 thread\n\n", repeats);
  std::printf("%-18s  %-30s  %8s  %8s  %9s  %8s  %8s  %10s  %10s  %12s  %14s  %9s\n", "bag", "format", "MB", "messages",
              "points", "open ms", "read s", "decode s", "decode CPU", "M points/s", "k messages/s", "MB/s");
  int failed = 0;
  for (const Expected& e : bags) {
    const fs::path path = work / e.file;
    try {
      (void)readBag(path, false);  // into the page cache
      const Pass read = best(path, false, repeats);
      const Pass dec = best(path, true, repeats);
      const double mb = static_cast<double>(fs::file_size(path)) / (1024.0 * 1024.0);
      const std::size_t messages = dec.lidar + dec.imu + dec.other;
      if (dec.lidar != e.scans || dec.imu != e.imu || dec.points != e.points) {
        std::printf("%-18s  wrong counts: %zu scans, %zu IMU, %zu points decoded; %zu, %zu, %zu written\n", e.file.c_str(),
                    dec.lidar, dec.imu, dec.points, e.scans, e.imu, e.points);
        ++failed;
        continue;
      }
      std::printf("%-18s  %-30s  %8.1f  %8zu  %9zu  %8.2f  %8.3f  %10.3f  %10.3f  %12.2f  %14.1f  %9.0f\n", e.file.c_str(),
                  describeFormat(path).c_str(), mb, messages, dec.points, 1000.0 * dec.open_s, read.total_s, dec.total_s,
                  dec.cpu_s, dec.points / dec.total_s / 1e6, messages / dec.total_s / 1e3, mb / dec.total_s);
      std::fflush(stdout);
    } catch (const std::exception& ex) {
      std::printf("%-18s  failed: %s\n", e.file.c_str(), ex.what());
      ++failed;
    }
  }
  std::printf("\nM points/s, k messages/s and MB/s (file bytes) are of reading + decoding; read s = the container alone\n");
  return failed > 0 ? 1 : 0;
}
