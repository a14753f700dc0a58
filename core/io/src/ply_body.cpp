// PLY data decoding and readPlyFile, the PLY entry of decodeCloudFile. Our own code rather than
// PCL's reader: that reader trusts its header and aborted or overran its buffers on fuzzed files
// (obj_info lines, see tests/data/fuzz/ply/), in code no sanitizer sees. Here the header is ours
// (ply_header.cpp) and every read is bounds-checked.
// Layout: the elements in header order, each `count` items; an item is its properties in order;
// ASCII has one line per item, binary the values back to back in the file's byte order, a list as
// its count followed by that many values.
#include <algorithm>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "cloud_decoding.hpp"
#include "little_endian.hpp"
#include "mapstation/io/error.hpp"
#include "ply_header.hpp"

namespace mapstation::io::detail {
namespace {

using Loader = double (*)(const unsigned char*);

template <typename T, bool kBigEndian>
double loadAs(const unsigned char* p) {
  return static_cast<double>(kBigEndian ? loadBigEndian<T>(p) : loadLittleEndian<T>(p));
}

template <bool kBigEndian>
Loader loaderFor(const PlyType& t) {
  if (t.is_float) return t.size == 4 ? &loadAs<float, kBigEndian> : &loadAs<double, kBigEndian>;
  switch (t.size) {
    case 1: return t.is_signed ? &loadAs<std::int8_t, kBigEndian> : &loadAs<std::uint8_t, kBigEndian>;
    case 2: return t.is_signed ? &loadAs<std::int16_t, kBigEndian> : &loadAs<std::uint16_t, kBigEndian>;
    default: return t.is_signed ? &loadAs<std::int32_t, kBigEndian> : &loadAs<std::uint32_t, kBigEndian>;
  }
}

Loader loaderFor(const PlyType& t, PlyEncoding encoding) {
  return encoding == PlyEncoding::BinaryBigEndian ? loaderFor<true>(t) : loaderFor<false>(t);
}

// Which vertex properties become x, y, z, intensity and time (by index into the properties).
struct VertexColumns {
  std::size_t x = 0, y = 0, z = 0;
  std::optional<std::size_t> intensity, time;
};

template <typename Names>
std::optional<std::size_t> findScalar(const PlyElement& vertex, const Names& names) {
  for (const char* name : names) {  // in order of preference
    for (std::size_t j = 0; j < vertex.properties.size(); ++j) {
      if (vertex.properties[j].name == name && !vertex.properties[j].is_list) return j;
    }
  }
  return std::nullopt;
}

VertexColumns selectColumns(const PlyElement& vertex) {
  using One = std::initializer_list<const char*>;
  // readPlyHeader made sure that x, y and z exist as scalars.
  return {*findScalar(vertex, One{"x"}), *findScalar(vertex, One{"y"}), *findScalar(vertex, One{"z"}),
          findScalar(vertex, kIntensityFieldNames), findScalar(vertex, kTimeFieldNames)};
}

// Stores vertex `i` from its property values (`value(j)` is property j's).
template <typename Value>
void storeVertex(geometry::PointCloud& cloud, const VertexColumns& c, std::size_t i, Value value) {
  cloud.points[i] = Eigen::Vector3d(value(c.x), value(c.y), value(c.z));
  if (c.intensity) cloud.intensity[i] = narrowToFloat(value(*c.intensity));
  if (c.time) cloud.time[i] = value(*c.time);
}

// ---- ascii ---------------------------------------------------------------------------------

geometry::PointCloud decodeAscii(const std::filesystem::path& file, const PlyHeader& header) {
  const auto vertex_index = static_cast<std::size_t>(header.vertex() - header.elements.data());
  const VertexColumns columns = selectColumns(*header.vertex());
  // Points are appended as their lines are read: the count in the header allocates nothing.
  geometry::PointCloud cloud = cloudWithFields(0, columns.intensity.has_value(), columns.time.has_value());
  walkPlyAsciiData(file, header, [&](const PlyAsciiItem& item) {
    if (item.element != vertex_index) return;
    const std::vector<double>& values = *item.values;
    cloud.points.emplace_back();
    if (columns.intensity) cloud.intensity.emplace_back();
    if (columns.time) cloud.time.emplace_back();
    storeVertex(cloud, columns, cloud.points.size() - 1, [&](std::size_t j) { return values[j]; });
  });
  return cloud;
}

// ---- binary --------------------------------------------------------------------------------

// Sequential reads from the data part of the file through a buffer, failing with the byte offset
// where the data runs out.
class ByteReader {
 public:
  ByteReader(const std::filesystem::path& file, std::uint64_t offset, std::uint64_t file_size)
      : file_(file), in_(file, std::ios::binary), offset_(offset), file_size_(file_size) {
    if (!in_) fail(file, "cannot open for reading");
    in_.seekg(static_cast<std::streamoff>(offset));
  }

  // The next `n` bytes (n ≤ kBufferBytes), valid until the next call.
  const unsigned char* take(std::size_t n, const char* what) {
    if (end_ - begin_ < n) refill(n, what);
    const unsigned char* p = buffer_.data() + begin_;
    begin_ += n;
    offset_ += n;
    return p;
  }

