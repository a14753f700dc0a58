// laz-perf (npm "laz-perf@0.0.7", LASzip-compatible, WebAssembly) as an independent reader of the
// LAZ files we write: for point formats 0, 1, 2, 3, 6, 7 and 8, with and without extra bytes, in
// one chunk and in several, empty and of one point, writeLazRecords' file decoded by laz-perf's
// LASZip class (tools/lazperf_file_oracle.cjs) must give back every record byte for byte; so must
// writeLaz's file of a point cloud, which laz-perf and our readLaz read alike. The real files of
// shared/data/laz are decoded by both readers too, a check of the oracle itself. See
// lazperf_oracle.hpp for where laz-perf is looked for.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lazperf_oracle.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/laz.hpp"
#include "test_data.hpp"

namespace mapstation::io {
namespace {

using Bytes = std::vector<std::uint8_t>;
namespace fs = std::filesystem;

template <typename T>
void put(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);  // little-endian machine, like LAS
}
template <typename T>
T get(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Bytes readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

struct LazPerfResult {
  bool ok = false;
  std::string error;
  std::uint32_t count = 0, format = 0, record_length = 0;
  Bytes records;
};

// laz-perf's LASZip reading `laz` whole.
LazPerfResult decodeWithLazPerf(const fs::path& lazperf_dir, const fs::path& laz, const fs::path& scratch) {
  LazPerfResult r;
  const fs::path out = scratch / (laz.filename().string() + ".lazperf.bin");
  const fs::path err = scratch / (laz.filename().string() + ".lazperf.err");
  const std::string command = "node " + shellQuoted(MAPSTATION_LAZ_TOOLS_DIR "/lazperf_file_oracle.cjs") + " " +
                              shellQuoted(lazperf_dir.string()) + " " + shellQuoted(laz.string()) + " " +
                              shellQuoted(out.string()) + " 2> " + shellQuoted(err.string()) + " < /dev/null";
  if (std::system(command.c_str()) != 0) {
    const Bytes e = readFile(err);
    r.error = "laz-perf failed on " + laz.string() + ": " + std::string(e.begin(), e.end());
    return r;
  }
  Bytes all = readFile(out);
  if (all.size() < 12) {
    r.error = "laz-perf output too short";
    return r;
  }
  r.count = get<std::uint32_t>(all.data());
  r.format = get<std::uint32_t>(all.data() + 4);
  r.record_length = get<std::uint32_t>(all.data() + 8);
  r.records.assign(all.begin() + 12, all.end());
  if (r.records.size() != std::size_t(r.count) * r.record_length) {
    r.error = "laz-perf output holds " + std::to_string(r.records.size()) + " bytes, not " +
              std::to_string(r.count) + " x " + std::to_string(r.record_length);
    return r;
  }
  r.ok = true;
  return r;
}

// The field of a record of `format` at byte `at`, for messages.
std::string fieldAt(int format, std::size_t at) {
  if (at < 12) return std::string(1, char('X' + at / 4));
  if (at < 14) return "intensity";
  if (format < 6) {
    static const char* const names[] = {"returns/flags", "classification", "scan angle rank", "user data",
                                        "point source", "point source"};
    if (at < 20) return names[at - 14];
    std::size_t base = 20;
    if (format == 1 || format == 3) {
      if (at < 28) return "gps time";
      base = 28;
    }
    if (format == 2 || format == 3) {
      if (at < base + 6) return "rgb";
      base += 6;
    }
    return "extra byte " + std::to_string(at - base);
  }
  static const char* const names[] = {"returns", "class flags/channel/scan dir/edge", "classification",
                                      "user data", "scan angle", "scan angle", "point source", "point source"};
  if (at < 22) return names[at - 14];
  if (at < 30) return "gps time";
  std::size_t base = 30;
  if (format >= 7) {
    if (at < 36) return "rgb";
    base = 36;
  }
  if (format == 8) {
    if (at < 38) return "nir";
    base = 38;
  }
  return "extra byte " + std::to_string(at - base);
}

std::string hexOf(const std::uint8_t* p, std::size_t n) {
  std::ostringstream s;
  static const char* const digits = "0123456789abcdef";
  for (std::size_t i = 0; i < n; ++i) s << (i ? " " : "") << digits[p[i] >> 4] << digits[p[i] & 15];
  return s.str();
}

// "" when equal, else the first differing record, byte, field and both records' bytes.
std::string compareRecords(int format, std::size_t record, const Bytes& ours, const Bytes& theirs) {
  if (ours.size() != theirs.size()) {
    return "sizes differ: ours " + std::to_string(ours.size()) + " B, laz-perf " + std::to_string(theirs.size()) + " B";
  }
  std::size_t differing = 0, first = ours.size();
  for (std::size_t i = 0; i < ours.size(); ++i) {
    if (ours[i] != theirs[i]) {
      if (first == ours.size()) first = i;
      ++differing;
    }
  }
  if (differing == 0) return "";
  const std::size_t index = first / record, at = first % record;
  std::ostringstream s;
  s << differing << " bytes differ; first in record " << index << " at byte " << at << " (" << fieldAt(format, at)
    << ")\n  written: " << hexOf(ours.data() + index * record, record)
    << "\n  laz-perf: " << hexOf(theirs.data() + index * record, record);
  return s.str();
}

// Records shaped like a scanner's, with every field varied: pulses of 1-5 returns sharing a GPS
// time, classification with its flags, scan direction and edge flags, scanner channels (6-8)
// taking turns, scan angle, user data, point source, colour and NIR, extra bytes (one constant,
// one a counter, the rest noisy).
Bytes makeRecords(int format, std::size_t record, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Bytes out(record * count, 0);
  std::int32_t x = 1234567, y = -7654321, z = 4321;
  double t[4] = {300000.0 + double(seed), 300100.5, 300200.25, 300300.125};
  std::uint16_t rgb[3] = {30000, 20000, 10000}, nir = 40000;
  std::uint16_t source = 17;
  int returns = 1, ret = 1, channel = 0;
  const std::size_t standard = lasStandardRecordLength(format);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint8_t* p = out.data() + i * record;
    if (ret >= returns) {  // a new pulse
      returns = 1 + int(rng() % 5);
      ret = 1;
      if (rng() % 7 == 0) channel = int(rng() % 4);
      t[channel] += (rng() % 50 == 0) ? double(rng() % 1000) * 0.37 : 1e-5 * double(1 + rng() % 4);
      if (rng() % 200 == 0) ++source;
    } else {
      ++ret;
    }
    x += std::int32_t(rng() % 2001) - 1000;
    y += std::int32_t(rng() % 2001) - 1000;
    z += std::int32_t(rng() % 201) - 100;
    if (rng() % 100 == 0) x += 5000000;  // a jump
    put<std::int32_t>(p + 0, x);
    put<std::int32_t>(p + 4, y);
    put<std::int32_t>(p + 8, z);
    put<std::uint16_t>(p + 12, std::uint16_t(rng() % 3 == 0 ? rng() : 500 + rng() % 50));
    const bool scan_dir = (i / 37) % 2 == 1, edge = rng() % 31 == 0;
    const std::uint8_t user = rng() % 10 == 0 ? std::uint8_t(rng()) : 7;
    const std::uint8_t cls = rng() % 4 == 0 ? std::uint8_t(rng() % 19) : 2;
    std::size_t at;
    if (format < 6) {
      p[14] = std::uint8_t(ret | (returns << 3) | (scan_dir ? 0x40 : 0) | (edge ? 0x80 : 0));
      p[15] = std::uint8_t(cls | (rng() % 17 == 0 ? (rng() % 8) << 5 : 0));  // synthetic/key-point/withheld
      p[16] = std::uint8_t(std::int8_t(int(rng() % 181) - 90));
      p[17] = user;
      put<std::uint16_t>(p + 18, source);
      at = 20;
      if (format == 1 || format == 3) {
        put<double>(p + at, t[0]);
        at += 8;
      }
    } else {
      p[14] = std::uint8_t(ret | (returns << 4));
      const unsigned flags = rng() % 13 == 0 ? unsigned(rng() % 16) : 0;  // synthetic/key/withheld/overlap
      p[15] = std::uint8_t(flags | unsigned(channel) << 4 | (scan_dir ? 0x40 : 0) | (edge ? 0x80 : 0));
      p[16] = rng() % 50 == 0 ? std::uint8_t(rng()) : cls;
      p[17] = user;
      put<std::int16_t>(p + 18, std::int16_t(int(rng() % 60001) - 30000));
      put<std::uint16_t>(p + 20, source);
      put<double>(p + 22, t[channel]);
      at = 30;
    }
    if (format == 2 || format == 3 || format == 7 || format == 8) {
      for (auto& c : rgb) {
        if (rng() % 3 == 0) c = std::uint16_t(c + rng() % 1025 - 512);
      }
      const bool grey = rng() % 10 == 0;
      put<std::uint16_t>(p + at, rgb[0]);
      put<std::uint16_t>(p + at + 2, grey ? rgb[0] : rgb[1]);
      put<std::uint16_t>(p + at + 4, grey ? rgb[0] : rgb[2]);
      at += 6;
    }
    if (format == 8) {
      if (rng() % 3 == 0) nir = std::uint16_t(nir + rng() % 129 - 64);
      put<std::uint16_t>(p + at, nir);
      at += 2;
    }
    EXPECT_EQ(at, standard);
    for (std::size_t e = 0; at + e < record; ++e) {
      p[at + e] = e == 0 ? 42 : (e == 1 ? std::uint8_t(i) : std::uint8_t(rng() % 8));
    }
  }
  return out;
}

LasRecords makeFile(int format, std::uint16_t extra, std::size_t count, std::uint64_t seed) {
  LasRecords f;
  LasHeader& h = f.header;
  h.version_major = 1;
  h.version_minor = format >= 6 ? 4 : 2;
  h.point_format = format;
  h.record_length = std::uint16_t(lasStandardRecordLength(format) + extra);
  h.point_count = count;
  h.global_encoding = format >= 6 ? 1 : 0;
  h.scale = Eigen::Vector3d(0.001, 0.001, 0.001);
  h.offset = Eigen::Vector3d(500000.0, 4000000.0, 0.0);
  h.system_id = "MapStation";
  h.software = "laz oracle test";
  f.records = makeRecords(format, h.record_length, count, seed);
  if (count > 0) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    for (std::size_t i = 0; i < count; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double v = h.offset[k] + h.scale[k] * get<std::int32_t>(f.records.data() + i * h.record_length + 4 * k);
        lo[k] = std::min(lo[k], v);
        hi[k] = std::max(hi[k], v);
      }
    }
    h.min = lo;
    h.max = hi;
  }
  return f;
}

