// convertPointCloud (core/io/cloud_convert.hpp): every pair of formats keeps the values both
// formats hold and says which fields it dropped; the options pick the output's layout; bad input
// fails naming the file and leaves OUT as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "mapstation/io/cloud_convert.hpp"
#include "mapstation/io/las.hpp"
#include "point_cloud_test_helpers.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation::io {
namespace {

namespace fs = std::filesystem;
using geometry::PointCloud;

std::vector<std::string> formats() {
  return {".pcd", ".ply", ".las", ".bin", ".laz"};
}

bool lasFamily(const std::string& ext) { return ext == ".las" || ext == ".laz"; }

// The fields a file of `ext` holds when written from a cloud with every field (LAS/LAZ sources are
// written as point format 3).
std::set<std::string> fieldsOf(const std::string& ext) {
  if (ext == ".bin") return {"xyz", "intensity"};
  if (lasFamily(ext)) return {"xyz", "intensity", "time", "rgb"};
  return {"xyz", "intensity", "time"};
}

// How far a stored coordinate may be from the original: float32 rounding at 50 m, LAS's 1 mm grid.
double coordinateTolerance(const std::string& ext) { return lasFamily(ext) ? 0.0005 + 1e-9 : 1e-5; }

std::set<std::string> asSet(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

TEST(ConvertPointCloud, EveryPairKeepsWhatBothFormatsHold) {
  const auto dir = test::freshTempDir("convert_pairs");
  const PointCloud original = test::clouds::syntheticCloud(500, 50.0, 1.0e5);
  CloudWriteOptions as_las3;
  as_las3.las_point_format = 3;
  for (const std::string& a : formats()) {
    const fs::path source = dir / ("source" + a);
    writePointCloud(source, original, as_las3);
    for (const std::string& b : formats()) {
      SCOPED_TRACE(a + " -> " + b);
      const fs::path out = dir / ("from_" + a.substr(1) + "_to" + b);
      const ConvertResult r = convertPointCloud(source, out);
      ASSERT_EQ(r.points, original.size());
      std::set<std::string> both, lost;
      for (const auto& f : fieldsOf(a)) (fieldsOf(b).count(f) ? both : lost).insert(f);
      EXPECT_EQ(asSet(r.kept), both);
      EXPECT_EQ(asSet(r.dropped), lost);
      EXPECT_NE(r.summary().find(std::to_string(original.size()) + " points"), std::string::npos) << r.summary();

      const PointCloud got = readPointCloud(out);
      ASSERT_EQ(got.size(), original.size());
      const double tolerance = coordinateTolerance(a) + coordinateTolerance(b);
      double worst = 0.0;
      for (std::size_t i = 0; i < got.size(); ++i) {
        worst = std::max(worst, (got.points[i] - original.points[i]).cwiseAbs().maxCoeff());
      }
      EXPECT_LE(worst, tolerance);
      ASSERT_EQ(got.hasIntensity(), both.count("intensity") == 1);
      ASSERT_EQ(got.hasTime(), both.count("time") == 1);
      ASSERT_EQ(got.hasRgb(), both.count("rgb") == 1);
      if (got.hasIntensity()) {
        EXPECT_EQ(got.intensity, original.intensity);
      }
      if (got.hasTime()) {
        EXPECT_EQ(got.time, original.time);  // float64 everywhere: exact
      }
      if (got.hasRgb()) {
        EXPECT_EQ(got.rgb, original.rgb);
      }
    }
  }
}

TEST(ConvertPointCloud, LasLayoutFollowsTheInputUnlessToldOtherwise) {
  const auto dir = test::freshTempDir("convert_las_layout");
  const PointCloud original = test::clouds::syntheticCloud(50);
  CloudWriteOptions as_las3;
  as_las3.las_point_format = 3;
  writePointCloud(dir / "rgb.las", original, as_las3);
  writePointCloud(dir / "timed.pcd", original);
  writePointCloud(dir / "plain.bin", original);

  // The smallest point format that keeps the input's fields.
  EXPECT_EQ(convertPointCloud(dir / "rgb.las", dir / "a.las").output_encoding, "LAS 1.2 point format 3");
  EXPECT_EQ(convertPointCloud(dir / "timed.pcd", dir / "b.las").output_encoding, "LAS 1.2 point format 1");
  EXPECT_EQ(convertPointCloud(dir / "plain.bin", dir / "c.las").output_encoding, "LAS 1.2 point format 0");
  EXPECT_EQ(readLasHeader(dir / "c.las").point_format, 0);
  ConvertOptions v14;
  v14.write.las_version_minor = 4;
  EXPECT_EQ(convertPointCloud(dir / "rgb.las", dir / "d.las", v14).output_encoding, "LAS 1.4 point format 7");
  EXPECT_EQ(readLasHeader(dir / "d.las").version_minor, 4);
  EXPECT_EQ(readPointCloud(dir / "d.las").rgb, original.rgb);

  // An explicit point format wins, and the summary names what it loses.
  ConvertOptions format0;
  format0.las_point_format = 0;
  const ConvertResult r = convertPointCloud(dir / "rgb.las", dir / "e.las", format0);
  EXPECT_EQ(asSet(r.dropped), (std::set<std::string>{"time", "rgb"}));
  EXPECT_NE(r.summary().find("dropped time, rgb (not in LAS 1.2 point format 0)"), std::string::npos) << r.summary();

  // A coarser scale is used (1 cm grid).
  ConvertOptions coarse;
  coarse.write.las_scale = 0.01;
  convertPointCloud(dir / "timed.pcd", dir / "f.las", coarse);
  EXPECT_DOUBLE_EQ(readLasHeader(dir / "f.las").scale.x(), 0.01);

  // Options that cannot be written are refused before anything is read.
  ConvertOptions bad;
  bad.las_point_format = 7;  // needs LAS 1.4
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_THROW(convertPointCloud(dir / "rgb.las", dir / "g.las", bad), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "g.las"));
}

TEST(ConvertPointCloud, EncodingsAndKittiLayouts) {
  const auto dir = test::freshTempDir("convert_encodings");
  const PointCloud original = test::clouds::syntheticCloud(40);
  writePointCloud(dir / "in.pcd", original);
  for (const auto encoding : {PcdEncoding::Ascii, PcdEncoding::BinaryCompressed}) {
    ConvertOptions o;
    o.write.pcd_encoding = encoding;
    o.force = true;  // out.pcd again on the second pass
    const ConvertResult r = convertPointCloud(dir / "in.pcd", dir / "out.pcd", o);
    EXPECT_EQ(r.output_encoding, encoding == PcdEncoding::Ascii ? "PCD ascii" : "PCD binary_compressed");
    const auto info = describePointCloud(dir / "out.pcd");
    EXPECT_NE(info.encoding.find(encoding == PcdEncoding::Ascii ? "ascii" : "binary_compressed"), std::string::npos)
        << info.encoding;
    EXPECT_EQ(readPointCloud(dir / "out.pcd").time, original.time);
  }
  ConvertOptions ascii_ply;
  ascii_ply.write.ply_binary = false;
  convertPointCloud(dir / "in.pcd", dir / "out.ply", ascii_ply);
  EXPECT_EQ(test::readFileText(dir / "out.ply").find("format ascii 1.0"), 4u);
  EXPECT_EQ(readPointCloud(dir / "out.ply").intensity, original.intensity);

  ConvertOptions xyz_out;
  xyz_out.write.kitti_layout = KittiBinLayout::Xyz;
  const ConvertResult r = convertPointCloud(dir / "in.pcd", dir / "xyz.bin", xyz_out);
  EXPECT_EQ(asSet(r.dropped), (std::set<std::string>{"intensity", "time"}));
  EXPECT_EQ(fs::file_size(dir / "xyz.bin"), 12u * original.size());
  ConvertOptions xyz_in;
  xyz_in.read.kitti_layout = KittiBinLayout::Xyz;
  const ConvertResult back = convertPointCloud(dir / "xyz.bin", dir / "back.pcd", xyz_in);
  EXPECT_EQ(back.points, original.size());
  EXPECT_EQ(asSet(back.kept), (std::set<std::string>{"xyz"}));
}

TEST(ConvertPointCloud, SaysWhatChangesToFit) {
  const auto dir = test::freshTempDir("convert_warnings");
  PointCloud c;
  c.points = {{1, 2, 3}, {20000.0, 0, 0}};
  c.intensity = {0.25f, 7.0f};
  writePointCloud(dir / "in.ply", c, [] {
    CloudWriteOptions o;
    o.pcd_ply_double_coordinates = true;
    return o;
  }());
  const ConvertResult las = convertPointCloud(dir / "in.ply", dir / "out.las");
  ASSERT_EQ(las.warnings.size(), 1u);
  EXPECT_NE(las.warnings[0].find("intensity rounded"), std::string::npos);
  const ConvertResult pcd = convertPointCloud(dir / "in.ply", dir / "out.pcd");
  ASSERT_EQ(pcd.warnings.size(), 1u);
  EXPECT_NE(pcd.warnings[0].find("float32"), std::string::npos);
  ConvertOptions wide;
  wide.write.pcd_ply_double_coordinates = true;
  EXPECT_TRUE(convertPointCloud(dir / "in.ply", dir / "wide.pcd", wide).warnings.empty());
  EXPECT_EQ(readPointCloud(dir / "wide.pcd").points, c.points);
  // A LAS/LAZ input: what PointCloud does not hold (classification, VLRs...) is said to be left behind.
  for (const char* out : {"again.laz", "again.pcd"}) {
    const ConvertResult from_las = convertPointCloud(dir / "out.las", dir / out);
    ASSERT_FALSE(from_las.warnings.empty()) << out;
    EXPECT_NE(from_las.warnings[0].find("classification"), std::string::npos) << from_las.warnings[0];
    EXPECT_NE(from_las.warnings[0].find("VLRs"), std::string::npos) << from_las.warnings[0];
  }
}

TEST(ConvertPointCloud, BadInputFailsNamingTheFileAndLeavesOutAlone) {
  const auto dir = test::freshTempDir("convert_bad");
  writePointCloud(dir / "good.pcd", test::clouds::syntheticCloud(10));
  const auto expectUntouched = [&](const fs::path& in, const fs::path& out, const fs::path& named,
                                   const std::string& problem) {
    SCOPED_TRACE(in.filename().string() + " -> " + out.filename().string());
    const bool existed = fs::exists(out);
    const std::string before = existed ? test::readFileText(out) : std::string();
    ConvertOptions force;  // over an existing OUT: the read is what fails
    force.force = true;
    test::clouds::expectCloudError([&] { convertPointCloud(in, out, force); }, named, problem);
    EXPECT_EQ(fs::exists(out), existed);
    if (existed) {
      EXPECT_EQ(test::readFileText(out), before);
    }
    EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  };
  expectUntouched(dir / "missing.pcd", dir / "a.las", dir / "missing.pcd", "does not exist");
  expectUntouched(dir / "good.pcd", dir / "a.xyz", dir / "a.xyz", "unknown point cloud extension");
  expectUntouched(dir / "good.txt", dir / "a.las", dir / "good.txt", "unknown point cloud extension");
  // Truncated inputs, into a new OUT and over an existing one.
  const fs::path truncated_pcd = test::testDataFile("clouds/truncated_binary.pcd");
  const fs::path truncated_las = test::testDataFile("clouds/truncated_mid_record.las");
  expectUntouched(truncated_pcd, dir / "new.las", truncated_pcd, "truncated");
  writePointCloud(dir / "existing.ply", test::clouds::syntheticCloud(3));
  expectUntouched(truncated_las, dir / "existing.ply", truncated_las, "");
  expectUntouched(truncated_pcd, dir / "existing.ply", truncated_pcd, "truncated");
  // An existing OUT without force, IN as OUT even with it: refused, untouched.
  const std::string before = test::readFileText(dir / "existing.ply");
  test::clouds::expectCloudError([&] { convertPointCloud(dir / "good.pcd", dir / "existing.ply"); },
                                 dir / "existing.ply", "already exists");
  EXPECT_EQ(test::readFileText(dir / "existing.ply"), before);
  ConvertOptions force;
  force.force = true;
  const std::string good = test::readFileText(dir / "good.pcd");
  test::clouds::expectCloudError([&] { convertPointCloud(dir / "good.pcd", dir / "." / "good.pcd", force); },
                                 dir / "." / "good.pcd", "same file as the input");
  EXPECT_EQ(test::readFileText(dir / "good.pcd"), good);
}

TEST(ConvertPointCloud, LazRoundTrip) {
  const auto dir = test::freshTempDir("convert_laz");
  const PointCloud original = test::clouds::syntheticCloud(20000, 200.0, 3.0e5);
  CloudWriteOptions as_las3;
  as_las3.las_point_format = 3;
  writePointCloud(dir / "in.las", original, as_las3);
  const ConvertResult to_laz = convertPointCloud(dir / "in.las", dir / "out.laz");
  EXPECT_TRUE(to_laz.dropped.empty());
  EXPECT_LT(fs::file_size(dir / "out.laz"), fs::file_size(dir / "in.las") / 2) << "LAZ compresses";
  convertPointCloud(dir / "out.laz", dir / "back.las");
  const PointCloud a = readPointCloud(dir / "in.las"), b = readPointCloud(dir / "back.las");
  EXPECT_EQ(a.points, b.points);  // the same integers on the same grid
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.rgb, b.rgb);

  // LAS 1.4 (point format 7: layered LAZ chunks) both ways.
  ConvertOptions v14;
  v14.write.las_version_minor = 4;
  EXPECT_EQ(convertPointCloud(dir / "in.las", dir / "out14.laz", v14).output_encoding, "LAZ 1.4 point format 7");
  convertPointCloud(dir / "out14.laz", dir / "back14.las", v14);
  const PointCloud c = readPointCloud(dir / "back14.las");
  EXPECT_EQ(a.points, c.points);
  EXPECT_EQ(a.intensity, c.intensity);
  EXPECT_EQ(a.time, c.time);
  EXPECT_EQ(a.rgb, c.rgb);
}

}  // namespace
}  // namespace mapstation::io
