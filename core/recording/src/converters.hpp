#pragma once
// Decoded messages (message_value.hpp) into MapStation types. Each throws DecodeError when the
// message lacks a field its type needs or its sizes do not agree.
#include "mapstation/geometry/trajectory.hpp"
#include "mapstation/recording/messages.hpp"
#include "message_value.hpp"

namespace mapstation::recording::detail {

LidarScan convertPointCloud2(const DecodedMessage& message);  // pointcloud2_converter.cpp
LidarScan convertLivoxCustomMsg(const DecodedMessage& message);  // livox_converter.cpp
geometry::ImuSample convertImu(const DecodedMessage& message);  // imu_converter.cpp

// A field the converter needs, or DecodeError naming it.
const Value& requireMember(const DecodedMessage& message, const Value& parent, const char* name, const char* path);
// header.stamp in seconds and header.frame_id.
double headerStamp(const DecodedMessage& message, std::string* frame_id);

}  // namespace mapstation::recording::detail