struct Case {
  int format;
  std::uint16_t extra;
  std::size_t count;
  std::uint32_t chunk_size;
  const char* shape;
};

std::string caseName(const testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  return "Format" + std::to_string(c.format) + (c.extra ? "_Extra" + std::to_string(c.extra) : std::string("_NoExtra")) +
         "_" + c.shape;
}

std::vector<Case> allCases() {
  std::vector<Case> cases;
  for (int format : {0, 1, 2, 3, 6, 7, 8}) {
    for (std::uint16_t extra : {std::uint16_t(0), std::uint16_t(5)}) {
      cases.push_back({format, extra, 0, 50000, "Empty"});
      cases.push_back({format, extra, 1, 50000, "OnePoint"});
      cases.push_back({format, extra, 3000, 50000, "OneChunk"});
      cases.push_back({format, extra, 2345, 400, "SixChunks"});  // 5 full chunks and a partial one
    }
  }
  return cases;
}

class LazPerfReadsOurFile : public testing::TestWithParam<Case> {};

TEST_P(LazPerfReadsOurFile, RecordsByteForByte) {
  MAPSTATION_LAZPERF_OR_SKIP(lazperf);
  const Case& c = GetParam();
  const fs::path tmp = test::freshTempDir("laz_oracle_" + caseName({c, 0}));
  const LasRecords written = makeFile(c.format, c.extra, c.count, 1000u + unsigned(c.format) * 10u + c.extra + c.count);
  LazWriteOptions options;
  options.chunk_size = c.chunk_size;
  const fs::path laz = tmp / "ours.laz";
  writeLazRecords(laz, written, options);

  // Our own reader first, so a failure below is laz-perf disagreeing with a file we read back.
  const LasRecords back = readLazRecords(laz);
  ASSERT_EQ(back.header.point_count, c.count);
  ASSERT_EQ(compareRecords(c.format, written.header.record_length, written.records, back.records), "")
      << "our own reader";
  if (c.chunk_size < c.count) {
    EXPECT_EQ(describeLaz(laz).chunk_count, (c.count + c.chunk_size - 1) / c.chunk_size);
  }

  const LazPerfResult lp = decodeWithLazPerf(lazperf, laz, tmp);
  ASSERT_TRUE(lp.ok) << lp.error;
  EXPECT_EQ(lp.count, c.count) << "point count laz-perf read";
  EXPECT_EQ(lp.format, unsigned(c.format)) << "point format laz-perf read";
  EXPECT_EQ(lp.record_length, written.header.record_length) << "record length laz-perf read";
  EXPECT_EQ(compareRecords(c.format, written.header.record_length, written.records, lp.records), "");
}

