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
                    const KinematicLimits& limits, bool rounded_turns, const SweepKeep& keep, bool cell_directions,
                    RampedUTurns& turns) {
  const double keep_slack = keep.slack;
  // The slowest best sweep a direction may have and be kept, given the cell's best so far.
  const auto keepLimit = [keep_slack](double best) { return best * (1.0 + keep_slack) + keep_slack * 20.0; };
  // The prescreens judge a direction against the limit of the best sweep so far (never lower than
  // the cell's final limit) and leave it out when its estimate, or its first sweep, is far beyond
  // that. Neither is a bound (the other start corner may still be within the limit): they are
  // judged by the benchmark, which their default margins left unchanged.
  const bool prescreen = variant == PlannerVariant::Full && keep_slack >= 0.0 &&
                         (keep.prescreen_margin >= 0.0 || keep.variant_margin >= 0.0);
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
    // With the prescreens the cell's own direction is swept first (it calibrates the estimate);
    // the sweeps are kept in the order of `angles` either way.
    std::vector<std::size_t> order(angles.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (prescreen) {
      std::stable_partition(order.begin(), order.end(),
                            [&](std::size_t i) { return angleDistance(angles[i], d.angle) < 1e-6; });
    }
    std::vector<std::vector<Sweep>> per_angle(angles.size());
    double best_time = kInf, best_angle = d.angle;
    double turn_cost = -1.0;  // s per run beyond driving the runs at v_max, from the cell's own sweep
    for (const std::size_t a : order) {
      const double angle = angles[a];
      const CellLanes lanes = computeLanes(pixels[c], inside, angle, spacing, cs.resolution);
      // A direction the cell is far from monotone in breaks most lanes into pieces: not sweepable.
      const bool natural = angleDistance(angle, d.angle) < 1e-6;
      if (!natural && lanes.runs > 1.5 * lanes.lanes.size() + 1) continue;
      double run_length = 0.0;
      if (prescreen) {
        for (const auto& lane : lanes.lanes)
          for (const Segment& r : lane) run_length += (r.second - r.first).norm();
      }
      double give_up = kInf;
      if (prescreen && !natural && turn_cost >= 0.0) {
        const double limit = keepLimit(best_time);
        // The lanes driven at v_max plus a turn cost per run as the cell's own sweep pays it. Not a
        // bound: with the default margins (0.6, 0.15) no plan of the 32 benchmark maps changed,
        // with (0.5, 0.15) one did, (0.5, 0.1) two, (0.3, 0) thirteen.
        const double estimate = run_length / limits.v_max + lanes.runs * turn_cost;
        if (keep.prescreen_margin >= 0.0 && estimate > limit * (1.0 + keep.prescreen_margin)) {
          ++out.prescreened;
          continue;
        }
        if (keep.variant_margin >= 0.0) give_up = limit * (1.0 + keep.variant_margin);
      }
      // Another direction than the cell's own is only worth a sweep when its runs link up
      // locally: a link that needs a long search around an obstacle drops the variant (such
      // searches were most of the sweep generation's time on cluttered maps).
      bool gave_up = false;
      std::vector<Sweep> variants = sweepVariants(c, lanes, paths, limits, rounded_turns ? spacing : 0.0,
                                                  natural ? 0 : kMaxLinkExpansions, &turns, give_up, &gave_up);
      out.built += variants.size();
      out.prescreened += gave_up;
      for (Sweep& s : variants) {
        if (s.time < best_time) best_time = s.time, best_angle = angle;
        per_angle[a].push_back(std::move(s));
      }
      if (prescreen && natural && !per_angle[a].empty() && lanes.runs > 0) {
        double own_best = kInf;
        for (const Sweep& s : per_angle[a]) own_best = std::min(own_best, s.time);
        turn_cost = std::max(0.0, (own_best - run_length / limits.v_max) / lanes.runs);
      }
    }
    std::vector<Sweep> candidates;
    for (auto& sweeps : per_angle)
      for (Sweep& s : sweeps) candidates.push_back(std::move(s));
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
      const double limit = keepLimit(best_time);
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
