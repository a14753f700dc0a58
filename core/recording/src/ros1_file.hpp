#pragma once
// Reading a ROS 1 bag file record by record (never the whole file: a bag can be 100 GB).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "ros1_records.hpp"

namespace mapstation::recording::detail::ros1 {

// A record of the file itself (not inside a chunk): its header read, its data left on disk.
struct FileRecord {
  std::uint64_t offset = 0;
  std::uint8_t op = 0;
  Fields fields;
  std::uint64_t data_offset = 0;
  std::uint32_t data_size = 0;
  std::uint64_t end() const { return data_offset + data_size; }
};

class BagFile {
 public:
  // Fails with io::IoError when the file is missing or unreadable.
  explicit BagFile(const std::filesystem::path& file);
  std::uint64_t size() const { return size_; }

  // `bytes` bytes at `offset` into `out`; throws RecordTruncated past the end of the file.
  void read(std::uint64_t offset, std::size_t bytes, std::vector<std::uint8_t>& out);
  // The record at `offset`; throws RecordTruncated when the file ends inside it, RecordError when
  // its header is malformed or a length is absurd.
  FileRecord record(std::uint64_t offset);

 private:
  std::filesystem::path path_;
  std::uint64_t size_;
  std::ifstream in_;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace mapstation::recording::detail::ros1
