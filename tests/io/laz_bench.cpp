// laz_bench: LAZ decoding and encoding speed (points per second) of our codec on 1 and 2
// threads, on autzen_trim.laz (110,000 points, format 3, from laz-perf's test set) and on a large
// synthetic scan written by our own writer. Prints a markdown table.
//   laz_bench [--data DIR] [--points N] [--work DIR] [--repeat R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <sys/resource.h>

#include "mapstation/io/laz.hpp"

namespace fs = std::filesystem;
using namespace mapstation;

namespace {

double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Best wall time of `repeat` runs, and the CPU time (all threads) of that run.
struct Timing {
  double wall = 1e300, cpu = 0.0;
};
Timing best(int repeat, const std::function<void()>& run) {
  Timing t;
  for (int i = 0; i < repeat; ++i) {
    const double cpu0 = cpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    run();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (wall < t.wall) t = {wall, cpuSeconds() - cpu0};
  }
  return t;
}

// A spinning 32-beam scanner driving slowly through a street: rings of points at 10 Hz, ranges
// from walls and ground, intensity by range and material, one time per point.
geometry::PointCloud syntheticScan(std::size_t n) {
  geometry::PointCloud c;
  c.points.reserve(n);
  c.intensity.reserve(n);
  c.time.reserve(n);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  const int beams = 32, per_rev = 1800;
  const double pi = 3.14159265358979;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t column = i / beams;
    const int beam = static_cast<int>(i % beams);
    const double t = 1.0e5 + static_cast<double>(column) * (0.1 / per_rev);
    const double azimuth = 2 * pi * static_cast<double>(column % per_rev) / per_rev;
    const double elevation = (-30.0 + beam * (40.0 / beams)) * pi / 180.0;
    const double origin_x = 1.5 * (t - 1.0e5);  // 1.5 m/s
    // Walls 6 m to either side, the ground 1.8 m below, far returns capped at 60 m.
    double range = 60.0;
    const double dy = std::sin(azimuth) * std::cos(elevation);
    if (std::abs(dy) > 1e-6) range = std::min(range, 6.0 / std::abs(dy));
    if (std::sin(elevation) < -1e-6) range = std::min(range, -1.8 / std::sin(elevation));
    range += noise(rng);
    c.points.emplace_back(origin_x + range * std::cos(azimuth) * std::cos(elevation), range * dy,
                          range * std::sin(elevation));
    c.intensity.push_back(static_cast<float>(std::min(255.0, 2000.0 / (range + 1.0)) + (rng() % 8)));
    c.time.push_back(t);
  }
  return c;
}

struct Row {
  std::string what;
  std::size_t points;
  int threads;
  double decode_pps, encode_pps;
  double decode_cpu_pps, encode_cpu_pps;  // points per CPU-second (all threads)
  double ratio;
};

}  // namespace

int main(int argc, char** argv) {
  fs::path data = "../shared/data/laz", work = fs::temp_directory_path() / "mapstation_laz_bench";
  std::size_t points = 5'000'000;
  int repeat = 3;
  const char* usage =
      "usage: laz_bench [--data DIR] [--points N] [--work DIR] [--repeat R]\n"
      "  LAZ decode/encode speed on 1 and 2 threads: autzen_trim.laz of DIR (default\n"
      "  ../shared/data/laz) and a synthetic scan of N points (default 5000000) written in the\n"
      "  scratch folder DIR of --work (removed after); the best of R runs (default 3)\n";
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::fputs(usage, stdout);
      return 0;
    }
  }
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "laz_bench: option %s needs a value\n%s", a.c_str(), usage);
      return 2;
    }
    if (a == "--data") data = argv[i + 1];
    else if (a == "--points") points = std::stoul(argv[i + 1]);
    else if (a == "--work") work = argv[i + 1];
    else if (a == "--repeat") repeat = std::stoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "laz_bench: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  fs::create_directories(work);
  std::vector<Row> rows;
  auto measure = [&](const std::string& what, const fs::path& file, const io::LasRecords& records) {
    const double raw = static_cast<double>(records.records.size());
    for (int threads : {1, 2}) {
      io::LazReadOptions read;
      read.threads = threads;
      io::LazWriteOptions write;
      write.threads = threads;
      const fs::path out = work / ("encoded_" + std::to_string(threads) + ".laz");
      std::size_t decoded = 0;
      const Timing decode = best(repeat, [&] { decoded = io::readLaz(file, nullptr, read).size(); });
      const Timing encode = best(repeat, [&] { io::writeLazRecords(out, records, write); });
      const auto n = static_cast<double>(decoded);
      rows.push_back({what, decoded, threads, n / decode.wall, n / encode.wall, n / decode.cpu, n / encode.cpu,
                      raw / static_cast<double>(fs::file_size(out))});
    }
  };

  const fs::path autzen = data / "autzen_trim.laz";
  if (fs::exists(autzen)) {
    measure("autzen_trim.laz (format 3)", autzen, io::readLazRecords(autzen));
  } else {
    std::fprintf(stderr, "laz_bench: %s not found, skipped\n", autzen.string().c_str());
  }
  {
    const fs::path synthetic = work / "synthetic.laz";
    io::LazWriteOptions options;
    options.las.point_format = 1;
    io::writeLaz(synthetic, syntheticScan(points), options);
    measure("synthetic 32-beam scan (format 1)", synthetic, io::readLazRecords(synthetic));
  }
  {
    // The same scan as LAS 1.4 point format 7 (layered point14 + rgb14 chunks, as COPC and newer
    // survey tools write), coloured by intensity so the colour layer is not trivially constant.
    geometry::PointCloud scan = syntheticScan(points);
    scan.rgb.resize(scan.size());
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const auto v = static_cast<std::uint16_t>(std::min(65535.0f, scan.intensity[i] * 256.0f));
      scan.rgb[i] = {v, static_cast<std::uint16_t>(65535 - v), static_cast<std::uint16_t>(v / 2)};
    }
    const fs::path synthetic = work / "synthetic14.laz";
    io::LazWriteOptions options;
    options.las.version_minor = 4;
    options.las.point_format = 7;
    io::writeLaz(synthetic, scan, options);
    measure("synthetic 32-beam scan (LAS 1.4 format 7)", synthetic, io::readLazRecords(synthetic));
  }

  std::printf("| cloud | points | threads | decode (M points/s) | encode (M points/s) | decode (M points/CPU s) | encode (M points/CPU s) | LAS bytes / LAZ bytes |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %zu | %d | %.2f | %.2f | %.2f | %.2f | %.2f |\n", r.what.c_str(), r.points, r.threads,
                r.decode_pps / 1e6, r.encode_pps / 1e6, r.decode_cpu_pps / 1e6, r.encode_cpu_pps / 1e6, r.ratio);
  }
  std::printf("\nDecode: readLaz (file to PointCloud, all chunks); encode: writeLazRecords (records to file), "
              "chunks of 50,000 points; best of %d runs (wall clock), with the CPU time of that run "
              "(user + system, all threads: on a loaded machine the wall-clock rates undersell the code). "
              "%u hardware threads.\n", repeat, std::thread::hardware_concurrency());
  fs::remove_all(work);
  return 0;
}
