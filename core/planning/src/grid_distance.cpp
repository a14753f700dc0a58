#include "grid_distance.hpp"

#include <cmath>
#include <limits>

namespace mapstation::planning {

float DistanceField::distance(std::size_t i) const {
  const std::int32_t v = d2[i];
  return v == std::numeric_limits<std::int32_t>::max() ? std::numeric_limits<float>::infinity()
                                                       : std::sqrt(static_cast<float>(v));
}

DistanceField exactDistance(const Mask& nonzero, bool outside_is_zero, bool with_nearest) {
  // Felzenszwalb & Huttenlocher's separable transform: per column the distance to the nearest zero
  // cell of that column, then per row the lower envelope of the parabolas (x - q)² + g(q)². All in
  // integers (the envelope's breakpoints are exact ratios of integers, so every comparison with an
  // integer column is exact).
  const int w = nonzero.width, h = nonzero.height, pad = outside_is_zero ? 1 : 0;
  const int W = w + 2 * pad, H = h + 2 * pad;
  constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::max();
  // The zero cells of the padded grid, row-major.
  std::vector<std::uint8_t> zero(static_cast<std::size_t>(W) * H, 1);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* in = nonzero.v.data() + static_cast<std::size_t>(y) * w;
    std::uint8_t* row = zero.data() + static_cast<std::size_t>(y + pad) * W + pad;
    for (int x = 0; x < w; ++x) row[x] = in[x] == 0;
  }
  // Column pass, row by row for all columns at once (the memory order): gy[Y * W + X] = |Y - row
  // of the nearest zero in column X| (kNone: none), ry = that row.
  std::vector<std::int32_t> gy(static_cast<std::size_t>(W) * H, kNone), ry(with_nearest ? gy.size() : 0, -1);
  std::vector<std::int32_t> last(W, -1);
  for (int Y = 0; Y < H; ++Y) {
    const std::size_t row = static_cast<std::size_t>(Y) * W;
    for (int X = 0; X < W; ++X) {
      if (zero[row + X]) last[X] = Y;
      if (last[X] >= 0) {
        gy[row + X] = Y - last[X];
        if (with_nearest) ry[row + X] = last[X];
      }
    }
  }
  last.assign(W, -1);
  for (int Y = H - 1; Y >= 0; --Y) {
    const std::size_t row = static_cast<std::size_t>(Y) * W;
    for (int X = 0; X < W; ++X) {
      if (zero[row + X]) last[X] = Y;
      if (last[X] >= 0 && last[X] - Y < gy[row + X]) {  // ties keep the lower row: deterministic
        gy[row + X] = last[X] - Y;
        if (with_nearest) ry[row + X] = last[X];
      }
    }
  }
  DistanceField out;
  out.width = w, out.height = h;
  out.d2.assign(static_cast<std::size_t>(w) * h, kNone);
  if (with_nearest) out.nearest_x.assign(out.d2.size(), -1), out.nearest_y.assign(out.d2.size(), -1);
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
    for (int X = pad; X < W - pad; ++X) {
      while (z[j + 1] < X) ++j;
      const int p = v[j];
      const std::int64_t d = static_cast<std::int64_t>(X - p) * (X - p) + f[p];
      const std::size_t i = static_cast<std::size_t>(Y - pad) * w + (X - pad);
      out.d2[i] = d > kNone ? kNone : static_cast<std::int32_t>(d);
      if (with_nearest) out.nearest_x[i] = p - pad, out.nearest_y[i] = ry[static_cast<std::size_t>(Y) * W + p] - pad;
    }
  }
  return out;
}

Components components4(const Mask& m) {
  Components out;
  const int w = m.width, h = m.height;
  out.label.assign(m.v.size(), 0);
  out.area.assign(1, 0);
  std::vector<std::int32_t> stack;
  for (std::size_t start = 0; start < m.v.size(); ++start) {
    if (!m.v[start] || out.label[start]) continue;
    const auto id = static_cast<std::int32_t>(out.area.size());
    std::size_t area = 0;
    out.label[start] = id;
    stack.assign(1, static_cast<std::int32_t>(start));
    while (!stack.empty()) {
      const std::int32_t i = stack.back();
      stack.pop_back();
      ++area;
      const int x = i % w, y = i / w;
      const auto visit = [&](int j) {
        if (m.v[j] && !out.label[j]) out.label[j] = id, stack.push_back(j);
      };
      if (x > 0) visit(i - 1);
      if (x + 1 < w) visit(i + 1);
      if (y > 0) visit(i - w);
      if (y + 1 < h) visit(i + w);
    }
    out.area.push_back(area);
  }
  return out;
}

}  // namespace mapstation::planning
