// PLY writing, ASCII and binary_little_endian, vertices only: x, y, z (float or double), then
// intensity (float) and time (double) when the cloud has them. Our own rather than PCL's writer:
// PCL's ASCII writer prints 6 significant digits whatever precision it is given (float32 values
// did not survive a round trip) and its binary writer refuses an empty cloud.
#include <cstdio>
#include <string>

#include "cloud_decoding.hpp"
#include "little_endian.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::io::detail {
namespace {

std::string header(const geometry::PointCloud& cloud, bool binary, bool double_coordinates) {
  const char* coordinate = double_coordinates ? "double" : "float";
  std::string h = "ply\nformat ";
  h += binary ? "binary_little_endian" : "ascii";
  h += " 1.0\ncomment written by MapStation\nelement vertex " + std::to_string(cloud.size()) + "\n";
  for (const char* axis : {"x", "y", "z"}) h += std::string("property ") + coordinate + " " + axis + "\n";
  if (cloud.hasIntensity()) h += "property float intensity\n";
  if (cloud.hasTime()) h += "property double time\n";
  return h + "end_header\n";
}

// Shortest "%.Ng" that reads back to the same value: 9 digits for float32, 17 for float64.
void appendNumber(std::string& out, double value, bool is_float32) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, is_float32 ? "%.9g" : "%.17g", value);
  out += buffer;
}

template <typename T>
void appendBinary(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  storeLittleEndian(bytes, value);
  out.append(reinterpret_cast<const char*>(bytes), sizeof bytes);
}

void appendBinaryVertices(std::string& out, const geometry::PointCloud& cloud, bool double_coordinates) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (double_coordinates) appendBinary(out, cloud.points[i][k]);
      else appendBinary(out, narrowToFloat(cloud.points[i][k]));
    }
    if (cloud.hasIntensity()) appendBinary(out, cloud.intensity[i]);
    if (cloud.hasTime()) appendBinary(out, cloud.time[i]);
  }
}

void appendAsciiVertices(std::string& out, const geometry::PointCloud& cloud, bool double_coordinates) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k > 0) out += ' ';
      const double v = cloud.points[i][k];
      appendNumber(out, double_coordinates ? v : static_cast<double>(narrowToFloat(v)), !double_coordinates);
    }
    if (cloud.hasIntensity()) {
      out += ' ';
      appendNumber(out, cloud.intensity[i], true);
    }
    if (cloud.hasTime()) {
      out += ' ';
      appendNumber(out, cloud.time[i], false);
    }
    out += '\n';
  }
}

}  // namespace

void writePlyFile(const std::filesystem::path& file, const geometry::PointCloud& cloud, bool binary,
                  bool double_coordinates) {
  if (!cloud.isConsistent()) fail(file, "cannot write: the cloud's fields differ in length");
  std::string out = header(cloud, binary, double_coordinates);
  if (binary) appendBinaryVertices(out, cloud, double_coordinates);
  else appendAsciiVertices(out, cloud, double_coordinates);
  writeFileAtomically(file, out);
}

}  // namespace mapstation::io::detail
