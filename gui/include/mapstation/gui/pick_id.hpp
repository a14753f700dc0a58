#pragma once
// What the integer id buffer holds under a pixel: the kind of object in the top 8 bits, its
// session id (scan id, edge index, loop id) in the low 24. 0 is the background.
#include <cstdint>

namespace mapstation::gui {

enum class PickKind : std::uint8_t { None = 0, Scan = 1, Vertex = 2, Edge = 3, Loop = 4, Grid = 5, Plan = 6 };

struct Pick {
  PickKind kind = PickKind::None;
  std::int64_t id = 0;
  bool operator==(const Pick& o) const { return kind == o.kind && id == o.id; }
};

constexpr std::int32_t kMaxPickValue = (1 << 24) - 1;

inline std::int32_t encodePick(PickKind kind, std::int64_t id) {
  const auto value = static_cast<std::int32_t>(id < 0 ? 0 : (id > kMaxPickValue ? kMaxPickValue : id));
  return (static_cast<std::int32_t>(kind) << 24) | value;
}

inline Pick decodePick(std::int32_t code) {
  if (code <= 0) return {};
  return {static_cast<PickKind>((code >> 24) & 0xff), code & kMaxPickValue};
}

}  // namespace mapstation::gui
