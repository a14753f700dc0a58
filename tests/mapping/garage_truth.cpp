#include "garage_truth.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/session/session.hpp"
#include "mapstation/simulation/ray_caster.hpp"
#include "mapstation/simulation/scenario.hpp"
#include "mapstation/simulation/session_simulator.hpp"

namespace mapstation::test {

GarageFloor::GarageFloor(const simulation::World& world) {
  bool have_ramp = false, have_landing = false;
  for (const auto& p : world.primitives) {
    if (p.label == "ramp" && std::holds_alternative<simulation::Quad>(p.shape)) {
      ramp_ = std::get<simulation::Quad>(p.shape);
      have_ramp = true;
    }
    if (p.label == "loading landing" && std::holds_alternative<simulation::Box>(p.shape)) {
      const auto& b = std::get<simulation::Box>(p.shape);
      landing_ = Eigen::AlignedBox3d(b.center - b.half_size, b.center + b.half_size);
      have_landing = true;
    }
  }
  if (!have_ramp || !have_landing) throw std::runtime_error("the garage world has no 'ramp' or 'loading landing'");
}

double GarageFloor::heightAt(double x, double y) const {
  if (x >= landing_.min().x() && x <= landing_.max().x() && y >= landing_.min().y() && y <= landing_.max().y()) {
    return landing_.max().z();
  }
  // Solve origin + a u + b v = (x, y, .) in the plane's x-y projection.
  const Eigen::Vector3d& o = ramp_.origin;
  Eigen::Matrix2d m;
  m << ramp_.edge_u.x(), ramp_.edge_v.x(), ramp_.edge_u.y(), ramp_.edge_v.y();
  const Eigen::Vector2d ab = m.inverse() * Eigen::Vector2d(x - o.x(), y - o.y());
  if (ab.x() >= 0 && ab.x() <= 1 && ab.y() >= 0 && ab.y() <= 1) {
    return o.z() + ab.x() * ramp_.edge_u.z() + ab.y() * ramp_.edge_v.z();
  }
  return 0.0;
}

std::string GarageScore::text() const {
  char s[400];
  std::snprintf(s, sizeof s,
                "true free %.1f m2 (floor %.1f m2); grid free %.1f m2 = %.1f%% of true free (correct %.1f, "
                "false free %.2f m2); occupied correct %.1f of %.1f m2, false occupied %.2f m2",
                true_free_area, floor_area, free_area, 100.0 * free_area / true_free_area, free_correct, false_free,
                occupied_correct, truly_occupied, false_occupied);
  return s;
}

GarageScore scoreGarage(const geometry::OccupancyGrid& grid, const simulation::World& world, double min_height,
                        double max_height, const Eigen::AlignedBox2d& region) {
  const GarageFloor floor(world);
  const simulation::RayCaster caster(world);
  const auto blocked = [&](double x, double y) {
    const double f = floor.heightAt(x, y);
    simulation::Ray up;
    up.origin = Eigen::Vector3d(x, y, f + min_height);
    up.direction = Eigen::Vector3d::UnitZ();
    // Starting inside a solid hits its exit face, so a cell inside a pillar counts as blocked.
    return caster.cast(up, max_height - min_height).has_value();
  };
  GarageScore score;
  const double cell_area = grid.resolution * grid.resolution;
  // The truth on its own lattice of the same resolution over the inside of the walls.
  const double r = grid.resolution;
  const auto inRegion = [&](double x, double y) {
    return x > 0.0 && y > 0.0 && x < 40.0 && y < 30.0 && region.contains(Eigen::Vector2d(x, y));
  };
  for (double y = r / 2; y < 30.0; y += r) {
    for (double x = r / 2; x < 40.0; x += r) {
      if (!inRegion(x, y)) continue;
      score.floor_area += r * r;
      if (!blocked(x, y)) score.true_free_area += r * r;
    }
  }
  for (int gy = 0; gy < grid.height; ++gy) {
    for (int gx = 0; gx < grid.width; ++gx) {
      const double x = grid.origin_x + (gx + 0.5) * grid.resolution, y = grid.origin_y + (gy + 0.5) * grid.resolution;
      if (!inRegion(x, y)) continue;
      const bool truly_blocked = blocked(x, y);
      const geometry::Occupancy v = grid.at(gx, gy);
      if (truly_blocked) score.truly_occupied += cell_area;
      if (v == geometry::Occupancy::Free) {
        score.free_area += cell_area;
        (truly_blocked ? score.false_free : score.free_correct) += cell_area;
      } else if (v == geometry::Occupancy::Occupied) {
        (truly_blocked ? score.occupied_correct : score.false_occupied) += cell_area;
      }
    }
  }
  return score;
}

simulation::World loadGarageWorld() { return simulation::loadWorld(simulation::findAssetsDir() / "worlds" / "garage.json"); }

std::filesystem::path garageSessionWithTruePoses(double duration) {
  char name[64];
  std::snprintf(name, sizeof name, "mapstation_mapping_garage_%gs", duration);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  const std::filesystem::path done = dir / "true_poses.done";
  if (std::filesystem::exists(done)) return dir;
  simulation::SimulationOptions options;
  options.output_dir = dir;
  options.duration = duration;
  options.write_imu = false;
  options.overwrite = true;
  simulation::simulateSession(options);
  session::Session s = session::loadSession(dir);
  const geometry::Trajectory truth = io::readTrajectory(dir / "ground_truth" / "scan_poses.tum");
  if (truth.size() != s.scans.size()) throw std::runtime_error("ground truth and scans differ in count");
  for (std::size_t i = 0; i < truth.size(); ++i) s.scans[i].initial = truth[i].pose;
  session::saveSession(s, dir);
  std::FILE* f = std::fopen(done.c_str(), "w");
  if (f) std::fclose(f);
  return dir;
}

}  // namespace mapstation::test
