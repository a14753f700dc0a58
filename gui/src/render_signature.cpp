#include "render_signature.hpp"

#include <cstring>
#include <type_traits>

namespace mapstation::gui {
namespace {

struct Signature {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void word(std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0x100000001b3ull;
  }
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t v;
      std::memcpy(&v, p + i, 8);
      word(v);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, n - i);
    word(tail ^ (static_cast<std::uint64_t>(n) << 56));
  }
  template <typename T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof(T));
  }
  template <typename... T>
  void values(const T&... v) {
    (value(v), ...);
  }
};

}  // namespace

std::uint64_t signatureOf(const Scene& scene, const Eigen::Matrix4f& vp, int width, int height, bool ids) {
  Signature s;
  s.values(width, height);
  s.bytes(vp.data(), 16 * sizeof(float));
  s.values(ids, scene.coloring);
  s.bytes(scene.height_range.data(), 2 * sizeof(float));
  s.bytes(scene.intensity_range.data(), 2 * sizeof(float));
  s.bytes(scene.value_range.data(), 2 * sizeof(float));
  s.values(scene.background, scene.clip_above, scene.points.size());
  for (const auto& l : scene.points) {
    s.values(l.key, l.revision, reinterpret_cast<std::uintptr_t>(l.points.get()), l.points ? l.points->size() : std::size_t{0});
    s.bytes(l.model.data(), 16 * sizeof(float));
    s.values(l.color, l.override_color, l.value, l.point_size, l.pick_id, l.on_top);
  }
  s.value(scene.lines.size());
  for (const auto& l : scene.lines) {
    s.values(l.key, l.revision, l.primitive, l.width, l.on_top, l.vertices.size());
    for (const auto& v : l.vertices) {
      s.bytes(v.position.data(), 3 * sizeof(float));
      s.values(v.color, v.pick_id);
    }
  }
  s.value(scene.grid.has_value());
  if (scene.grid) {
    const GridLayer& g = *scene.grid;
    s.values(g.revision, g.width, g.height, g.cells.size(), reinterpret_cast<std::uintptr_t>(g.cells.data()));
    s.values(g.resolution, g.origin_x, g.origin_y, g.origin_yaw, g.z, g.pick_id);
  }
  return s.h;
}

}  // namespace mapstation::gui
