// The message decoders on hand-made bytes: PointCloud2, Imu and Livox CustomMsg in ROS 1
// serialization and CDR of both byte orders (alignment counted after the encapsulation header),
// definitions with constants / dependent types, and damaged messages.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mapstation/io/error.hpp"
#include "mapstation/recording/messages.hpp"
#include "message_bytes.hpp"

using mapstation::io::IoError;
using mapstation::test::MessageBytes;
using namespace mapstation::recording;

namespace {

using Mode = MessageBytes::Mode;

BagTopic topicOf(const std::string& name, const std::string& ros1_type, Mode mode, const std::string& definition = "") {
  BagTopic t;
  t.name = name;
  t.encoding = mode == Mode::Ros1 ? MessageEncoding::Ros1 : MessageEncoding::Cdr;
  // ROS 2 names carry "msg/".
  t.type = ros1_type;
  if (mode != Mode::Ros1) t.type.insert(t.type.find('/') + 1, "msg/");
  t.definition = definition;
  return t;
}

BagMessage messageOf(const std::vector<std::uint8_t>& bytes, std::uint64_t location = 1234) {
  BagMessage m;
  m.data = bytes.data();
  m.size = bytes.size();
  m.location = location;
  return m;
}

// Bytes of one value in the cloud's own byte order.
template <typename T>
void store(std::vector<std::uint8_t>& data, std::size_t at, T value, bool big) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  std::memcpy(data.data() + at, b, sizeof(T));
}

struct CloudField {
  const char* name;
  std::uint32_t offset;
  std::uint8_t datatype;
};

// A PointCloud2 with `fields`, its data already filled.
std::vector<std::uint8_t> pointCloud2(Mode mode, const std::vector<CloudField>& fields, std::uint32_t width,
                                      std::uint32_t height, std::uint32_t point_step, std::uint32_t row_step,
                                      const std::vector<std::uint8_t>& data, std::uint32_t sec = 100,
                                      std::uint32_t nsec = 500000000) {
  MessageBytes b(mode);
  b.header(sec, nsec, "os_sensor").u32(height).u32(width).u32(static_cast<std::uint32_t>(fields.size()));
  for (const CloudField& f : fields) b.str(f.name).u32(f.offset).u8(f.datatype).u32(1);
  b.u8(b.big() ? 1 : 0).u32(point_step).u32(row_step).u32(static_cast<std::uint32_t>(data.size())).raw(data).u8(1);
  return b.bytes();
}

class DecoderModes : public ::testing::TestWithParam<Mode> {};

TEST_P(DecoderModes, PointCloud2OusterLayoutWithPaddingAndNaN) {
  const Mode mode = GetParam();
  const bool big = mode == Mode::CdrBig;
  // Ouster: x y z (float32) + 4 padding, intensity float32 at 16, t uint32 at 20, ring uint16 at 24.
  const std::uint32_t step = 32;
  std::vector<std::uint8_t> data(3 * step, 0xEE);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float xs[3] = {1.5f, nan, -2.25f};
  for (std::uint32_t i = 0; i < 3; ++i) {
    const std::size_t p = i * step;
    store(data, p + 0, xs[i], big);
    store(data, p + 4, 0.5f * i, big);
    store(data, p + 8, 3.0f, big);
    store(data, p + 16, 10.0f + i, big);
    store(data, p + 20, std::uint32_t(1000000 * i + 7), big);  // ns
    store(data, p + 24, std::uint16_t(60 + i), big);
  }
  const auto bytes = pointCloud2(mode, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 16, 7}, {"t", 20, 6}, {"ring", 24, 4}},
                                 3, 1, step, 3 * step, data);
  const MessageDecoder decoder(topicOf("/os/points", "sensor_msgs/PointCloud2", mode), "x.bag");
  ASSERT_EQ(decoder.kind(), MessageKind::PointCloud2);
  const LidarScan scan = decoder.decodeLidar(messageOf(bytes));
  EXPECT_DOUBLE_EQ(scan.stamp, 100.5);
  EXPECT_EQ(scan.frame_id, "os_sensor");
  ASSERT_EQ(scan.cloud.size(), 2u);
  EXPECT_EQ(scan.dropped_non_finite, 1u);
  EXPECT_DOUBLE_EQ(scan.cloud.points[0].x(), 1.5);
  EXPECT_DOUBLE_EQ(scan.cloud.points[1].x(), -2.25);
  EXPECT_DOUBLE_EQ(scan.cloud.points[1].y(), 1.0);
  EXPECT_FLOAT_EQ(scan.cloud.intensity[1], 12.0f);
  ASSERT_EQ(scan.cloud.time.size(), 2u);
  EXPECT_NEAR(scan.cloud.time[0], 7e-9, 1e-15);
  EXPECT_NEAR(scan.cloud.time[1], 2e-3 + 7e-9, 1e-12);
  ASSERT_EQ(scan.ring.size(), 2u);
  EXPECT_EQ(scan.ring[1], 62);
}

