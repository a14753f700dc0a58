#include "mapstation/planning/time_model.hpp"

#include <algorithm>
#include <cmath>

namespace mapstation::planning {

std::string KinematicLimits::validate() const {
  if (!(v_max > 0.0) || !std::isfinite(v_max)) return "v_max must be a positive number";
  if (!(a_max > 0.0) || !std::isfinite(a_max)) return "a_max must be a positive number";
  if (!(sharp_turn_deg >= 0.0 && sharp_turn_deg <= 180.0)) return "sharp_turn_deg must be within [0, 180]";
  return {};
}

double restToRestTime(double length, const KinematicLimits& limits) {
  return segmentTime(length, 0.0, 0.0, limits);
}

double segmentTime(double length, double v0, double v1, const KinematicLimits& lim) {
  if (length <= 0.0) return 0.0;
  const double a = lim.a_max;
  // Peak speed of the triangular profile: v0² + 2 a d1 = vp², vp² - 2 a d2 = v1², d1 + d2 = L.
  const double vp = std::sqrt((2.0 * a * length + v0 * v0 + v1 * v1) / 2.0);
  if (vp <= lim.v_max) return (2.0 * vp - v0 - v1) / a;
  const double vm = lim.v_max;
  const double d_acc = (vm * vm - v0 * v0) / (2.0 * a);
  const double d_dec = (vm * vm - v1 * v1) / (2.0 * a);
  return (vm - v0) / a + (vm - v1) / a + (length - d_acc - d_dec) / vm;
}

namespace {

// The speed profile of a path: the kept vertices (zero-length segments dropped), their segment
// lengths and speeds, and the time at each. Buffers are the caller's, so the many small windows
// the corner rounding times do not allocate.
struct Profile {
  std::vector<std::size_t> keep;
  std::vector<double> seg, v, tk;
  int sharp_turns = 0;
  double length = 0.0;
};

void computeProfile(const std::vector<Eigen::Vector2d>& path, const KinematicLimits& lim, Profile& pr) {
  const std::size_t n = path.size();
  pr.keep.clear();
  pr.sharp_turns = 0;
  pr.length = 0.0;
  // A kept vertex's distance from the one kept before it is its segment's length: the same
  // expression, computed once.
  auto& seg = pr.seg;
  seg.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (pr.keep.empty()) {
      pr.keep.push_back(i);
      continue;
    }
    const double length = (path[i] - path[pr.keep.back()]).norm();
    if (length > 1e-9) pr.keep.push_back(i), seg.push_back(length);
  }
  const auto& keep = pr.keep;
  const std::size_t m = keep.size();
  // Speed limit at each kept vertex: 0 at the ends and at sharp turns.
  auto& v = pr.v;
  v.assign(m, lim.v_max);
  if (m > 0) v[0] = v[m - 1] = 0.0;
  const double sharp = lim.sharp_turn_deg * M_PI / 180.0;
  // The arc cosine only where its value matters: a cosine clearly below cos(sharp) is a sharp
  // turn, one clearly above cos(1e-6) a straight joint (margins far beyond acos's rounding, so
  // the speeds are those of the plain formula; most of a plan's vertices are one or the other).
  const double cos_sharp_margin = std::cos(sharp) - 1e-9;
  constexpr double kCosStraight = 1.0 - 4e-13;  // acos(1 - 4e-13) = 8.9e-7 < 1e-6
  for (std::size_t k = 1; k + 1 < m; ++k) {
    const Eigen::Vector2d a = path[keep[k]] - path[keep[k - 1]];
    const Eigen::Vector2d b = path[keep[k + 1]] - path[keep[k]];
    // seg[k - 1] and seg[k] are a.norm() and b.norm(), the same expressions.
    const double cosine = std::clamp(a.dot(b) / (seg[k - 1] * seg[k]), -1.0, 1.0);
    if (cosine >= kCosStraight) continue;
    const double turn = cosine < cos_sharp_margin ? M_PI : std::acos(cosine);
    if (turn > sharp) {
      v[k] = 0.0;
      ++pr.sharp_turns;
    } else if (turn > 1e-6) {
      // The checker's curvature: the turn over the mean of the neighbouring segments (a polyline
      // of equal chords around a circle of radius ρ gives exactly 1/ρ).
      const double curvature = turn / (0.5 * (seg[k - 1] + seg[k]));
      v[k] = std::min(lim.v_max, std::sqrt(lim.a_max / curvature));
    }
  }
  // Forward (acceleration) and backward (braking) passes. A limit at or under its neighbour's
  // speed stands as it is (the square root, at least that speed, cannot lower it: sqrt(x * x) is
  // x exactly), which is most vertices of a lane or a curve: their square roots are left out.
  for (std::size_t k = 1; k < m; ++k)
    if (v[k] > v[k - 1]) v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2.0 * lim.a_max * seg[k - 1]));
  for (std::size_t k = m - 1; k-- > 0;)
    if (v[k] > v[k + 1]) v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2.0 * lim.a_max * seg[k]));
  auto& tk = pr.tk;
  tk.assign(m, 0.0);
  for (std::size_t k = 0; k + 1 < m; ++k) {
    tk[k + 1] = tk[k] + segmentTime(seg[k], v[k], v[k + 1], lim);
    pr.length += seg[k];
  }
}

}  // namespace

PathTiming timePath(const std::vector<Eigen::Vector2d>& path, const KinematicLimits& lim) {
  PathTiming out;
  const std::size_t n = path.size();
  out.t.assign(n, 0.0);
  out.v.assign(n, 0.0);
  if (n < 2) return out;
  thread_local Profile pr;  // its buffers serve every call (sweep generation times thousands)
  computeProfile(path, lim, pr);
  const std::size_t m = pr.keep.size();
  for (std::size_t k = 0, j = 0; k < n; ++k) {
    while (j + 1 < m && pr.keep[j + 1] <= k) ++j;
    out.t[k] = pr.tk[j];
    out.v[k] = pr.v[j];
  }
  out.sharp_turns = pr.sharp_turns;
  out.length = pr.length;
  out.total_time = m > 0 ? pr.tk[m - 1] : 0.0;
  return out;
}

double pathTime(const std::vector<Eigen::Vector2d>& path, const KinematicLimits& lim) {
  if (path.size() < 2) return 0.0;
  thread_local Profile pr;
  computeProfile(path, lim, pr);
  return pr.tk.empty() ? 0.0 : pr.tk.back();
}

}  // namespace mapstation::planning
