#include "sweep_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mapstation/planning/polygonization.hpp"

namespace mapstation::planning {
namespace {

using Vec = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::vector<Eigen::Vector2i>> pixelsPerCell(const Decomposition& d, int width) {
  std::vector<std::vector<Eigen::Vector2i>> out(d.cell_count);
  const int height = width > 0 ? static_cast<int>(d.label.size() / width) : 0;
  for (int y = 0; y < height; ++y) {
    const int* row = d.label.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x)
      if (row[x] >= 0) out[row[x]].emplace_back(x, y);
  }
  return out;
}

double angleDistance(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}


// Grid cells a run-to-run link of a sweep across the cell's own direction may expand.
constexpr std::size_t kMaxLinkExpansions = 4000;

// Directions closer than this to one already tried add nothing (3 degrees).
constexpr double kSameDirection = 3.0 * M_PI / 180.0;

// The dominant edge directions of one cell's own outline (the strongest and its perpendicular),
// from the cell's pixels cropped to their bounding box.
std::vector<double> cellEdgeDirections(const std::vector<Eigen::Vector2i>& pixels) {
  if (pixels.size() < 4) return {};
  int x0 = pixels[0].x(), x1 = x0, y0 = pixels[0].y(), y1 = y0;
  for (const auto& p : pixels) x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  Mask m(x1 - x0 + 3, y1 - y0 + 3);  // a free border so the outline is closed
  for (const auto& p : pixels) m.at(p.x() - x0 + 1, p.y() - y0 + 1) = 1;
  return dominantDirections(polygonize(m, 1.5, false), 2);  // the outline only, not rasterized again
}

}  // namespace

NodeSet buildSweeps(const Decomposition& d, const ConfigurationSpace& cs, GridPaths& paths,
                    const std::vector<double>& directions, PlannerVariant variant, double spacing,
                    const KinematicLimits& limits, bool rounded_turns, double keep_slack, bool cell_directions,
                    RampedUTurns& turns) {
  NodeSet out;
  const int w = cs.reachable.width;
  const auto pixels = pixelsPerCell(d, w);
  for (int c = 0; c < d.cell_count; ++c) {
    if (pixels[c].empty()) continue;
    const auto inside = [&](int x, int y) {
      return cs.reachable.on(x, y) && d.label[static_cast<std::size_t>(y) * w + x] == c;
    };
    std::vector<double> angles;
    if (variant == PlannerVariant::GlobalGreedy) {
      angles = {d.angle};
    } else {
      angles = directions;
      if (std::none_of(angles.begin(), angles.end(), [&](double a) { return angleDistance(a, d.angle) < 1e-6; })) {
        angles.insert(angles.begin(), d.angle);
      }
      // The cell's own strongest edge direction (and its perpendicular), when the map's
      // dominant directions miss it: a room a few degrees off the map's axes, a slanted corridor.
      if (cell_directions) {
        for (double a : cellEdgeDirections(pixels[c])) {
          if (std::none_of(angles.begin(), angles.end(), [&](double b) { return angleDistance(a, b) < kSameDirection; }))
            angles.push_back(a);
        }
      }
    }
    std::vector<Sweep> candidates;
    double best_time = kInf, best_angle = d.angle;
    for (double angle : angles) {
      const CellLanes lanes = computeLanes(pixels[c], inside, angle, spacing, cs.resolution);
      // A direction the cell is far from monotone in breaks most lanes into pieces: not sweepable.
      const bool natural = angleDistance(angle, d.angle) < 1e-6;
      if (!natural && lanes.runs > 1.5 * lanes.lanes.size() + 1) continue;
      // Another direction than the cell's own is only worth a sweep when its runs link up
      // locally: a link that needs a long search around an obstacle drops the variant (such
      // searches were most of the sweep generation's time on cluttered maps).
      for (Sweep& s : sweepVariants(c, lanes, paths, limits, rounded_turns ? spacing : 0.0,
                                    natural ? 0 : kMaxLinkExpansions, &turns)) {
        if (s.time < best_time) best_time = s.time, best_angle = angle;
        candidates.push_back(std::move(s));
      }
    }
    if (variant == PlannerVariant::OneDirection) {
      candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                      [&](const Sweep& s) { return angleDistance(s.angle, best_angle) > 1e-6; }),
                       candidates.end());
    } else if (keep_slack >= 0.0) {
      // A direction whose best sweep is far slower than the cell's best never pays for itself
      // in transfers, but every node costs the tour search quadratically (its node choice):
      // keep only directions within the slack.
      std::vector<std::pair<double, double>> best_per_angle;  // angle, best time
      for (const Sweep& s : candidates) {
        auto it = std::find_if(best_per_angle.begin(), best_per_angle.end(),
                               [&](const auto& e) { return angleDistance(e.first, s.angle) < 1e-6; });
        if (it == best_per_angle.end()) best_per_angle.emplace_back(s.angle, s.time);
        else it->second = std::min(it->second, s.time);
      }
      const double limit = best_time * (1.0 + keep_slack) + keep_slack * 20.0;
      candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                      [&](const Sweep& s) {
                                        for (const auto& [a, t] : best_per_angle)
                                          if (angleDistance(a, s.angle) < 1e-6) return t > limit;
                                        return false;
                                      }),
                       candidates.end());
    }
    if (candidates.empty()) {
      // No lane fits (a sliver): visit its most central cell so its area is still reached.
      Vec mean = Vec::Zero();
      for (const auto& p : pixels[c]) mean += cs.centre(p.x(), p.y());
      mean /= static_cast<double>(pixels[c].size());
      Vec best = cs.centre(pixels[c][0].x(), pixels[c][0].y());
      for (const auto& p : pixels[c]) {
        const Vec q = cs.centre(p.x(), p.y());
        if (cs.reachable.on(p.x(), p.y()) && (q - mean).squaredNorm() < (best - mean).squaredNorm()) best = q;
      }
      Sweep s;
      s.cell = c;
      s.angle = d.angle;
      s.path = {best};
      candidates.push_back(std::move(s));
    }
    std::vector<int> cluster;
    for (Sweep& s : candidates) {
      cluster.push_back(static_cast<int>(out.sweeps.size()));
      out.sweeps.push_back(std::move(s));
    }
    Vec mean = Vec::Zero();
    for (const auto& p : pixels[c]) mean += cs.centre(p.x(), p.y());
    out.cluster_position.push_back(mean / static_cast<double>(pixels[c].size()));
    out.clusters.push_back(std::move(cluster));
  }
  return out;
}

}  // namespace mapstation::planning