TEST_P(DecoderModes, ImuAlignsDoublesAfterTheHeader) {
  const Mode mode = GetParam();
  MessageBytes b(mode);
  b.header(1700000000, 250000000, "imu_link");  // "imu_link" makes the next double unaligned in CDR
  b.f64(0).f64(0).f64(0).f64(1);
  for (int i = 0; i < 9; ++i) b.f64(0.01 * i);
  b.f64(0.1).f64(-0.2).f64(0.3);
  for (int i = 0; i < 9; ++i) b.f64(0);
  b.f64(1.0).f64(2.0).f64(9.81);
  for (int i = 0; i < 9; ++i) b.f64(0);
  const MessageDecoder decoder(topicOf("/imu", "sensor_msgs/Imu", mode), "x.bag");
  const auto s = decoder.decodeImu(messageOf(b.bytes()));
  EXPECT_NEAR(s.t, 1700000000.25, 1e-6);
  EXPECT_DOUBLE_EQ(s.gyro.y(), -0.2);
  EXPECT_DOUBLE_EQ(s.gyro.z(), 0.3);
  EXPECT_DOUBLE_EQ(s.acc.x(), 1.0);
  EXPECT_DOUBLE_EQ(s.acc.z(), 9.81);
}

std::vector<std::uint8_t> customMsg(Mode mode, std::uint32_t points) {
  MessageBytes b(mode);
  b.header(10, 0, "livox_frame");
  b.put<std::uint64_t>(1700000000123456789ull).u32(points).u8(3).u8(0).u8(0).u8(0).u32(points);
  for (std::uint32_t i = 0; i < points; ++i) {
    b.u32(1000 * i).f32(1.0f + i).f32(-1.0f * i).f32(0.25f).u8(static_cast<std::uint8_t>(100 + i)).u8(0x10).u8(i % 6);
  }
  return b.bytes();
}

TEST_P(DecoderModes, LivoxCustomMsgBothDrivers) {
  const Mode mode = GetParam();
  for (const char* type : {"livox_ros_driver/CustomMsg", "livox_ros_driver2/CustomMsg"}) {
    const MessageDecoder decoder(topicOf("/livox/lidar", type, mode), "x.bag");
    ASSERT_EQ(decoder.kind(), MessageKind::LivoxCustomMsg);
    const auto bytes = customMsg(mode, 7);
    const LidarScan scan = decoder.decodeLidar(messageOf(bytes));
    EXPECT_NEAR(scan.stamp, 1700000000.123456789, 1e-6);
    EXPECT_EQ(scan.frame_id, "livox_frame");
    ASSERT_EQ(scan.cloud.size(), 7u);
    EXPECT_DOUBLE_EQ(scan.cloud.points[6].x(), 7.0);
    EXPECT_DOUBLE_EQ(scan.cloud.points[6].y(), -6.0);
    EXPECT_DOUBLE_EQ(scan.cloud.points[3].z(), 0.25);
    EXPECT_FLOAT_EQ(scan.cloud.intensity[5], 105.0f);
    EXPECT_NEAR(scan.cloud.time[6], 6e-6, 1e-15);
    EXPECT_EQ(scan.ring[5], 5);
  }
}

