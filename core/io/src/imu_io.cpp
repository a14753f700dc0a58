#include "mapstation/io/imu_io.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"
#include "text_format_support.hpp"

namespace mapstation::io {
namespace {

constexpr double kNanosecondsPerSecond = 1e9;

// Where each quantity sits in an HDMapping CSV row. HDMapping (and the Mandeye logger that writes
// these files) locates columns by header name and accepts ',', ' ' or '\t' between them, so the
// order is taken from the header, not assumed.
struct HdmappingLayout {
  bool comma_separated = true;
  std::size_t column_count = 0;
  int timestamp = -1;
  std::array<int, 3> gyro{-1, -1, -1};
  std::array<int, 3> acc{-1, -1, -1};
  int imu_id = -1;  // optional; samples default to IMU 0
};

std::vector<std::string_view> splitRow(std::string_view line, bool comma_separated) {
  // CSV keeps empty fields so that "1,,2" is an error instead of a silently shifted row.
  return comma_separated ? splitFields(line, ',') : splitTokens(line, " \t");
}

bool isHdmappingHeader(std::string_view line) {
  for (const auto token : splitTokens(line, ", \t")) {
    if (token == "timestamp" || token == "gyroX" || token == "accX") return true;
  }
  return false;
}

HdmappingLayout parseHeader(const TextReader& reader, std::string_view line) {
  HdmappingLayout layout;
  layout.comma_separated = line.find(',') != std::string_view::npos;
  const auto names = splitRow(line, layout.comma_separated);
  layout.column_count = names.size();
  const char* const kGyro[3] = {"gyroX", "gyroY", "gyroZ"};
  const char* const kAcc[3] = {"accX", "accY", "accZ"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int column = static_cast<int>(i);
    if (names[i] == "timestamp") layout.timestamp = column;
    if (names[i] == "imuId") layout.imu_id = column;
    for (int k = 0; k < 3; ++k) {
      if (names[i] == kGyro[k]) layout.gyro[k] = column;
      if (names[i] == kAcc[k]) layout.acc[k] = column;
    }
  }
  std::string missing;
  if (layout.timestamp < 0) missing += " timestamp";
  for (int k = 0; k < 3; ++k) {
    if (layout.gyro[k] < 0) missing += std::string(" ") + kGyro[k];
    if (layout.acc[k] < 0) missing += std::string(" ") + kAcc[k];
  }
  if (!missing.empty()) reader.fail("HDMapping IMU header lacks the column(s)" + missing);
  return layout;
}

// Samples of one IMU must come in time order; several IMUs (imuId) may interleave.
class TimeOrderCheck {
 public:
  void check(const TextReader& reader, const geometry::ImuSample& sample) {
    auto [it, inserted] = last_.try_emplace(sample.imu_id, Last{sample.t, reader.lineNumber()});
    if (inserted) return;
    if (sample.t < it->second.t) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "timestamp goes backwards: %.9f s after %.9f s at line %zu (IMU %d)", sample.t,
                    it->second.t, it->second.line, sample.imu_id);
      reader.fail(text);
    }
    it->second = Last{sample.t, reader.lineNumber()};
  }

 private:
  struct Last {
    double t;
    std::size_t line;
  };
  std::unordered_map<int, Last> last_;
};

geometry::ImuSample parseHdmappingRow(const TextReader& reader, std::string_view line,
                                      const HdmappingLayout& layout) {
  const auto fields = splitRow(line, layout.comma_separated);
  if (fields.size() != layout.column_count) {
    reader.fail("expected " + std::to_string(layout.column_count) + " columns as in the header, got " +
                std::to_string(fields.size()));
  }
  const char* const kGyro[3] = {"gyroX", "gyroY", "gyroZ"};
  const char* const kAcc[3] = {"accX", "accY", "accZ"};
  geometry::ImuSample sample;
  sample.t = reader.toDouble(fields[layout.timestamp], "timestamp") / kNanosecondsPerSecond;
  for (int k = 0; k < 3; ++k) {
    sample.gyro[k] = reader.toDouble(fields[layout.gyro[k]], kGyro[k]);
    // HDMapping stores specific force in g (its AHRS takes g directly).
    sample.acc[k] = reader.toDouble(fields[layout.acc[k]], kAcc[k]) * geometry::kStandardGravity;
  }
  if (layout.imu_id >= 0) {
    const std::int64_t id = reader.toInt(fields[layout.imu_id], "imuId");
    if (id < 0 || id > 1'000'000) reader.fail("imuId " + std::to_string(id) + " is out of range");
    sample.imu_id = static_cast<int>(id);
  }
  return sample;
}

