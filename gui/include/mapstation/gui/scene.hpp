#pragma once
// What the renderer draws, as plain data (no GL, no session): point layers in their own frames,
// coloured line/marker layers, an optional occupancy grid quad. Each layer carries a key and a
// revision; the renderer keeps one GPU buffer per key and uploads again only when the revision
// changes (scan points upload once, a pose change only moves the model matrix).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace mapstation::gui {

enum class PointColoring { Height, Intensity, Scan, Correction };
const char* pointColoringName(PointColoring coloring);  // "height", "intensity", "scan", "correction"

using Rgba = std::array<std::uint8_t, 4>;
inline Eigen::Vector4f toFloatColor(const Rgba& c) {
  return Eigen::Vector4f(c[0], c[1], c[2], c[3]) / 255.0f;
}

// x, y, z in the layer frame and intensity, in random order: drawing a prefix of n points is a
// uniform sample, which is how the per-frame point budget thins a map without re-uploading.
using DisplayPoints = std::vector<Eigen::Vector4f>;

struct PointLayer {
  std::uint64_t key = 0;       // stable (e.g. the scan id)
  std::uint64_t revision = 0;  // of the point data; the model matrix may change freely
  std::shared_ptr<const DisplayPoints> points;
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();  // T_world_layer
  Rgba color = {200, 200, 200, 255};  // PointColoring::Scan, and whenever override_color is set
  bool override_color = false;         // e.g. the two scans of the selected loop
  float value = 0.0f;                  // PointColoring::Correction: metres
  float point_size = 2.0f;
  std::int32_t pick_id = 0;
  // Pick display (#18): drawn whole whatever the point budget (the budget thins the other
  // layers only) and over them (no depth test): the picked and the selected scans.
  bool on_top = false;
};

struct LineVertex {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // world
  Rgba color = {255, 255, 255, 255};
  std::int32_t pick_id = 0;
};

enum class Primitive { Lines, LineStrip, Points };

struct LineLayer {
  std::uint64_t key = 0;
  std::uint64_t revision = 0;
  Primitive primitive = Primitive::Lines;
  std::vector<LineVertex> vertices;
  float width = 2.0f;  // line width or marker size in pixels
  bool on_top = false; // drawn without depth test (selection highlights)
};

struct GridLayer {
  std::uint64_t revision = 0;
  int width = 0, height = 0;       // cells
  std::vector<Rgba> cells;         // row-major, row 0 at the bottom (map_server convention)
  double resolution = 0.05;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  double z = 0.0;                  // height of the quad
  std::int32_t pick_id = 0;
};

struct Scene {
  std::vector<PointLayer> points;
  std::vector<LineLayer> lines;
  std::optional<GridLayer> grid;
  PointColoring coloring = PointColoring::Height;
  Eigen::Vector2f height_range{-0.5f, 3.0f};
  Eigen::Vector2f intensity_range{0.0f, 100.0f};
  Eigen::Vector2f value_range{0.0f, 0.5f};
  Rgba background = {24, 26, 30, 255};
  // Points above this world height are cut away, so a ceiling does not hide the floor plan.
  float clip_above = 1e30f;
  // At most this many points per frame over all layers (0: all), each layer keeping its share.
  std::size_t point_budget = 0;

  std::size_t totalPoints() const;
  // Bounds of everything placed in the world (points through their model matrix, sampled).
  Eigen::AlignedBox3f bounds() const;
};

}  // namespace mapstation::gui
