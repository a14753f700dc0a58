// Scan Context: polar height grid, ring key, and the column-shift comparison (Kim & Kim 2018).
#include "mapstation/registration/scan_context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mapstation::registration {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Occupied bins hold at least this height, so "occupied" and "empty" (0) stay apart even for a
// point lying exactly on the floor.
constexpr double kMinBinHeight = 1e-3;

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;  // [-pi, pi)
}

}  // namespace

std::string ScanContextOptions::validate() const {
  if (rings < 1 || rings > 1000) return "rings must be in [1, 1000]";
  if (sectors < 3 || sectors > 3600) return "sectors must be in [3, 3600]";
  if (!(max_radius > 0.0) || !std::isfinite(max_radius)) return "max_radius must be positive and finite";
  if (!(min_radius >= 0.0) || !(min_radius < max_radius)) return "min_radius must be in [0, max_radius)";
  if (!(sensor_height >= 0.0) || !std::isfinite(sensor_height)) return "sensor_height must be >= 0 (0: from the cloud)";
  if (!(floor_quantile >= 0.0 && floor_quantile < 1.0)) return "floor_quantile must be in [0, 1)";
  if (!(max_height > 0.0) || !std::isfinite(max_height)) return "max_height must be positive and finite";
  if (min_common_columns < 1 || min_common_columns > sectors) return "min_common_columns must be in [1, sectors]";
  return "";
}

ScanContext makeScanContext(const std::vector<Eigen::Vector3d>& points, const ScanContextOptions& options) {
  if (const std::string error = options.validate(); !error.empty()) {
    throw std::invalid_argument("ScanContextOptions: " + error);
  }
  ScanContext sc;
  sc.rings = options.rings;
  sc.sectors = options.sectors;
  sc.bins = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(sc.rings), static_cast<Eigen::Index>(sc.sectors));
  sc.ring_key = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sc.rings));

  // Keep the finite points inside the annulus; remember their bin.
  struct Binned {
    Eigen::Index ring, sector;
    double z;
  };
  std::vector<Binned> binned;
  binned.reserve(points.size());
  const double ring_width = options.max_radius / static_cast<double>(sc.rings);
  const double sector_width = 2.0 * kPi / static_cast<double>(sc.sectors);
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    const double range = std::hypot(p.x(), p.y());
    if (range < options.min_radius || range >= options.max_radius) continue;
    const auto ring = std::min<Eigen::Index>(static_cast<Eigen::Index>(range / ring_width),
                                             static_cast<Eigen::Index>(sc.rings) - 1);
    const auto sector = std::min<Eigen::Index>(
        static_cast<Eigen::Index>((std::atan2(p.y(), p.x()) + kPi) / sector_width),
        static_cast<Eigen::Index>(sc.sectors) - 1);
    binned.push_back({ring, sector, p.z()});
  }
  if (binned.empty()) return sc;

  // The floor the heights are measured from.
  double floor_z = -options.sensor_height;
  if (!(options.sensor_height > 0.0)) {
    std::vector<double> z(binned.size());
    std::transform(binned.begin(), binned.end(), z.begin(), [](const Binned& b) { return b.z; });
    const auto k = static_cast<std::size_t>(options.floor_quantile * static_cast<double>(z.size() - 1));
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
    floor_z = z[k];
  }
  sc.floor_z = floor_z;

  // Each bin: the highest point above the floor (paper Eq. 2), clamped to [kMinBinHeight, max_height].
  for (const Binned& b : binned) {
    const double h = std::clamp(b.z - floor_z, kMinBinHeight, options.max_height);
    double& bin = sc.bins(b.ring, b.sector);
    bin = std::max(bin, h);
  }
  sc.points_used = binned.size();
  for (Eigen::Index s = 0; s < sc.bins.cols(); ++s) {
    if ((sc.bins.col(s).array() > 0.0).any()) ++sc.occupied_columns;
  }
  for (Eigen::Index r = 0; r < sc.bins.rows(); ++r) {
    const auto occupied = (sc.bins.row(r).array() > 0.0).count();
    if (occupied > 0) sc.ring_key(r) = sc.bins.row(r).sum() / static_cast<double>(occupied);
  }
  return sc;
}

double ringKeyDistance(const ScanContext& a, const ScanContext& b) {
  if (a.ring_key.size() != b.ring_key.size()) return std::numeric_limits<double>::infinity();
  return (a.ring_key - b.ring_key).norm();
}

ScanContextMatch compareScanContexts(const ScanContext& a, const ScanContext& b, const ScanContextOptions& options) {
  ScanContextMatch best;
  if (a.rings != b.rings || a.sectors != b.sectors || a.empty() || b.empty() ||
      a.bins.rows() != b.bins.rows() || a.bins.cols() != b.bins.cols()) {
    return best;
  }
  const auto S = static_cast<Eigen::Index>(a.sectors);
  const Eigen::VectorXd norm_a = a.bins.colwise().norm().transpose();
  const Eigen::VectorXd norm_b = b.bins.colwise().norm().transpose();
  const std::size_t min_common = std::max<std::size_t>(1, options.min_common_columns);

  // Distance at every shift (paper Eq. 5): b's column s against a's column s + shift; columns
  // empty in either descriptor are skipped (narrow fields of view), 1 = not comparable.
  std::vector<double> distance(static_cast<std::size_t>(S), 1.0);
  std::vector<std::size_t> common(static_cast<std::size_t>(S), 0);
  for (Eigen::Index shift = 0; shift < S; ++shift) {
    double sum = 0.0;
    std::size_t n = 0;
    for (Eigen::Index s = 0; s < S; ++s) {
      const Eigen::Index sa = (s + shift) % S;
      if (norm_b(s) <= 0.0 || norm_a(sa) <= 0.0) continue;
      sum += 1.0 - a.bins.col(sa).dot(b.bins.col(s)) / (norm_a(sa) * norm_b(s));
      ++n;
    }
    const auto k = static_cast<std::size_t>(shift);
    common[k] = n;
    if (n >= min_common) distance[k] = sum / static_cast<double>(n);
  }
  // The best shift (paper Eq. 6); ties go to the smallest shift, so the result is deterministic.
  std::size_t best_shift = 0;
  for (std::size_t k = 1; k < distance.size(); ++k) {
    if (distance[k] < distance[best_shift]) best_shift = k;
  }
  if (common[best_shift] < min_common) return best;

  best.distance = distance[best_shift];
  best.shift = best_shift;
  best.common_columns = common[best_shift];
  // Sub-sector yaw: the vertex of the parabola through the neighbouring shifts' distances.
  const std::size_t prev = (best_shift + a.sectors - 1) % a.sectors, next = (best_shift + 1) % a.sectors;
  double offset = 0.0;
  if (common[prev] >= min_common && common[next] >= min_common) {
    const double curvature = distance[prev] - 2.0 * distance[best_shift] + distance[next];
    if (curvature > 1e-12) offset = std::clamp(0.5 * (distance[prev] - distance[next]) / curvature, -0.5, 0.5);
  }
  const double sector_width = 2.0 * kPi / static_cast<double>(a.sectors);
  best.yaw = -wrapAngle(-(static_cast<double>(best_shift) + offset) * sector_width);  // (-pi, pi]
  return best;
}

}  // namespace mapstation::registration
