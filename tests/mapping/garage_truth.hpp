#pragma once
// Ground truth for flattening the simulated garage: the world file says where the floor is and
// what stands on it, so every grid cell can be scored.
#include <filesystem>
#include <string>

#include "mapstation/geometry/occupancy_grid.hpp"
#include "mapstation/simulation/world.hpp"

namespace mapstation::test {

// The garage's floor height at (x, y): 0, the ramp's plane, or the loading landing's top
// (found by their labels "ramp" and "loading landing" in the world file).
class GarageFloor {
 public:
  explicit GarageFloor(const simulation::World& world);
  double heightAt(double x, double y) const;

 private:
  simulation::Quad ramp_;
  Eigen::AlignedBox3d landing_;
};

struct GarageScore {
  double true_free_area = 0.0;     // m2 of the world's floor with nothing in the height band (cell centres)
  double floor_area = 0.0;         // m2 inside the outer walls
  double free_area = 0.0;          // m2 free in the flattened grid (inside the walls)
  double free_correct = 0.0;       // m2 free in both
  double false_free = 0.0;         // m2 free in the grid but truly blocked (the dangerous error)
  double false_occupied = 0.0;     // m2 occupied in the grid but truly free
  double occupied_correct = 0.0;   // m2 occupied in both
  double truly_occupied = 0.0;     // m2 truly blocked inside the walls
  std::string text() const;
};

// Scores every cell of `grid` inside the walls by its centre against the world: truly blocked
// when a vertical segment from floor + min_height to floor + max_height meets a primitive.
// `region` (x, y) limits the scoring to part of the garage (e.g. the ramp); default all of it.
GarageScore scoreGarage(const geometry::OccupancyGrid& grid, const simulation::World& world, double min_height = 0.1,
                        double max_height = 1.8,
                        const Eigen::AlignedBox2d& region = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(40, 30)));

// The world of the garage scenario in the source tree's assets.
simulation::World loadGarageWorld();

// A simulated garage session of `duration` seconds (seed 1) whose scans carry their ground-
// truth poses as initial poses, cached under the system temp folder so repeated test runs
// reuse it. Returns the session folder.
std::filesystem::path garageSessionWithTruePoses(double duration);

}  // namespace mapstation::test
