#pragma once
// IMU streams. Two text forms are read, detected from the first non-blank line:
//  - HDMapping CSV: header `timestamp,timestampUnix,gyroX,gyroY,gyroZ,accX,accY,accZ[,imuId]`,
//    timestamps in nanoseconds, gyro in rad/s, acceleration in g. As in HDMapping, columns are
//    found by their header name and may be separated by ',' or by blanks (the Mandeye logger
//    writes `timestamp gyroX ... imuId timestampUnix`); timestampUnix is not needed;
//  - plain whitespace `t ax ay az wx wy wz` (seconds, m/s^2, rad/s), '#' comments allowed.
// HDMapping's legacy header-less rows are not accepted: without a header they cannot be told
// apart from the plain form, whose columns and units differ.
// Samples come back in SI units (seconds, rad/s, m/s^2), with t = `timestamp` / 1e9 for CSV.
#include <filesystem>

#include "mapstation/geometry/trajectory.hpp"

namespace mapstation::io {

enum class ImuFormat { HdmappingCsv, PlainWhitespace };

// Fails (IoError naming the file and line) on a wrong column count, a non-numeric or non-finite
// value, or a timestamp that goes backwards (checked per imuId when IMUs interleave).
geometry::ImuStream readImu(const std::filesystem::path& file, ImuFormat* detected = nullptr);
// Full precision (17 significant digits; CSV stamps as exact plain nanoseconds, timestampUnix 0).
// Refuses non-finite samples, timestamps going backwards, and imu ids the plain form cannot hold.
// Written through a temporary file and a rename.
void writeImu(const std::filesystem::path& file, const geometry::ImuStream& samples,
              ImuFormat format = ImuFormat::HdmappingCsv);

}  // namespace mapstation::io
