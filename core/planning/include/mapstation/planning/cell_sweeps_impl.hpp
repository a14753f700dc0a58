#pragma once
// Template bodies of cell_sweeps.hpp (included from it).
#include <algorithm>
#include <cmath>
#include <limits>

namespace mapstation::planning {

template <class Inside>
CellLanes computeLanes(const std::vector<Eigen::Vector2i>& pixels, Inside inside, double angle, double spacing_m,
                       double resolution) {
  CellLanes out;
  out.angle = angle;
  if (pixels.empty()) return out;
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle)), nrm(-std::sin(angle), std::cos(angle));
  double wmin = 1e300, wmax = -1e300, smin = 1e300, smax = -1e300;
  for (const auto& p : pixels) {
    const Eigen::Vector2d c(p.x() + 0.5, p.y() + 0.5);
    wmin = std::min(wmin, c.dot(nrm)), wmax = std::max(wmax, c.dot(nrm));
    smin = std::min(smin, c.dot(dir)), smax = std::max(smax, c.dot(dir));
  }
  // A tenth of a cell of slack, so rounding never leaves the outermost cell centres a hair
  // beyond the coverage radius.
  const double spacing = spacing_m / resolution - 0.1;
  const double width = wmax - wmin;
  const int count = width <= spacing ? 1 : static_cast<int>(std::ceil((width - spacing) / spacing - 1e-9)) + 1;
  const double first = count == 1 ? (wmin + wmax) / 2.0 : wmin + spacing / 2.0;
  const double step = count == 1 ? 0.0 : (width - spacing) / (count - 1);
  for (int k = 0; k < count; ++k) {
    double w = first + k * step;
    // A lane exactly on a grid line would touch two rows; nudge it into one.
    if (std::abs(w - std::round(w)) < 1e-3) w += 2e-3;
    const Eigen::Vector2d a = dir * (smin - 2.0) + nrm * w, b = dir * (smax + 2.0) + nrm * w;
    const double len = (b - a).norm();
    std::vector<Segment> runs;
    bool open = false;
    double t_start = 0.0, t_end = 0.0;
    const auto close = [&] {
      if (!open) return;
      open = false;
      // Keep the ends strictly inside the first and last cell of the run.
      const double eps = std::min(1e-3, (t_end - t_start) / 4.0);
      const Eigen::Vector2d p0 = (a + (b - a) * (t_start + eps)) * resolution;
      const Eigen::Vector2d p1 = (a + (b - a) * (t_end - eps)) * resolution;
      runs.push_back({p0, p1});
    };
    traverseCells(a, b, [&](int x, int y, double t0, double t1) {
      if (t1 - t0 < 1e-9 / std::max(len, 1.0)) return true;  // a corner touch
      if (inside(x, y)) {
        if (!open) open = true, t_start = t0;
        t_end = t1;
      } else {
        close();
      }
      return true;
    });
    close();
    out.runs += runs.size();
    if (!runs.empty()) out.lanes.push_back(std::move(runs));
  }
  return out;
}

}  // namespace mapstation::planning
