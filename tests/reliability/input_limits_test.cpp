// Resource limits on input: size fields that claim far more than the file holds (a LAS header
// claiming 10^12 points, a PCD/PLY count implying a 10+ GB buffer, an image header implying a
// 10 GB grid) and JSON nested deeper than kMaxJsonDepth are rejected with an IoError naming the
// field, before anything is allocated. Each read runs in a child whose address space is capped at
// its current size + 1 GiB, so a reader that tried the big allocation would die of bad_alloc
// (reported as such) instead of passing. Under ASan (which reserves terabytes of address space)
// the cap is left out; .ci/run sets ASAN_OPTIONS=max_allocation_size_mb so ASan reports any
// allocation above 4 GiB instead.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>

#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/las.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/scan_poses_io.hpp"
#include "mapstation/session/hdmapping.hpp"
#include "mapstation/session/session.hpp"
#include "reliability_fixtures.hpp"
#include "test_data.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define MAPSTATION_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAPSTATION_UNDER_ASAN 1
#endif
#endif

namespace mapstation::reliability {
namespace {

namespace fs = std::filesystem;

// Current virtual size of this process in bytes (/proc/self/statm, first field in pages).
std::uint64_t currentVirtualBytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

// Runs `read` in a child under the address-space cap; returns the IoError text, or fails the
// test when the read succeeded, ran out of memory or threw anything else.
std::string rejectionOf(const std::function<void()>& read) {
  const ChildEnd end = runInChild([&](std::string& message) {
#ifndef MAPSTATION_UNDER_ASAN
    const rlim_t cap = currentVirtualBytes() + (rlim_t(1) << 30);
    const rlimit limit{cap, cap};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) {
      message = "setrlimit(RLIMIT_AS) failed";
      return 2;
    }
#endif
    try {
      read();
    } catch (const io::IoError& e) {
      message = e.what();
      return 0;
    } catch (const std::bad_alloc&) {
      message = "std::bad_alloc: the reader tried a huge allocation";
      return 3;
    }
    message = "accepted";
    return 1;
  });
  EXPECT_TRUE(end.exited) << "the reader was killed by signal " << end.signal;
  EXPECT_EQ(end.exit_code, 0) << end.message;
  return end.message;
}

void writeBytes(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
void patch(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(&bytes[offset], &value, sizeof value);  // LAS is little-endian, as is x86-64
}

geometry::PointCloud threePoints() {
  geometry::PointCloud c;
  c.points = {{0, 0, 0}, {1, 2, 3}, {4, 5, 6}};
  return c;
}

TEST(InputLimits, LasHeaderClaimingATrillionPoints) {
  const fs::path dir = test::freshTempDir("limits_las");
  io::LasWriteOptions options;
  options.version_minor = 4;
  options.point_format = 6;
  io::writeLas(dir / "good.las", threePoints(), options);
  std::string bytes = io::readWholeFile(dir / "good.las");
  patch<std::uint64_t>(bytes, 247, 1000000000000ull);  // LAS 1.4 64-bit "number of point records"
  writeBytes(dir / "trillion.las", bytes);
  const std::string why = rejectionOf([&] { io::readPointCloud(dir / "trillion.las"); });
  EXPECT_NE(why.find("1000000000000"), std::string::npos) << why;
  EXPECT_NE(why.find("point count"), std::string::npos) << why;
}

TEST(InputLimits, LasLegacyCountOfFourBillion) {
  const fs::path dir = test::freshTempDir("limits_las12");
  io::writeLas(dir / "good.las", threePoints());
  std::string bytes = io::readWholeFile(dir / "good.las");
  patch<std::uint32_t>(bytes, 107, 4000000000u);  // LAS 1.2 "number of point records"
  writeBytes(dir / "four_billion.las", bytes);
  const std::string why = rejectionOf([&] { io::readPointCloud(dir / "four_billion.las"); });
  EXPECT_NE(why.find("4000000000"), std::string::npos) << why;
}

TEST(InputLimits, PcdBinaryCountImplyingSixteenGigabytes) {
  const fs::path dir = test::freshTempDir("limits_pcd");
  writeBytes(dir / "huge.pcd",
             "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
             "WIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA binary\n" +
                 std::string(64, '\0'));
  const std::string why = rejectionOf([&] { io::readPointCloud(dir / "huge.pcd"); });
  EXPECT_NE(why.find("huge.pcd"), std::string::npos) << why;
}

TEST(InputLimits, PcdCompressedSizeWordsImplyingGigabytes) {
  const fs::path dir = test::freshTempDir("limits_pcd_lzf");
  std::string body(8 + 16, '\0');
  patch<std::uint32_t>(body, 0, 16);           // compressed bytes that follow
  patch<std::uint32_t>(body, 4, 4000000000u);  // uncompressed size: ~4 GB
  writeBytes(dir / "lzf.pcd",
             "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
             "WIDTH 250000000\nHEIGHT 1\nPOINTS 250000000\nDATA binary_compressed\n" + body);
  const std::string why = rejectionOf([&] { io::readPointCloud(dir / "lzf.pcd"); });
  EXPECT_NE(why.find("uncompressed size"), std::string::npos) << why;
}

TEST(InputLimits, PcdAsciiClaimingFourBillionPoints) {
  const fs::path dir = test::freshTempDir("limits_pcd_ascii");
  writeBytes(dir / "ascii.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 4000000000\nHEIGHT 1\nPOINTS 4000000000\nDATA ascii\n1 2 3\n");
  const std::string why = rejectionOf([&] { io::readPointCloud(dir / "ascii.pcd"); });
  EXPECT_NE(why.find("4000000000"), std::string::npos) << why;
}

TEST(InputLimits, PlyVertexCountOfATrillion) {
  const fs::path dir = test::freshTempDir("limits_ply");
  writeBytes(dir / "huge.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
             "property float y\nproperty float z\nend_header\n" + std::string(36, '\0'));
  const std::string why = rejectionOf([&] { io::readPointCloud(dir / "huge.ply"); });
  EXPECT_NE(why.find("huge.ply"), std::string::npos) << why;
}

TEST(InputLimits, ScanPoseCountOfATrillion) {
  const fs::path dir = test::freshTempDir("limits_reg");
  writeBytes(dir / "huge.reg", "1000000000000\nscan.laz\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  const std::string why = rejectionOf([&] { io::readScanPoses(dir / "huge.reg"); });
  EXPECT_NE(why.find("scan count"), std::string::npos) << why;
}

// A map image whose header claims 100000 × 100000 pixels (10 GB of cells) in a few bytes.
void writeMap(const fs::path& dir, const std::string& image_name, const std::string& image) {
  writeBytes(dir / "map.yaml", "image: " + image_name + "\nresolution: 0.05\norigin: [0, 0, 0]\n");
  writeBytes(dir / image_name, image);
}

TEST(InputLimits, PgmHeaderClaimingTenGigapixels) {
  const fs::path dir = test::freshTempDir("limits_pgm");
  writeMap(dir, "map.pgm", "P5\n100000 100000\n255\n" + std::string(100, '\xfe'));
  const std::string why = rejectionOf([&] { io::readGridMap(dir / "map.yaml"); });
  EXPECT_NE(why.find("map.pgm"), std::string::npos) << why;
  EXPECT_NE(why.find("100000"), std::string::npos) << why;
}

TEST(InputLimits, PgmHeaderClaimingMorePixelsThanTheFileHolds) {
  const fs::path dir = test::freshTempDir("limits_pgm_short");
  // 30000 × 30000 is under OpenCV's own pixel limit: it would allocate 900 MB before noticing.
  writeMap(dir, "map.pgm", "P5\n30000 30000\n255\n" + std::string(100, '\xfe'));
  const std::string why = rejectionOf([&] { io::readGridMap(dir / "map.yaml"); });
  EXPECT_NE(why.find("map.pgm"), std::string::npos) << why;
  EXPECT_NE(why.find("30000"), std::string::npos) << why;
}

TEST(InputLimits, PngHeaderClaimingTenGigapixels) {
  const fs::path dir = test::freshTempDir("limits_png");
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png += std::string("\0\0\0\x0d", 4) + "IHDR";
  for (std::uint32_t v : {100000u, 100000u}) {  // big-endian width, height
    for (int s = 24; s >= 0; s -= 8) png += static_cast<char>((v >> s) & 0xff);
  }
  png += std::string("\x08\x00\x00\x00\x00", 5) + std::string("\0\0\0\0", 4) + std::string(64, '\0');
  writeMap(dir, "map.png", png);
  const std::string why = rejectionOf([&] { io::readGridMap(dir / "map.yaml"); });
  EXPECT_NE(why.find("map.png"), std::string::npos) << why;
  EXPECT_NE(why.find("100000"), std::string::npos) << why;
}

std::string deeplyNested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(InputLimits, DeeplyNestedSessionJson) {
  const fs::path dir = test::freshTempDir("limits_json");
  writeBytes(dir / "session.json", "{\"format_version\": 1, \"scans\": [], \"settings\": {\"x\": " +
                                       deeplyNested(200000) + "}}");
  const std::string why = rejectionOf([&] { session::loadSession(dir); });
  EXPECT_NE(why.find("nest"), std::string::npos) << why;
}

TEST(InputLimits, DeeplyNestedHdmappingSession) {
  const fs::path dir = test::freshTempDir("limits_mjs");
  writeBytes(dir / "deep.mjs", "{\"Session Settings\": {}, \"laz_file_names\": " + deeplyNested(200000) + "}");
  const std::string why = rejectionOf([&] { session::importHdmappingSession(dir / "deep.mjs"); });
  EXPECT_NE(why.find("nest"), std::string::npos) << why;
}

TEST(InputLimits, TheMemoryCapItselfCatchesAHugeAllocation) {
#ifdef MAPSTATION_UNDER_ASAN
  GTEST_SKIP() << "no address-space cap under ASan (max_allocation_size_mb does that job)";
#else
  // Proves the cap is effective: the same harness reports a 10 GB allocation as bad_alloc.
  const ChildEnd end = runInChild([&](std::string& message) {
    const rlim_t cap = currentVirtualBytes() + (rlim_t(1) << 30);
    const rlimit limit{cap, cap};
    ::setrlimit(RLIMIT_AS, &limit);
    try {
      std::vector<char> big(std::size_t(10) << 30);
      message = std::to_string(big.size());
      return 1;
    } catch (const std::bad_alloc&) {
      return 3;
    }
  });
  EXPECT_TRUE(end.exited);
  EXPECT_EQ(end.exit_code, 3) << end.message;
#endif
}

}  // namespace
}  // namespace mapstation::reliability
