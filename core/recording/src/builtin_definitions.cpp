// The standard .msg texts (comments and constants left out) of the types MapStation decodes,
// ROS 1 and ROS 2 flavours; they differ in Header (ROS 2 has no seq) and time.
#include "builtin_definitions.hpp"


namespace mapstation::recording::detail {
namespace {

struct Builtin {
  const char* type;
  const char* ros1;  // nullptr: same text as ROS 2
  const char* ros2;
};

constexpr Builtin kBuiltins[] = {
    {"std_msgs/Header", "uint32 seq\ntime stamp\nstring frame_id\n",
     "builtin_interfaces/Time stamp\nstring frame_id\n"},
    {"builtin_interfaces/Time", nullptr, "int32 sec\nuint32 nanosec\n"},
    {"builtin_interfaces/Duration", nullptr, "int32 sec\nuint32 nanosec\n"},
    {"sensor_msgs/PointField", nullptr, "string name\nuint32 offset\nuint8 datatype\nuint32 count\n"},
    {"sensor_msgs/PointCloud2", "Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n"
                                "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
     "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
     "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"},
    {"geometry_msgs/Quaternion", nullptr, "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"},
    {"geometry_msgs/Vector3", nullptr, "float64 x\nfloat64 y\nfloat64 z\n"},
    {"sensor_msgs/Imu", "Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
                        "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
                        "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
     "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
     "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
     "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"},
    {"livox_ros_driver/CustomPoint", nullptr,
     "uint32 offset_time\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 reflectivity\nuint8 tag\nuint8 line\n"},
    {"livox_ros_driver2/CustomPoint", nullptr,
     "uint32 offset_time\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 reflectivity\nuint8 tag\nuint8 line\n"},
    {"livox_ros_driver/CustomMsg",
     "Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\nCustomPoint[] points\n",
     "std_msgs/Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\n"
     "livox_ros_driver/CustomPoint[] points\n"},
    {"livox_ros_driver2/CustomMsg",
     "Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\nCustomPoint[] points\n",
     "std_msgs/Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\n"
     "livox_ros_driver2/CustomPoint[] points\n"},
};

}  // namespace

const char* builtinDefinition(const std::string& type, Flavor flavor) {
  for (const Builtin& b : kBuiltins) {
    if (type != b.type) continue;
    if (flavor == Flavor::Ros1 && b.ros1) return b.ros1;
    return b.ros2;
  }
  return nullptr;
}

}  // namespace mapstation::recording::detail
