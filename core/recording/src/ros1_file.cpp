// Record-by-record access to a ROS 1 bag file.
#include "ros1_file.hpp"

#include "mapstation/io/error.hpp"
#include "ros1_chunk.hpp"

namespace mapstation::recording::detail::ros1 {
namespace {

constexpr std::uint32_t kMaxHeaderBytes = 16u << 20;  // record headers are a few hundred bytes

}  // namespace

BagFile::BagFile(const std::filesystem::path& file)
    : path_(file), size_(io::fileSizeOrFail(file)), in_(file, std::ios::binary) {
  if (!in_) io::fail(file, "cannot open for reading");
}

void BagFile::read(std::uint64_t offset, std::size_t bytes, std::vector<std::uint8_t>& out) {
  if (offset > size_ || bytes > size_ - offset) {
    throw RecordTruncated("needs " + std::to_string(bytes) + " bytes at byte " + std::to_string(offset) +
                          " but the file ends at byte " + std::to_string(size_));
  }
  out.resize(bytes);
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(bytes));
  if (static_cast<std::size_t>(in_.gcount()) != bytes) io::failAtByte(path_, offset, "read failed");
}

FileRecord BagFile::record(std::uint64_t offset) {
  FileRecord r;
  r.offset = offset;
  read(offset, 4, scratch_);
  const std::uint32_t header_size = loadU32(scratch_.data());
  if (header_size > kMaxHeaderBytes) {
    throw RecordError("the record header length is " + std::to_string(header_size) + " bytes (a corrupt length)");
  }
  read(offset + 4, std::size_t(header_size) + 4, scratch_);
  r.fields = Fields(scratch_.data(), header_size);
  r.op = r.fields.u8("op");
  r.data_size = loadU32(scratch_.data() + header_size);
  r.data_offset = offset + 8 + header_size;
  if (r.data_size > kMaxChunkBytes) {
    throw RecordError(std::string("the ") + opName(r.op) + " record's data length is " + std::to_string(r.data_size) +
                      " bytes (a corrupt length; at most " + std::to_string(kMaxChunkBytes >> 20) + " MiB is read)");
  }
  if (r.end() > size_) {
    throw RecordTruncated(std::string("the ") + opName(r.op) + " record's " + std::to_string(r.data_size) +
                          " bytes of data run past the end of the file at byte " + std::to_string(size_));
  }
  return r;
}

}  // namespace mapstation::recording::detail::ros1
