#pragma once
// IMU streams. Two text forms are read, detected from the first line:
//  - HDMapping CSV: header `timestamp,timestampUnix,gyroX,gyroY,gyroZ,accX,accY,accZ[,imuId]`,
//    timestamps in nanoseconds, gyro in rad/s, acceleration in g;
//  - plain whitespace `t ax ay az wx wy wz` (seconds, m/s^2, rad/s), '#' comments allowed.
// Samples come back in SI units (seconds, rad/s, m/s^2).
#include <filesystem>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::io {

enum class ImuFormat { HdmappingCsv, PlainWhitespace };

geometry::ImuStream readImu(const std::filesystem::path& file, ImuFormat* detected = nullptr);
// Timestamps must not go backwards; a non-finite value is an error naming the line.
void writeImu(const std::filesystem::path& file, const geometry::ImuStream& samples,
              ImuFormat format = ImuFormat::HdmappingCsv);

}  // namespace mapstation::io
