#include "mapstation/planning/cell_sweeps.hpp"

namespace mapstation::planning {

std::vector<Sweep> sweepVariants(int cell, const CellLanes& lanes, GridPaths& paths, const KinematicLimits& limits) {
  std::vector<Sweep> out;
  if (lanes.lanes.empty()) return out;
  const int n = static_cast<int>(lanes.lanes.size());
  for (int variant = 0; variant < 4; ++variant) {
    const bool reverse_order = variant & 1;
    const bool first_backwards = variant & 2;
    Sweep s;
    s.cell = cell;
    s.angle = lanes.angle;
    s.variant = variant;
    s.lanes = n;
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      const auto& runs = lanes.lanes[reverse_order ? n - 1 - i : i];
      const bool backwards = ((i % 2) == 1) != first_backwards;
      for (int r = 0; r < static_cast<int>(runs.size()); ++r) {
        const Segment& seg = runs[backwards ? runs.size() - 1 - r : r];
        const Eigen::Vector2d from = backwards ? seg.second : seg.first;
        const Eigen::Vector2d to = backwards ? seg.first : seg.second;
        if (!s.path.empty()) {
          const auto link = paths.connect(s.path.back(), from);
          if (!link) { ok = false; break; }
          s.path.insert(s.path.end(), link->begin() + 1, link->end());
        } else {
          s.path.push_back(from);
        }
        s.path.push_back(to);
      }
    }
    if (!ok) continue;
    const PathTiming timing = timePath(s.path, limits);
    s.time = timing.total_time;
    s.length = timing.length;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace mapstation::planning
