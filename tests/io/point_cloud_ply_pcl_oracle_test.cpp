// Our PLY decoder against PCL's PLY reader, which it replaced: files that PCL's writer makes from a
// cloud of many field types (organized, so with obj_info and a range_grid element of lists after
// the vertices; and unorganized), binary and ASCII, and every real PLY file of ../shared/data and
// tests/data must give exactly what pcl::PLYReader gives. PCL is only the reference here.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>

#include <algorithm>

#include "mapstation/io/point_cloud_io.hpp"
#include "pcl_oracle_helpers.hpp"
#include "point_cloud_test_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using geometry::PointCloud;
using pcl::PCLPointField;
using namespace test::pcl_oracle;

PointCloud readWithPcl(const fs::path& file) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 blob;
  pcl::PLYReader reader;
  EXPECT_EQ(reader.read(file.string(), blob), 0) << file;
  return cloudFromBlob(blob);
}

struct Written {
  bool binary;
  bool organized;
};

class PclWrittenPly : public ::testing::TestWithParam<Written> {};

TEST_P(PclWrittenPly, ManyFieldTypesReadAsPclReadsThem) {
  // PLY has no 64-bit integers and no padding fields.
  const std::vector<FieldSpec> fields = {
      {"i8", PCLPointField::INT8, 1},        {"x", PCLPointField::FLOAT32, 1},  {"ring", PCLPointField::UINT16, 1},
      {"y", PCLPointField::FLOAT64, 1},      {"z", PCLPointField::INT16, 1},    {"intensity", PCLPointField::UINT8, 1},
      {"t", PCLPointField::UINT32, 1},       {"i32", PCLPointField::INT32, 1},  {"curv", PCLPointField::FLOAT32, 1},
  };
  PointCloud expected;
  pcl::PCLPointCloud2 blob = manyFieldBlob(fields, expected);
  if (!GetParam().organized) {
    blob.width *= blob.height;
    blob.height = 1;
    blob.row_step = blob.point_step * blob.width;
  }
  const auto file = test::freshTempDir("ply_pcl_written") / "many.ply";
  pcl::PLYWriter writer;
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const int rc = GetParam().binary ? writer.writeBinary(file.string(), blob, origin, orientation, false)
                                   : writer.writeASCII(file.string(), blob, origin, orientation, 8, false);
  ASSERT_EQ(rc, 0);
  const PointCloud read = io::readPointCloud(file);
  expectSameCloud(readWithPcl(file), read);
  // The values as written, where the file keeps them exactly (PCL's ASCII writer rounds floats).
  if (GetParam().binary) expectSameCloud(expected, read);
}

std::string writtenName(const ::testing::TestParamInfo<Written>& info) {
  return std::string(info.param.binary ? "binary" : "ascii") + (info.param.organized ? "_organized" : "_unorganized");
}

INSTANTIATE_TEST_SUITE_P(Encodings, PclWrittenPly,
                         ::testing::Values(Written{true, true}, Written{true, false}, Written{false, true},
                                           Written{false, false}),
                         writtenName);

TEST(OurPlyFiles, ReadAsPclReadsThem) {
  const auto dir = test::freshTempDir("ply_ours_vs_pcl");
  const PointCloud cloud = test::clouds::syntheticCloud(500, 30.0, 5.0);
  int i = 0;
  for (bool binary : {false, true}) {
    for (bool doubles : {false, true}) {
      io::CloudWriteOptions options;
      options.ply_binary = binary;
      options.pcd_ply_double_coordinates = doubles;
      const fs::path file = dir / ("o" + std::to_string(i++) + ".ply");
      io::writePointCloud(file, cloud, options);
      SCOPED_TRACE(file.string());
      expectSameCloud(readWithPcl(file), io::readPointCloud(file));
    }
  }
  expectSameCloud(readWithPcl(test::testDataFile("clouds/big_endian.ply")),
                  io::readPointCloud(test::testDataFile("clouds/big_endian.ply")));
}

TEST(RealPlyFiles, EveryOneReadsAsPclReadsIt) {
  MAPSTATION_SHARED_DATA_OR_SKIP(data, "");
  expectEveryFileReadsAsPclReadsIt(data, ".ply", [](const fs::path& f) { return io::readPointCloud(f); }, readWithPcl);
}

}  // namespace
}  // namespace mapstation
