#pragma once
// Seeds for the ROS fuzz targets, built byte by byte (MapStation writes no bags): ROS 1 bags
// (indexed and not, chunks uncompressed) holding a PointCloud2, a Livox CustomMsg and an Imu, and
// the same messages alone in ROS 1 serialization and CDR for ros_message.
#include <string>
#include <utility>
#include <vector>

namespace mapstation::fuzz {

// (file name, bytes) per seed.
std::vector<std::pair<std::string, std::string>> rosbag1Seeds();
std::vector<std::pair<std::string, std::string>> rosMessageSeeds();

}  // namespace mapstation::fuzz
