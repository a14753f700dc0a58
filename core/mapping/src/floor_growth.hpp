#pragma once
// The floor as a height field on coarse cells, grown from the cells under the scan origins.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace mapstation::mapping::detail {

// Height levels seen in one floor cell: mean height and support (points), sorted by height.
struct FloorLevel {
  float z = 0.0f;
  std::uint32_t count = 0;
};

// Levels of every floor cell in CSR form: cell c owns levels[offsets[c], offsets[c + 1]).
struct FloorLevels {
  int width = 0, height = 0;
  std::vector<std::size_t> offsets;  // width * height + 1
  std::vector<FloorLevel> levels;
};

struct FloorSeed {
  int x = 0, y = 0;  // floor cell of the scan origin
  double sensor_z = 0.0;
};

struct FloorGrowthOptions {
  double max_step = 0.1;          // height difference allowed between 4-neighbours
  double min_sensor_height = 0.2;  // the floor under a seed is at least this far below the sensor
  double max_sensor_height = 3.0;  // ... and at most this far
  int seed_search_cells = 5;       // look this far around a seed cell without floor points
  std::uint32_t min_points = 2;    // a level needs this support to be a candidate
};

struct FloorField {
  std::vector<float> height;  // NaN where no floor was grown or inherited
  std::size_t grown = 0, inherited = 0, seeds = 0;
};

// Breadth-first growth from all seeds at once: a neighbour takes its candidate level nearest to
// the current cell's floor when within max_step, so the growth follows ramps but never climbs
// the face of an obstacle (the level at the face's foot is always nearer). Cells not reached
// then inherit the height of the nearest grown cell (a second breadth-first pass).
FloorField growFloor(const FloorLevels& levels, const std::vector<FloorSeed>& seeds,
                     const FloorGrowthOptions& options);

}  // namespace mapstation::mapping::detail
