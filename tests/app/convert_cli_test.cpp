// `mapstation convert IN OUT` as a user runs it: the one-line summary, the flags reaching the
// file, and the exit codes and messages of bad input (OUT never created or damaged).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "mapstation/io/las.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::runMapstation;

std::size_t lineCount(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

geometry::PointCloud smallCloud() {
  geometry::PointCloud c;
  for (int i = 0; i < 100; ++i) {
    c.points.emplace_back(0.5 * i, -0.25 * i, 0.125 * (i % 7));
    c.intensity.push_back(static_cast<float>(i * 10));
    c.time.push_back(1.0e5 + 1e-3 * i);
    c.rgb.push_back({static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(2 * i), static_cast<std::uint16_t>(3 * i)});
  }
  return c;
}

std::size_t lineCountOf(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(ConvertCli, SummaryLineAndFlags) {
  const auto dir = test::freshTempDir("convert_cli");
  io::CloudWriteOptions las3;
  las3.las_point_format = 3;
  io::writePointCloud(dir / "in.las", smallCloud(), las3);

  const CliRun pcd = runMapstation({"convert", (dir / "in.las").string(), (dir / "out.pcd").string()});
  ASSERT_EQ(pcd.exit_code, 0) << pcd.err;
  EXPECT_EQ(pcd.out, "wrote " + (dir / "out.pcd").string() +
                         ": 100 points LAS -> PCD binary: kept xyz, intensity, time; dropped rgb (not in PCD binary)\n");
  // The one warning: a LAS input's other attributes and VLRs are not carried over.
  EXPECT_EQ(lineCountOf(pcd.err), 1u) << pcd.err;
  EXPECT_NE(pcd.err.find("warning: only x y z, intensity, gps_time and RGB are converted"), std::string::npos)
      << pcd.err;

  const CliRun las = runMapstation({"convert", (dir / "in.las").string(), (dir / "out.las").string(), "--las-version",
                                    "1.4", "--scale", "0.01"});
  ASSERT_EQ(las.exit_code, 0) << las.err;
  EXPECT_NE(las.out.find("LAS 1.4 point format 7: kept xyz, intensity, time, rgb\n"), std::string::npos) << las.out;
  const io::LasHeader h = io::readLasHeader(dir / "out.las");
  EXPECT_EQ(h.version_minor, 4);
  EXPECT_EQ(h.point_format, 7);
  EXPECT_DOUBLE_EQ(h.scale.x(), 0.01);

  const CliRun format1 =
      runMapstation({"convert", (dir / "in.las").string(), (dir / "f1.las").string(), "--point-format", "1"});
  ASSERT_EQ(format1.exit_code, 0) << format1.err;
  EXPECT_NE(format1.out.find("dropped rgb"), std::string::npos) << format1.out;

  ASSERT_EQ(runMapstation({"convert", (dir / "out.pcd").string(), (dir / "a.ply").string(), "--ply-ascii"}).exit_code, 0);
  EXPECT_EQ(test::readFileText(dir / "a.ply").rfind("ply\nformat ascii", 0), 0u);
  ASSERT_EQ(runMapstation({"convert", (dir / "a.ply").string(), (dir / "c.pcd").string(), "--pcd-encoding",
                           "binary_compressed"})
                .exit_code,
            0);
  EXPECT_NE(test::readFileText(dir / "c.pcd").find("DATA binary_compressed"), std::string::npos);
  ASSERT_EQ(runMapstation({"convert", (dir / "c.pcd").string(), (dir / "k.bin").string(), "--out-bin-layout", "xyz"})
                .exit_code,
            0);
  EXPECT_EQ(fs::file_size(dir / "k.bin"), 1200u);
  const CliRun back = runMapstation({"convert", (dir / "k.bin").string(), (dir / "k.ply").string(), "--bin-layout", "xyz"});
  ASSERT_EQ(back.exit_code, 0) << back.err;
  EXPECT_NE(back.out.find("100 points KITTI bin -> PLY binary: kept xyz\n"), std::string::npos) << back.out;
  const auto final_cloud = io::readPointCloud(dir / "k.ply");
  ASSERT_EQ(final_cloud.size(), 100u);
  EXPECT_LT((final_cloud.points[99] - smallCloud().points[99]).norm(), 1e-5);

  // LAZ both ways, with every LAS field (point format 3).
  const CliRun laz = runMapstation({"convert", (dir / "in.las").string(), (dir / "out.laz").string()});
  ASSERT_EQ(laz.exit_code, 0) << laz.err;
  EXPECT_NE(laz.out.find("100 points LAS -> LAZ 1.2 point format 3: kept xyz, intensity, time, rgb\n"), std::string::npos)
      << laz.out;
  ASSERT_EQ(runMapstation({"convert", (dir / "out.laz").string(), (dir / "unzipped.las").string()}).exit_code, 0);
  const auto unzipped = io::readPointCloud(dir / "unzipped.las"), original = io::readPointCloud(dir / "in.las");
  EXPECT_EQ(unzipped.points, original.points);
  EXPECT_EQ(unzipped.time, original.time);
  EXPECT_EQ(unzipped.rgb, original.rgb);

  // --help in the CLI's style: usage line first, then the flags.
  const CliRun help = runMapstation({"convert", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out.rfind("usage: mapstation convert IN OUT", 0), 0u) << help.out;
  EXPECT_NE(help.out.find("--point-format N"), std::string::npos);
  EXPECT_NE(runMapstation({"--help"}).out.find("  convert"), std::string::npos);
}

TEST(ConvertCli, BadInputExitsOneAndLeavesOutAlone) {
  const auto dir = test::freshTempDir("convert_cli_bad");
  io::writePointCloud(dir / "good.pcd", smallCloud());
  io::writePointCloud(dir / "existing.las", smallCloud());
  const std::string existing = test::readFileText(dir / "existing.las");
  const fs::path truncated = test::testDataFile("clouds/truncated_binary.pcd");
  struct Case {
    std::string in, out, named, problem;
  };
  const std::vector<Case> cases = {
      {(dir / "missing.pcd").string(), (dir / "new.las").string(), "missing.pcd", "does not exist"},
      {(dir / "good.pcd").string(), (dir / "new.xyz").string(), "new.xyz", "unknown point cloud extension '.xyz'"},
      {(dir / "good.txt").string(), (dir / "new.las").string(), "good.txt", "unknown point cloud extension"},
      {truncated.string(), (dir / "new.las").string(), "truncated_binary.pcd", "truncated"},
      {truncated.string(), (dir / "existing.las").string(), "truncated_binary.pcd", "truncated"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.in + " -> " + c.out);
    // --force over the existing OUT, so that the read is what fails.
    const CliRun run = c.out.find("existing") != std::string::npos ? runMapstation({"convert", c.in, c.out, "--force"})
                                                                   : runMapstation({"convert", c.in, c.out});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(lineCount(run.err), 1u) << run.err;
    EXPECT_EQ(run.err.rfind("mapstation convert: ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(c.named), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(c.problem), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(dir / "new.las"));
  EXPECT_FALSE(fs::exists(dir / "new.xyz"));
  EXPECT_EQ(test::readFileText(dir / "existing.las"), existing);

  // An existing OUT without --force, and IN as OUT (even with --force, even spelled otherwise):
  // refused, exit 1, OUT untouched.
  {
    const CliRun run = runMapstation({"convert", (dir / "good.pcd").string(), (dir / "existing.las").string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find("already exists (use --force"), std::string::npos) << run.err;
    EXPECT_EQ(test::readFileText(dir / "existing.las"), existing);
    const std::string good = test::readFileText(dir / "good.pcd");
    const CliRun same = runMapstation({"convert", (dir / "good.pcd").string(),
                                       (dir / "." / "good.pcd").string(), "--force"});
    EXPECT_EQ(same.exit_code, 1);
    EXPECT_NE(same.err.find("same file as the input"), std::string::npos) << same.err;
    EXPECT_EQ(test::readFileText(dir / "good.pcd"), good);
    const CliRun forced = runMapstation({"convert", (dir / "good.pcd").string(), (dir / "existing.las").string(),
                                         "--force"});
    EXPECT_EQ(forced.exit_code, 0) << forced.err;
    EXPECT_NE(runMapstation({"convert", "--help"}).out.find("--force"), std::string::npos);
  }

  // Usage errors: exit 2, before reading.
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"convert", (dir / "good.pcd").string()},
           {"convert", (dir / "good.pcd").string(), (dir / "x.las").string(), (dir / "y.las").string()},
           {"convert", (dir / "good.pcd").string(), (dir / "x.las").string(), "--las-version", "2.0"},
           {"convert", (dir / "good.pcd").string(), (dir / "x.las").string(), "--point-format", "7"},
           {"convert", (dir / "good.pcd").string(), (dir / "x.las").string(), "--scale", "0"},
           {"convert", (dir / "good.pcd").string(), (dir / "x.pcd").string(), "--pcd-encoding", "zip"}}) {
    const CliRun run = runMapstation(args);
    EXPECT_EQ(run.exit_code, 2) << args.back() << run.err;
    EXPECT_NE(run.err.find("usage: mapstation convert"), std::string::npos) << run.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.las"));
}

}  // namespace
}  // namespace mapstation
