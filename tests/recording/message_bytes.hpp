#pragma once
// Hand-made serialized messages for the decoder tests: ROS 1 (packed little-endian) or CDR
// (encapsulation header, alignment counted from after it, either byte order).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace mapstation::test {

class MessageBytes {
 public:
  enum class Mode { Ros1, CdrLittle, CdrBig };
  explicit MessageBytes(Mode mode) : mode_(mode) {
    if (mode != Mode::Ros1) bytes_ = {0, static_cast<std::uint8_t>(mode == Mode::CdrLittle ? 1 : 0), 0, 0};
  }
  template <typename T>
  MessageBytes& put(T value) {
    align(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (mode_ == Mode::CdrBig) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
    return *this;
  }
  MessageBytes& u8(std::uint8_t v) { return put(v); }
  MessageBytes& u32(std::uint32_t v) { return put(v); }
  MessageBytes& i32(std::int32_t v) { return put(v); }
  MessageBytes& f32(float v) { return put(v); }
  MessageBytes& f64(double v) { return put(v); }
  MessageBytes& str(const std::string& s) {
    const bool cdr = mode_ != Mode::Ros1;
    u32(static_cast<std::uint32_t>(s.size() + (cdr ? 1 : 0)));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    if (cdr) bytes_.push_back(0);
    return *this;
  }
  MessageBytes& raw(const std::vector<std::uint8_t>& b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }
  // std_msgs/Header: ROS 1 seq + time(uint32, uint32); ROS 2 Time(int32, uint32).
  MessageBytes& header(std::uint32_t sec, std::uint32_t nsec, const std::string& frame) {
    if (mode_ == Mode::Ros1) u32(7);
    u32(sec).u32(nsec);
    return str(frame);
  }
  bool big() const { return mode_ == Mode::CdrBig; }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void align(std::size_t n) {
    if (mode_ == Mode::Ros1) return;
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  Mode mode_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace mapstation::test