TEST_P(DecoderModes, MessageShorterThanItsDefinitionIsAnIoError) {
  const Mode mode = GetParam();
  const auto full = customMsg(mode, 5);
  const MessageDecoder decoder(topicOf("/livox/lidar", "livox_ros_driver/CustomMsg", mode), "rec.bag");
  for (std::size_t cut : {std::size_t(0), std::size_t(3), std::size_t(9), std::size_t(30), full.size() - 1}) {
    const std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    try {
      decoder.decodeLidar(messageOf(part, 4242));
      FAIL() << "no error for a message cut at " << cut;
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("rec.bag"), std::string::npos) << what;
      EXPECT_NE(what.find("/livox/lidar"), std::string::npos) << what;
      EXPECT_NE(what.find("4242"), std::string::npos) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Encodings, DecoderModes, ::testing::Values(Mode::Ros1, Mode::CdrLittle, Mode::CdrBig),
                         [](const auto& info) {
                           return std::string(info.param == Mode::Ros1 ? "Ros1" : info.param == Mode::CdrLittle ? "CdrLittle" : "CdrBig");
                         });

TEST(MessageDecoder, CdrAlignmentCountsFromAfterTheEncapsulationHeader) {
  // Hand-laid CDR little-endian Imu header: sec, nanosec, string "ab" (len 3 incl. NUL) ends at
  // offset 4+4+4+4+3 = 19 from the start, 15 after the header -> 1 padding byte to 16, not 5 to 24.
  std::vector<std::uint8_t> b = {0, 1, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 'a', 'b', 0, 0xFF};
  auto f64 = [&](double v) {
    std::uint8_t raw[8];
    std::memcpy(raw, &v, 8);
    b.insert(b.end(), raw, raw + 8);
  };
  for (int i = 0; i < 4 + 9; ++i) f64(0);
  f64(4.0), f64(5.0), f64(6.0);
  for (int i = 0; i < 9; ++i) f64(0);
  f64(7.0), f64(8.0), f64(9.0);
  for (int i = 0; i < 9; ++i) f64(0);
  const MessageDecoder decoder(topicOf("/imu", "sensor_msgs/Imu", Mode::CdrLittle), "x.mcap");
  const auto s = decoder.decodeImu(messageOf(b));
  EXPECT_DOUBLE_EQ(s.t, 5.0);
  EXPECT_DOUBLE_EQ(s.gyro.x(), 4.0);
  EXPECT_DOUBLE_EQ(s.acc.z(), 9.0);
}

TEST(MessageDecoder, UnknownCdrEncapsulationIsRefused) {
  const auto bytes = customMsg(Mode::CdrLittle, 1);
  std::vector<std::uint8_t> bad = bytes;
  bad[1] = 9;
  const MessageDecoder decoder(topicOf("/l", "livox_ros_driver2/CustomMsg", Mode::CdrLittle), "x.mcap");
  EXPECT_THROW(decoder.decodeLidar(messageOf(bad)), IoError);
}

TEST(MessageDecoder, VelodyneAndHesaiTimesBecomeRelativeSeconds) {
  for (const char* name : {"time", "timestamp"}) {
    const bool hesai = std::string(name) == "timestamp";
    const std::uint32_t step = hesai ? 32 : 22;
    std::vector<std::uint8_t> data(2 * step, 0);
    for (std::uint32_t i = 0; i < 2; ++i) {
      store(data, i * step + 0, 1.0f, false);
      store(data, i * step + 4, 2.0f, false);
      store(data, i * step + 8, 3.0f, false);
      store(data, i * step + 12, 9.0f, false);
      store(data, i * step + 16, std::uint16_t(i), false);
      if (hesai) store(data, i * step + 24, 1700000000.5 + 0.01 * i, false);
      else store(data, i * step + 18, 0.02f * i, false);
    }
    const std::vector<CloudField> fields = {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 12, 7}, {"ring", 16, 4},
                                            {name, hesai ? 24u : 18u, std::uint8_t(hesai ? 8 : 7)}};
    const auto bytes = pointCloud2(Mode::Ros1, fields, 2, 1, step, 2 * step, data, hesai ? 1700000000 : 100, 500000000);
    const MessageDecoder decoder(topicOf("/points", "sensor_msgs/PointCloud2", Mode::Ros1), "x.bag");
    const LidarScan scan = decoder.decodeLidar(messageOf(bytes));
    ASSERT_EQ(scan.cloud.time.size(), 2u) << name;
    EXPECT_NEAR(scan.cloud.time[0], 0.0, 1e-6) << name;
    EXPECT_NEAR(scan.cloud.time[1], hesai ? 0.01 : 0.02, 1e-6) << name;
  }
}

