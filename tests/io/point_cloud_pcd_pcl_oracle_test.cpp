// Our PCD decoder against PCL, whose reader it replaced: files that PCL's writer makes from a
// cloud with many field types (I/U/F of every size, COUNT > 1, padding, HEIGHT > 1) in all three
// encodings must read back as the values written, and every real PCD file of ../shared/data must
// give exactly what pcl::PCDReader gives. PCL is only the reference here; MapStation no longer
// reads PCD with it.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>

#include "mapstation/io/point_cloud_io.hpp"
#include "pcl_oracle_helpers.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

namespace fs = std::filesystem;
using geometry::PointCloud;
using pcl::PCLPointField;
using namespace test::pcl_oracle;

// What PCL's reader gives, as MapStation would keep it.
PointCloud readWithPcl(const fs::path& file) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  EXPECT_EQ(reader.read(file.string(), blob), 0) << file;
  return cloudFromBlob(blob);
}

// ---- files written by PCL ----------------------------------------------------------------------

class PclWrittenPcd : public ::testing::TestWithParam<int> {};

TEST_P(PclWrittenPcd, ManyFieldTypesReadAsWritten) {
  const std::vector<FieldSpec> fields = {
      {"i8", PCLPointField::INT8, 2},         {"x", PCLPointField::FLOAT32, 1},  {"_", PCLPointField::UINT8, 3},
      {"y", PCLPointField::FLOAT64, 1},       {"z", PCLPointField::INT16, 1},    {"normal", PCLPointField::FLOAT32, 3},
      {"intensity", PCLPointField::UINT8, 1}, {"ring", PCLPointField::UINT16, 1}, {"t", PCLPointField::UINT32, 1},
      {"i32", PCLPointField::INT32, 1},       {"i64", PCLPointField::INT64, 1},  {"u64", PCLPointField::UINT64, 1},
  };
  PointCloud expected;
  const pcl::PCLPointCloud2 blob = manyFieldBlob(fields, expected);
  const auto file = test::freshTempDir("pcd_pcl_written") / "many.pcd";
  pcl::PCDWriter writer;
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int rc = -1;
  switch (GetParam()) {
    case 0: rc = writer.writeASCII(file.string(), blob, origin, orientation, 17); break;
    case 1: rc = writer.writeBinary(file.string(), blob, origin, orientation); break;
    default: rc = writer.writeBinaryCompressed(file.string(), blob, origin, orientation); break;
  }
  ASSERT_EQ(rc, 0);
  const PointCloud read = io::readPointCloud(file);
  expectSameCloud(expected, read);
  expectSameCloud(readWithPcl(file), read);
  const io::CloudFileInfo info = io::describePointCloud(file);
  const char* encodings[] = {"PCD 0.7 ascii", "PCD 0.7 binary", "PCD 0.7 binary_compressed"};
  EXPECT_EQ(info.encoding, encodings[GetParam()]);
}

std::string encodingName(const ::testing::TestParamInfo<int>& info) {
  const char* names[] = {"ascii", "binary", "binary_compressed"};
  return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(Encodings, PclWrittenPcd, ::testing::Values(0, 1, 2), encodingName);

// ---- real files ----------------------------------------------------------------------------------

TEST(RealPcdFiles, EveryOneReadsAsPclReadsIt) {
  MAPSTATION_SHARED_DATA_OR_SKIP(lidar, "lidar");
  expectEveryFileReadsAsPclReadsIt(lidar, ".pcd", [](const fs::path& f) { return io::readPointCloud(f); }, readWithPcl);
}

}  // namespace
}  // namespace mapstation
