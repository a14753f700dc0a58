// Every reader must turn damage into an IoError: a file cut at every length, and files with
// random bytes overwritten (fixed seed), either read cleanly or throw IoError, never anything
// else (and never crash; run under -fsanitize=address to check memory safety as well).
// Files are shrunk with resize_file and damaged in place: truncating a file to 0 and rewriting
// it costs ~5 ms on ext4 with `discard`, which thousands of cases cannot afford.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "mapstation/io/point_cloud_io.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

using test::clouds::readBytes;
using test::clouds::writeBytes;

struct Outcome {
  int read = 0, refused = 0;
};

// Reads `file`; any exception other than IoError fails the test.
void readOnce(const std::filesystem::path& file, Outcome& outcome, std::size_t max_points) {
  try {
    const geometry::PointCloud cloud = io::readPointCloud(file);
    EXPECT_TRUE(cloud.isConsistent());
    EXPECT_LE(cloud.size(), max_points);
    ++outcome.read;
  } catch (const io::IoError& e) {
    EXPECT_EQ(e.file(), file.string());
    ++outcome.refused;
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": not an IoError: " << e.what();
  }
}

// Small valid files of every format and variant (20 points each).
std::vector<std::filesystem::path> sampleFiles(const std::filesystem::path& dir) {
  const geometry::PointCloud cloud = test::clouds::syntheticCloud(20);
  std::vector<std::filesystem::path> files;
  auto add = [&](const std::string& name, io::CloudWriteOptions options) {
    io::writePointCloud(dir / name, cloud, options);
    files.push_back(dir / name);
  };
  io::CloudWriteOptions o;
  o.pcd_encoding = io::PcdEncoding::Ascii;
  add("a.pcd", o);
  o.pcd_encoding = io::PcdEncoding::Binary;
  add("b.pcd", o);
  o.pcd_encoding = io::PcdEncoding::BinaryCompressed;
  add("c.pcd", o);
  o.ply_binary = false;
  add("a.ply", o);
  o.ply_binary = true;
  add("b.ply", o);
  o.las_version_minor = 4;
  o.las_point_format = 7;
  add("c.las", o);
  add("d.bin", o);
  files.push_back(test::testDataFile("clouds/big_endian.ply"));
  return files;
}

TEST(CorruptClouds, EveryTruncationIsReadOrRefused) {
  const auto dir = test::freshTempDir("corrupt_truncate");
  for (const auto& source : sampleFiles(dir)) {
    SCOPED_TRACE(source.string());
    const std::string bytes = readBytes(source);
    const auto cut = dir / ("cut" + source.extension().string());
    writeBytes(cut, bytes);
    Outcome outcome;
    // Every length through the headers (all under 600 bytes here), every 5th in the data.
    for (std::size_t length = bytes.size(); length-- > 0;) {
      if (length >= 600 && length % 5 != 0) continue;
      std::filesystem::resize_file(cut, length);
      readOnce(cut, outcome, 20);
    }
    EXPECT_GT(outcome.refused, 0);
  }
}

TEST(CorruptClouds, RandomByteDamageIsReadOrRefused) {
  const auto dir = test::freshTempDir("corrupt_bytes");
  std::mt19937 rng(2024);
  for (const auto& source : sampleFiles(dir)) {
    SCOPED_TRACE(source.string());
    const std::string bytes = readBytes(source);
    const auto damaged = dir / ("damaged" + source.extension().string());
    writeBytes(damaged, bytes);
    std::fstream out(damaged, std::ios::in | std::ios::out | std::ios::binary);  // no truncation
    std::uniform_int_distribution<std::size_t> position(0, bytes.size() - 1);
    std::uniform_int_distribution<int> value(0, 255), how_many(1, 8);
    Outcome outcome;
    for (int trial = 0; trial < 150; ++trial) {
      std::string copy = bytes;
      for (int k = how_many(rng); k > 0; --k) copy[position(rng)] = static_cast<char>(value(rng));
      out.seekp(0);
      out.write(copy.data(), static_cast<std::streamsize>(copy.size()));
      out.flush();
      // Damage can turn a header count into a larger one that still fits (e.g. PLY ASCII).
      readOnce(damaged, outcome, 1u << 20);
    }
    EXPECT_EQ(outcome.read + outcome.refused, 150);
  }
}

}  // namespace
}  // namespace mapstation
