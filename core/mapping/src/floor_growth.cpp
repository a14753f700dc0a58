#include "floor_growth.hpp"

#include <cmath>
#include <deque>
#include <limits>

namespace mapstation::mapping::detail {
namespace {

constexpr int kNeighbours[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

// The seed level of a cell: the highest supported level in the sensor-height window below the
// sensor. Directly under a robot nothing stands between the sensor and the floor, so the
// highest surface below is the floor (the lowest could be a basement seen through a gap).
const FloorLevel* seedLevel(const FloorLevels& fl, std::size_t cell, double sensor_z, const FloorGrowthOptions& o) {
  const FloorLevel* best = nullptr;
  for (std::size_t i = fl.offsets[cell]; i < fl.offsets[cell + 1]; ++i) {
    const FloorLevel& level = fl.levels[i];
    const double below = sensor_z - level.z;
    if (level.count < o.min_points || below < o.min_sensor_height || below > o.max_sensor_height) continue;
    if (!best || level.z > best->z) best = &level;
  }
  return best;
}

}  // namespace

FloorField growFloor(const FloorLevels& fl, const std::vector<FloorSeed>& seeds, const FloorGrowthOptions& o) {
  const int w = fl.width, h = fl.height;
  FloorField field;
  field.height.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::quiet_NaN());
  std::deque<std::size_t> queue;

  for (const FloorSeed& seed : seeds) {
    // Rings of growing radius around the seed cell: the sensor's own cell may hold no floor
    // points (a forward-looking sensor never sees right below itself).
    bool found = false;
    for (int r = 0; r <= o.seed_search_cells && !found; ++r) {
      for (int dy = -r; dy <= r && !found; ++dy) {
        for (int dx = -r; dx <= r && !found; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
          const int x = seed.x + dx, y = seed.y + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          const std::size_t cell = static_cast<std::size_t>(y) * w + x;
          const FloorLevel* level = seedLevel(fl, cell, seed.sensor_z, o);
          if (!level) continue;
          found = true;
          if (std::isnan(field.height[cell])) {
            field.height[cell] = level->z;
            queue.push_back(cell);
            ++field.seeds;
          }
        }
      }
    }
  }

  // Breadth-first over 4-neighbours without a height yet; `take(n, floor)` says whether n
  // takes a height (and sets it) from a cell whose floor is `floor`.
  const auto spread = [&](auto&& take, std::size_t& counter) {
    while (!queue.empty()) {
      const std::size_t cell = queue.front();
      queue.pop_front();
      ++counter;
      const int x = static_cast<int>(cell % w), y = static_cast<int>(cell / w);
      for (const auto& d : kNeighbours) {
        const int nx = x + d[0], ny = y + d[1];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const std::size_t n = static_cast<std::size_t>(ny) * w + nx;
        if (std::isnan(field.height[n]) && take(n, field.height[cell])) queue.push_back(n);
      }
    }
  };
  spread(
      [&](std::size_t n, float floor) {
        const FloorLevel* best = nullptr;
        double best_step = o.max_step;
        for (std::size_t i = fl.offsets[n]; i < fl.offsets[n + 1]; ++i) {
          const FloorLevel& level = fl.levels[i];
          const double step = std::abs(level.z - floor);
          if (level.count >= o.min_points && step <= best_step) {
            best = &level;
            best_step = step;
          }
        }
        if (best) field.height[n] = best->z;
        return best != nullptr;
      },
      field.grown);

  // Inherit: every grown cell spreads its height to unassigned neighbours, nearest first.
  for (std::size_t c = 0; c < field.height.size(); ++c) {
    if (!std::isnan(field.height[c])) queue.push_back(c);
  }
  std::size_t visited = 0;
  spread(
      [&](std::size_t n, float floor) {
        field.height[n] = floor;
        ++field.inherited;
        return true;
      },
      visited);
  return field;
}

}  // namespace mapstation::mapping::detail