TEST(MessageDecoder, CloudWhoseDataIsShorterThanItsSizesSay) {
  std::vector<std::uint8_t> data(10 * 16, 0);
  // width 11 x point_step 16 needs 176 bytes, data has 160.
  const auto bytes = pointCloud2(Mode::Ros1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 11, 1, 16, 176, data);
  const MessageDecoder decoder(topicOf("/points", "sensor_msgs/PointCloud2", Mode::Ros1), "x.bag");
  EXPECT_THROW(decoder.decodeLidar(messageOf(bytes)), IoError);
  // A field beyond point_step, an unknown datatype, a cloud without z, an absurd height.
  for (const auto& fields : std::vector<std::vector<CloudField>>{{{"x", 0, 7}, {"y", 4, 7}, {"z", 14, 7}},
                                                                {{"x", 0, 7}, {"y", 4, 9}, {"z", 8, 7}},
                                                                {{"x", 0, 7}, {"y", 4, 7}}}) {
    const auto b = pointCloud2(Mode::Ros1, fields, 10, 1, 16, 160, data);
    EXPECT_THROW(decoder.decodeLidar(messageOf(b)), IoError);
  }
  const auto tall = pointCloud2(Mode::Ros1, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 10, 4000000000u, 16, 160, data);
  EXPECT_THROW(decoder.decodeLidar(messageOf(tall)), IoError);
}

TEST(MessageDecoder, StoredDefinitionWithConstantsCommentsAndDependencies) {
  // A ROS 1 style definition of a Livox message with every kind of line the parser must pass.
  const std::string definition =
      "# Livox publishes this\n"
      "Header header    # the header\n"
      "uint64 timebase\n"
      "uint32 point_num\n"
      "uint8  lidar_id\n"
      "uint8[3]  rsvd\n"
      "uint8 MODE_A = 1\n"
      "string NAME=abc # not a comment\n"
      "CustomPoint[] points\n"
      "\n================================================================================\n"
      "MSG: std_msgs/Header\n"
      "uint32 seq\ntime stamp\nstring frame_id\n"
      "================================================================================\n"
      "MSG: livox_ros_driver/CustomPoint\n"
      "uint32 offset_time\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 reflectivity\nuint8 tag\nuint8 line\n";
  const MessageDecoder decoder(topicOf("/livox/lidar", "livox_ros_driver/CustomMsg", Mode::Ros1, definition), "x.bag");
  const auto bytes = customMsg(Mode::Ros1, 3);
  EXPECT_EQ(decoder.decodeLidar(messageOf(bytes)).cloud.size(), 3u);
}

