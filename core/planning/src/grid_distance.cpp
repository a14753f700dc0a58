#include "grid_distance.hpp"

#include <cmath>
#include <limits>

namespace mapstation::planning {

DistanceField exactDistance(const Mask& nonzero, bool outside_is_zero) {
  // Felzenszwalb & Huttenlocher's separable transform: per column the distance to the nearest zero
  // cell of that column, then per row the lower envelope of the parabolas (x - q)² + g(q)². All in
  // integers (the envelope's breakpoints are exact ratios of integers, so every comparison with an
  // integer column is exact); the square root only at the end.
  const int w = nonzero.width, h = nonzero.height, pad = outside_is_zero ? 1 : 0;
  const int W = w + 2 * pad, H = h + 2 * pad;
  constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::max();
  // A zero cell of the padded grid: the border, or a zero cell of the mask.
  const auto zero = [&](int X, int Y) {
    const int x = X - pad, y = Y - pad;
    return x < 0 || y < 0 || x >= w || y >= h || nonzero.v[static_cast<std::size_t>(y) * w + x] == 0;
  };
  // Column pass, row by row for all columns at once (the memory order): gy[Y * W + X] = |Y - row
  // of the nearest zero in column X| (kNone: none).
  std::vector<std::int32_t> gy(static_cast<std::size_t>(W) * H, kNone);
  std::vector<std::int32_t> last(W, -1);
  for (int Y = 0; Y < H; ++Y) {
    const std::size_t row = static_cast<std::size_t>(Y) * W;
    for (int X = 0; X < W; ++X) {
      if (zero(X, Y)) last[X] = Y;
      if (last[X] >= 0) gy[row + X] = Y - last[X];
    }
  }
  last.assign(W, -1);
  for (int Y = H - 1; Y >= 0; --Y) {
    const std::size_t row = static_cast<std::size_t>(Y) * W;
    for (int X = 0; X < W; ++X) {
      if (zero(X, Y)) last[X] = Y;
      if (last[X] >= 0 && last[X] - Y < gy[row + X]) gy[row + X] = last[X] - Y;
    }
  }
  DistanceField out;
  out.width = w, out.height = h;
  out.dist.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  std::vector<int> v(W);
  std::vector<double> z(W + 1);
  std::vector<std::int64_t> f(W);
  for (int Y = pad; Y < H - pad; ++Y) {
    const std::int32_t* g = gy.data() + static_cast<std::size_t>(Y) * W;
    int k = -1;
    for (int q = 0; q < W; ++q) {
      if (g[q] == kNone) continue;
      f[q] = static_cast<std::int64_t>(g[q]) * g[q];
      if (k < 0) {
        k = 0, v[0] = q, z[0] = -std::numeric_limits<double>::infinity(), z[1] = std::numeric_limits<double>::infinity();
        continue;
      }
      // z[0] = -inf: the loop never passes the first parabola.
      double s = 0.0;
      for (;; --k) {
        const int p = v[k];
        s = static_cast<double>((f[q] + static_cast<std::int64_t>(q) * q) - (f[p] + static_cast<std::int64_t>(p) * p)) /
            static_cast<double>(2 * (q - p));
        if (s > z[k]) break;
      }
      ++k;
      v[k] = q, z[k] = s, z[k + 1] = std::numeric_limits<double>::infinity();
    }
    if (k < 0) continue;  // no zero cell in reach of this row (only without the border)
    int j = 0;
    float* row = out.dist.data() + static_cast<std::size_t>(Y - pad) * w;
    for (int X = pad; X < W - pad; ++X) {
      while (z[j + 1] < X) ++j;
      const int p = v[j];
      const std::int64_t d = static_cast<std::int64_t>(X - p) * (X - p) + f[p];
      row[X - pad] = d >= kNone ? std::numeric_limits<float>::infinity() : std::sqrt(static_cast<float>(d));
    }
  }
  return out;
}

Components components4(const Mask& m) {
  Components out;
  out.label.assign(m.v.size(), 0);
  out.area.assign(1, 0);
  std::vector<std::int32_t> stack;
  for (std::size_t start = 0; start < m.v.size(); ++start) {
    if (!m.v[start] || out.label[start]) continue;
    const auto id = static_cast<std::int32_t>(out.area.size());
    out.area.push_back(floodFill4(m, start, stack, [&](std::size_t j) {
      if (out.label[j]) return false;
      out.label[j] = id;
      return true;
    }));
  }
  return out;
}

}  // namespace mapstation::planning