INSTANTIATE_TEST_SUITE_P(Formats, LazPerfReadsOurFile, testing::ValuesIn(allCases()), caseName);

// writeLaz of a point cloud (coordinates, intensity, time, colour): laz-perf's records say the
// same as our readLaz, field by field, and are our readLazRecords' bytes.
class LazPerfReadsWriteLaz : public testing::TestWithParam<int> {};

TEST_P(LazPerfReadsWriteLaz, SameAsReadLaz) {
  MAPSTATION_LAZPERF_OR_SKIP(lazperf);
  const int format = GetParam();
  const fs::path tmp = test::freshTempDir("laz_oracle_cloud_" + std::to_string(format));
  geometry::PointCloud cloud;
  std::mt19937_64 rng(99 + unsigned(format));
  const std::size_t n = 1777;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.emplace_back(650000.0 + double(i) * 0.013, 5200000.0 + std::sin(double(i) * 0.01) * 30.0,
                              120.0 + double(rng() % 10000) * 0.001);
    cloud.intensity.push_back(float(rng() % 65536));
    cloud.time.push_back(1.0e5 + double(i) * 1e-4 + double(rng() % 3) * 1e-6);
    cloud.rgb.push_back({std::uint16_t(rng()), std::uint16_t(rng()), std::uint16_t(rng())});
  }
  LazWriteOptions options;
  options.las.point_format = format;
  options.las.version_minor = format >= 6 ? 4 : 2;
  options.chunk_size = 500;
  const fs::path laz = tmp / "cloud.laz";
  writeLaz(laz, cloud, options);

  const geometry::PointCloud ours = readLaz(laz);
  const LasRecords records = readLazRecords(laz);
  const LasHeader& h = records.header;
  ASSERT_EQ(ours.size(), n);
  const LazPerfResult lp = decodeWithLazPerf(lazperf, laz, tmp);
  ASSERT_TRUE(lp.ok) << lp.error;
  ASSERT_EQ(lp.count, n);
  ASSERT_EQ(lp.format, unsigned(format));
  ASSERT_EQ(lp.record_length, h.record_length);
  EXPECT_EQ(compareRecords(format, h.record_length, records.records, lp.records), "");
  const bool has_time = format == 1 || format == 3 || format >= 6;
  const bool has_rgb = format == 2 || format == 3 || format == 7 || format == 8;
  const std::size_t time_at = format >= 6 ? 22 : 20;
  const std::size_t rgb_at = format >= 6 ? 30 : (format == 3 ? 28 : 20);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n && bad < 5; ++i) {
    const std::uint8_t* r = lp.records.data() + i * h.record_length;
    bool same = true;
    for (int k = 0; k < 3; ++k) {
      same = same && h.offset[k] + h.scale[k] * get<std::int32_t>(r + 4 * k) == ours.points[i][k];
    }
    same = same && float(get<std::uint16_t>(r + 12)) == ours.intensity[i];
    if (has_time) same = same && get<double>(r + time_at) == ours.time[i];
    if (has_rgb) {
      for (int k = 0; k < 3; ++k) same = same && get<std::uint16_t>(r + rgb_at + 2 * k) == ours.rgb[i][std::size_t(k)];
    }
    if (!same) {
      ++bad;
      ADD_FAILURE() << "point " << i << ": laz-perf's record differs from readLaz's point";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, LazPerfReadsWriteLaz, testing::Values(0, 1, 2, 3, 6, 7, 8),
                         [](const testing::TestParamInfo<int>& i) { return "Format" + std::to_string(i.param); });

// The oracle checked against itself: every real LAZ file of shared/data/laz (laz-perf's, PDAL's,
// LASzip's) decodes to the same records with laz-perf and with our readLazRecords.
TEST(LazPerfOracle, RealFilesDecodeAlikeWithBothReaders) {
  MAPSTATION_SHARED_DATA_OR_SKIP(folder, "laz");
  MAPSTATION_LAZPERF_OR_SKIP(lazperf);
  const fs::path tmp = test::freshTempDir("laz_oracle_real");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".laz") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const LasRecords ours = readLazRecords(entry.path());
    const LazPerfResult lp = decodeWithLazPerf(lazperf, entry.path(), tmp);
    ASSERT_TRUE(lp.ok) << lp.error;
    EXPECT_EQ(lp.count, ours.header.point_count);
    EXPECT_EQ(lp.format, unsigned(ours.header.point_format));
    EXPECT_EQ(lp.record_length, ours.header.record_length);
    EXPECT_EQ(compareRecords(ours.header.point_format, ours.header.record_length, ours.records, lp.records), "");
    ++files;
  }
  EXPECT_GE(files, 8);
}

}  // namespace
}  // namespace mapstation::io