TEST(MessageDecoder, Ros2SchemaWithBoundedTypesAndDefaults) {
  const std::string definition =
      "std_msgs/Header header\n"
      "uint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
      "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense true\nstring note 'a=b' # default with '='\n"
      "================================================================================\n"
      "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring<=64 frame_id\n"
      "================================================================================\n"
      "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
      "================================================================================\n"
      "MSG: sensor_msgs/PointField\nuint8 INT8    = 1\nstring name\nuint32 offset\nuint8  datatype\nuint32 count\n";
  std::vector<std::uint8_t> data(12, 0);
  store(data, 0, 4.0f, false);
  auto bytes = pointCloud2(Mode::CdrLittle, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 1, 1, 12, 12, data);
  // The string field `note` after is_dense: length 4 (aligned), "a=b" and its NUL.
  while ((bytes.size() - 4) % 4 != 0) bytes.push_back(0);
  bytes.insert(bytes.end(), {4, 0, 0, 0, 'a', '=', 'b', 0});
  const MessageDecoder decoder(topicOf("/p", "sensor_msgs/PointCloud2", Mode::CdrLittle, definition), "x.mcap");
  const LidarScan scan = decoder.decodeLidar(messageOf(bytes));
  ASSERT_EQ(scan.cloud.size(), 1u);
  EXPECT_DOUBLE_EQ(scan.cloud.points[0].x(), 4.0);
  EXPECT_FALSE(scan.cloud.hasTime());
  // `note` is a field (not a constant): without its bytes the message is short.
  bytes.resize(bytes.size() - 8);
  EXPECT_THROW(decoder.decodeLidar(messageOf(bytes)), IoError);
}

TEST(MessageDecoder, BadDefinitionsAreIoErrorsNamingTheTopic) {
  for (const std::string& definition : {std::string("Header header\nMissingType thing\n"),
                                        std::string("Header header\nuint8[x] bad\n"),
                                        std::string("uint32 a\n===\nnot a MSG line\n"),
                                        std::string("Header header\nLoop l\n===\nMSG: sensor_msgs/Loop\nLoop again\n")}) {
    try {
      MessageDecoder decoder(topicOf("/imu", "sensor_msgs/Imu", Mode::Ros1, definition), "x.bag");
      FAIL() << "accepted: " << definition;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("/imu"), std::string::npos) << e.what();
    }
  }
  // A type we do not decode needs no definition at all.
  EXPECT_EQ(MessageDecoder(topicOf("/tf", "tf2_msgs/TFMessage", Mode::Ros1), "x.bag").kind(), MessageKind::Other);
}

}  // namespace

namespace {

// A stored PointCloud2 definition whose size fields are 64-bit: their products would wrap.
TEST(MessageDecoder, CloudSizesWiderThan32BitsAreRefused) {
  auto definition = [](const char* width_type, const char* offset_type) {
    return std::string("Header header\nuint32 height\n") + width_type +
           " width\nsensor_msgs/PointField[] fields\nbool is_bigendian\nuint32 point_step\nuint32 row_step\n"
           "uint8[] data\nbool is_dense\n"
           "================================================================================\n"
           "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n"
           "================================================================================\n"
           "MSG: sensor_msgs/PointField\nstring name\n" +
           offset_type + " offset\nuint8 datatype\nuint32 count\n";
  };
  auto bytes = [](bool wide_width, bool wide_offset, std::uint32_t row_step) {
    MessageBytes b(Mode::Ros1);
    b.header(100, 0, "f").u32(4);
    if (wide_width) b.put<std::uint64_t>(std::uint64_t{1} << 62);
    else b.u32(2);
    b.u32(3);
    const char* names[] = {"x", "y", "z"};
    for (std::uint32_t i = 0; i < 3; ++i) {
      b.str(names[i]);
      if (wide_offset) b.put<std::int64_t>(i == 0 ? -4 : 0);
      else b.u32(0);
      b.u8(7).u32(1);
    }
    b.u8(0).u32(4).u32(row_step).u32(64).raw(std::vector<std::uint8_t>(64, 0)).u8(1);
    return b.bytes();
  };
  for (std::uint32_t row_step : {0u, 1u}) {
    const MessageDecoder decoder(topicOf("/points", "sensor_msgs/PointCloud2", Mode::Ros1, definition("uint64", "uint32")),
                                 "wide.bag");
    try {
      decoder.decodeLidar(messageOf(bytes(true, false, row_step)));
      FAIL() << "accepted a uint64 width";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("wide.bag"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
    }
  }
  const MessageDecoder offsets(topicOf("/points", "sensor_msgs/PointCloud2", Mode::Ros1, definition("uint32", "int64")),
                               "wide.bag");
  try {
    offsets.decodeLidar(messageOf(bytes(false, true, 16)));
    FAIL() << "accepted an int64 offset";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("offset"), std::string::npos) << e.what();
  }
  // The same layout with 32-bit sizes decodes.
  const MessageDecoder good(topicOf("/points", "sensor_msgs/PointCloud2", Mode::Ros1, definition("uint32", "uint32")),
                            "wide.bag");
  EXPECT_EQ(good.decodeLidar(messageOf(bytes(false, false, 16))).cloud.size(), 8u);
}

}  // namespace