  void skip(std::uint64_t n, const char* what) {
    const std::uint64_t buffered = end_ - begin_;
    if (n <= buffered) {
      begin_ += static_cast<std::size_t>(n);
      offset_ += n;
      return;
    }
    if (n > file_size_ - offset_) truncated(what);
    offset_ += n;
    begin_ = end_ = 0;
    in_.seekg(static_cast<std::streamoff>(offset_));
  }

  std::uint64_t offset() const { return offset_; }
  const std::filesystem::path& path() const { return file_; }
  static constexpr std::size_t kBufferBytes = 1 << 20;

 private:
  void refill(std::size_t n, const char* what) {
    const std::size_t kept = end_ - begin_;
    if (n > file_size_ - offset_) truncated(what);
    buffer_.resize(kBufferBytes);
    std::memmove(buffer_.data(), buffer_.data() + begin_, kept);
    const std::size_t wanted = static_cast<std::size_t>(
        std::min<std::uint64_t>(kBufferBytes - kept, file_size_ - offset_ - kept));
    in_.read(reinterpret_cast<char*>(buffer_.data() + kept), static_cast<std::streamsize>(wanted));
    begin_ = 0;
    end_ = kept + static_cast<std::size_t>(in_.gcount());
    if (end_ < n) truncated(what);
  }

  [[noreturn]] void truncated(const char* what) const {
    failAtByte(file_, offset_, std::string("binary data ends inside ") + what + " (file truncated?)");
  }

  std::filesystem::path file_;
  std::ifstream in_;
  std::vector<unsigned char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  // unread bytes of buffer_
  std::uint64_t offset_;             // file offset of buffer_[begin_]
  std::uint64_t file_size_;
};

// A property as the binary decoder walks it.
struct BinaryProperty {
  std::size_t size;  // scalar bytes, or a list's count bytes
  Loader load;       // scalar value, or a list's count
  std::uint64_t list_value_size = 0;
  bool is_list = false;
};

std::vector<BinaryProperty> binaryLayout(const PlyElement& element, PlyEncoding encoding) {
  std::vector<BinaryProperty> layout;
  for (const PlyProperty& p : element.properties) {
    if (p.is_list) {
      layout.push_back({static_cast<std::size_t>(p.list_count_type.size), loaderFor(p.list_count_type, encoding),
                        static_cast<std::uint64_t>(p.type.size), true});
    } else {
      layout.push_back({static_cast<std::size_t>(p.type.size), loaderFor(p.type, encoding), 0, false});
    }
  }
  return layout;
}

// Reads one item; `value[j]` gets scalar property j's value when `value` is set.
void readItem(ByteReader& in, const PlyElement& element, const std::vector<BinaryProperty>& layout,
              double* value) {
  for (std::size_t j = 0; j < layout.size(); ++j) {
    const BinaryProperty& p = layout[j];
    const double v = p.load(in.take(p.size, "an item"));
    if (p.is_list) {
      if (v < 0) {
        failAtByte(in.path(), in.offset() - p.size,
                   "list '" + element.properties[j].name + "' has a negative length " +
                       std::to_string(static_cast<long long>(v)));
      }
      in.skip(static_cast<std::uint64_t>(v) * p.list_value_size, "a list");
    } else if (value) {
      value[j] = v;
    }
  }
}

geometry::PointCloud decodeBinary(const std::filesystem::path& file, const PlyHeader& header) {
  checkPlyBinaryFits(file, header);  // bounds every element's count by the file's size
  const PlyElement* vertex = header.vertex();
  const VertexColumns columns = selectColumns(*vertex);
  geometry::PointCloud cloud = cloudWithFields(static_cast<std::size_t>(vertex->count), columns.intensity.has_value(),
                                               columns.time.has_value());
  ByteReader in(file, header.data_offset, fileSizeOrFail(file));
  std::vector<double> values(vertex->properties.size());
  for (const PlyElement& element : header.elements) {
    const std::vector<BinaryProperty> layout = binaryLayout(element, header.encoding);
    const bool fixed_size = std::none_of(layout.begin(), layout.end(), [](const auto& p) { return p.is_list; });
    if (&element != vertex && fixed_size) {  // skipped whole: count × size fits (checkPlyBinaryFits)
      in.skip(element.count * element.minBinarySize(), "an element's items");
      continue;
    }
    for (std::uint64_t item = 0; item < element.count; ++item) {
      if (&element != vertex) {
        readItem(in, element, layout, nullptr);
        continue;
      }
      readItem(in, element, layout, values.data());
      storeVertex(cloud, columns, static_cast<std::size_t>(item), [&](std::size_t j) { return values[j]; });
    }
  }
  return cloud;
}

}  // namespace

DecodedCloud readPlyFile(const std::filesystem::path& file) {
  const PlyHeader header = readPlyHeader(file);
  geometry::PointCloud cloud =
      header.encoding == PlyEncoding::Ascii ? decodeAscii(file, header) : decodeBinary(file, header);
  return {std::move(cloud), header.encodingName(), header.vertexPropertyNames()};
}

}  // namespace mapstation::io::detail
