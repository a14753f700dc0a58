#pragma once
// Scan Context place descriptor (Kim & Kim, "Scan Context: Egocentric Spatial Descriptor for Place
// Recognition within 3D Point Cloud Map", IROS 2018), written from the paper's description.
// The levelled cloud is binned in a polar bird's-eye grid around the sensor, rings (range) by
// sectors (azimuth); a bin holds the highest point's height, 0 when empty. A yaw of the sensor
// only shifts the columns (sectors), so two descriptors are compared at every column shift and the
// best shift gives both the distance (mean cosine distance of the columns, paper Eq. 5-6) and the
// yaw between the scans. The ring key (one value per ring, paper Sec. III-C) does not change with
// the yaw and serves as a cheap prefilter before the full comparison.
//
// Narrow field-of-view sensors (Livox, ~70 deg forward) fill only a few sectors: columns that are
// empty in either descriptor are left out of the mean instead of counting as a mismatch, and a
// shift must overlap enough occupied columns to count (min_common_columns).
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace mapstation::registration {

struct ScanContextOptions {
  // 20 x 60 as in the paper: 6 deg sectors are fine enough for a yaw guess that ICP converges
  // from, 20 rings keep the ring key short for the prefilter.
  std::size_t rings = 20;
  std::size_t sectors = 60;
  // Points beyond this horizontal range are left out (the paper uses 80 m for a 360 deg Velodyne
  // outdoors; most structure a revisit shares lies closer, and far points are sparse).
  double max_radius = 40.0;
  // Points nearer than this are left out (the vehicle, the operator carrying the sensor).
  double min_radius = 0.5;
  // Heights are measured from a floor: `sensor_height` metres below the sensor when it is set
  // (> 0; constant for a vehicle), else a robust lowest point of the cloud (the
  // `floor_quantile` quantile of z, which ignores a few stray points below the ground).
  double sensor_height = 0.0;
  double floor_quantile = 0.02;
  // Heights are clamped to this so one very high bin cannot dominate a column. High enough that
  // buildings of different heights stay apart: at 10 m most columns of a campus scan saturate
  // and unrelated places look alike (hku_mb_keyframes: 30 m ranks true revisits far better).
  double max_height = 30.0;
  // Two descriptors are comparable at a shift only when at least this many columns are occupied
  // in both (otherwise the distance is 1, "no match"); guards against a shift that overlaps one
  // or two columns by chance. 8 columns = 48 deg at 60 sectors, about 2/3 of a Livox field of
  // view (a single 70 deg scan occupies 12).
  std::size_t min_common_columns = 8;

  std::string validate() const;  // "" when valid, else names the field
};

struct ScanContext {
  std::size_t rings = 0, sectors = 0;
  // rings x sectors; bin (r, s) covers ranges [r, r+1) * max_radius / rings and azimuths
  // [s, s+1) * 2 pi / sectors starting at -pi (the sensor's -x axis), counter-clockwise.
  Eigen::MatrixXd bins;
  // Mean height of each ring's occupied bins (0 when none): rotation invariant, and unlike the
  // paper's occupancy ratio it does not change with how much of the ring a narrow field of view
  // covers. Euclidean distances between ring keys pre-rank the candidates.
  Eigen::VectorXd ring_key;
  double floor_z = 0.0;              // the floor the heights are measured from (levelled z)
  std::size_t points_used = 0;      // points that fell in a bin
  std::size_t occupied_columns = 0;  // sectors with at least one occupied bin
  bool empty() const { return occupied_columns == 0; }
};

struct ScanContextMatch {
  // Mean cosine distance of the common occupied columns at the best shift, in [0, 1]
  // (0 = identical up to scale per column); 1 when the descriptors are not comparable.
  double distance = 1.0;
  // The yaw (radians, (-pi, pi]) of b's sensor frame in a's levelled frame: for two scans taken at
  // the same place, T_a_b ~ Rz(yaw). Refined below one sector by a parabola through the distances
  // at the neighbouring shifts.
  double yaw = 0.0;
  std::size_t shift = 0;           // the best column shift (b's column s matches a's s + shift)
  std::size_t common_columns = 0;  // occupied in both at that shift
  bool valid() const { return common_columns > 0; }
};

// `points` must be levelled (z up along gravity) and in the sensor frame (origin at the sensor).
// Non-finite points are ignored; an empty or degenerate cloud gives an empty descriptor.
// Throws std::invalid_argument when the options are invalid.
ScanContext makeScanContext(const std::vector<Eigen::Vector3d>& points, const ScanContextOptions& options);

// Compares every column shift; descriptors of different sizes or empty ones give distance 1.
ScanContextMatch compareScanContexts(const ScanContext& a, const ScanContext& b, const ScanContextOptions& options);

// Euclidean distance between the ring keys (infinity when the sizes differ).
double ringKeyDistance(const ScanContext& a, const ScanContext& b);

}  // namespace mapstation::registration