geometry::ImuSample parsePlainRow(const TextReader& reader, std::string_view line) {
  const auto tokens = splitTokens(line);
  if (tokens.size() != 7) {
    reader.fail("expected 7 columns (t ax ay az wx wy wz), got " + std::to_string(tokens.size()));
  }
  static const char* const kNames[7] = {"t", "ax", "ay", "az", "wx", "wy", "wz"};
  double v[7];
  detail::parseNumbers(reader, tokens, 0, 7, kNames, v);
  geometry::ImuSample sample;
  sample.t = v[0];
  sample.acc = Eigen::Vector3d(v[1], v[2], v[3]);
  sample.gyro = Eigen::Vector3d(v[4], v[5], v[6]);
  return sample;
}

// Same rules as the reader, so that whatever we write reads back.
void validateForWriting(const std::filesystem::path& file, const geometry::ImuStream& samples,
                        ImuFormat format) {
  std::unordered_map<int, double> last;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const std::string which = "IMU sample " + std::to_string(i);
    if (!std::isfinite(s.t) || !s.gyro.allFinite() || !s.acc.allFinite()) {
      fail(file, which + " has a non-finite value; nothing was written");
    }
    if (format == ImuFormat::PlainWhitespace && s.imu_id != 0) {
      fail(file, which + " belongs to IMU " + std::to_string(s.imu_id) +
                     ", but the plain form has no IMU id column; write HDMapping CSV instead");
    }
    if (s.imu_id < 0) fail(file, which + " has a negative IMU id");
    auto [it, inserted] = last.try_emplace(s.imu_id, s.t);
    if (!inserted && s.t < it->second) fail(file, which + ": timestamp goes backwards; nothing was written");
    it->second = s.t;
  }
}

}  // namespace

geometry::ImuStream readImu(const std::filesystem::path& file, ImuFormat* detected) {
  TextReader reader(file);
  std::string line;
  bool found_first = false;
  while (reader.next(line)) {
    if (!trim(line).empty()) {
      found_first = true;
      break;
    }
  }
  if (!found_first) fail(file, "file is empty (no IMU header or samples)");

  // The first non-blank line decides: an HDMapping header names its columns, the plain form
  // starts with numbers or a '#' comment.
  const bool hdmapping = trim(line).front() != '#' && isHdmappingHeader(line);
  if (detected) *detected = hdmapping ? ImuFormat::HdmappingCsv : ImuFormat::PlainWhitespace;

  geometry::ImuStream samples;
  TimeOrderCheck order;
  if (hdmapping) {
    const HdmappingLayout layout = parseHeader(reader, line);
    while (reader.next(line)) {
      if (trim(line).empty()) continue;
      samples.push_back(parseHdmappingRow(reader, line, layout));
      order.check(reader, samples.back());
    }
  } else {
    do {
      if (isBlankOrComment(line)) continue;
      samples.push_back(parsePlainRow(reader, line));
      order.check(reader, samples.back());
    } while (reader.next(line));
  }
  return samples;
}

void writeImu(const std::filesystem::path& file, const geometry::ImuStream& samples, ImuFormat format) {
  validateForWriting(file, samples, format);
  std::string out;
  out.reserve(samples.size() * 160 + 128);
  if (format == ImuFormat::HdmappingCsv) {
    // The sample carries no separate unix clock, so timestampUnix is written as 0, which
    // HDMapping's readers treat as "not available".
    out += "timestamp,timestampUnix,gyroX,gyroY,gyroZ,accX,accY,accZ,imuId\n";
    for (const auto& s : samples) {
      detail::appendFixed(out, s.t * kNanosecondsPerSecond);
      out += ",0";
      for (int k = 0; k < 3; ++k) {
        out += ',';
        detail::appendNumber(out, s.gyro[k]);
      }
      for (int k = 0; k < 3; ++k) {
        out += ',';
        detail::appendNumber(out, s.acc[k] / geometry::kStandardGravity);
      }
      out += ',';
      out += std::to_string(s.imu_id);
      out += '\n';
    }
  } else {
    out += "# t ax ay az wx wy wz (s, m/s^2, rad/s)\n";
    for (const auto& s : samples) {
      detail::appendNumber(out, s.t);
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        detail::appendNumber(out, s.acc[k]);
      }
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        detail::appendNumber(out, s.gyro[k]);
      }
      out += '\n';
    }
  }
  writeFileAtomically(file, out);
}

}  // namespace mapstation::io