namespace {

// Types that serialize to nothing: their arrays are bounded by the message's bytes (an element
// counts as one byte), and a message makes at most about one Value per byte.
TEST(MessageDecoder, ArraysOfEmptyTypesAreBoundedByTheMessage) {
  const std::string sep = "\n================================================================================\n";
  const std::string nested = "Header header\npkg/E1[1000000] a" + sep + "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id" +
                             sep + "MSG: pkg/E1\npkg/E2[1000000] b" + sep + "MSG: pkg/E2\n";
  const std::string wide = "Header header\npkg/E[] e" + sep + "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id" +
                           sep + "MSG: pkg/E\npkg/Z a\npkg/Z b\npkg/Z c\npkg/Z d\npkg/Z e\npkg/Z f\npkg/Z g\npkg/Z h" +
                           sep + "MSG: pkg/Z\n";
  MessageBytes small(Mode::Ros1);
  small.header(1, 0, "f");
  MessageBytes many(Mode::Ros1);
  many.header(1, 0, "f").u32(3000).raw(std::vector<std::uint8_t>(3000, 0));
  for (const auto& [definition, bytes] : {std::make_pair(nested, small.bytes()), std::make_pair(wide, many.bytes())}) {
    const MessageDecoder decoder(topicOf("/imu", "sensor_msgs/Imu", Mode::Ros1, definition), "empty.bag");
    try {
      decoder.decodeImu(messageOf(bytes));
      FAIL() << "accepted: " << definition;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("empty.bag"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos) << e.what();
    }
  }
}

}  // namespace

namespace {

// The unit of a message's location follows the bag's format, not the file's name.
TEST(MessageDecoder, LocationUnitFollowsTheBagFormat) {
  const auto bytes = pointCloud2(Mode::CdrLittle, {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 2, 1, 12, 24,
                                 std::vector<std::uint8_t>(12, 0));  // 24 bytes of data needed, 12 given
  auto locationOf = [&](BagFormat format, const char* file) {
    BagTopic t = topicOf("/p", "sensor_msgs/PointCloud2", Mode::CdrLittle);
    t.format = format;
    try {
      MessageDecoder(t, file).decodeLidar(messageOf(bytes, 77));
    } catch (const IoError& e) {
      return e.location();
    }
    return std::string("accepted");
  };
  EXPECT_NE(locationOf(BagFormat::Ros2Sqlite, "recording").find("row 77"), std::string::npos);
  EXPECT_NE(locationOf(BagFormat::Ros2Mcap, "renamed.db3").find("byte 77"), std::string::npos);
  EXPECT_NE(locationOf(BagFormat::Ros1, "x.bag").find("byte 77"), std::string::npos);
}

}  // namespace
