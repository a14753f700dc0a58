#pragma once
// Settings of the LiDAR-only odometry (KISS-ICP-style: constant-velocity prediction, per-point
// deskew, voxel-downsampled point-to-plane ICP against a bounded local voxel map, adaptive
// correspondence threshold). Plain values with defaults; validate() before use. The defaults size
// the voxels from the data (point spacing and scan interval), so one setting serves 360-degree
// sweeps and sparse solid-state keyframes: 0.8 cm ATE (SE(3)) on the BALM keyframes (0.5 s apart,
// turns up to 25 degrees), 7.7 cm on the 457 hku_mb Livox keyframes (95 m). The presets fix
// explicit sizes for known set-ups.
#include <string>

namespace mapstation::odometry {

struct LidarOdometryOptions {
  // --- Scan preprocessing -----------------------------------------------------------------
  // Points closer than min_range are usually the robot or its operator; beyond max_range they are
  // sparse and noisy. Both in metres from the sensor origin. max_range also sets the lever arm at
  // which rotation errors are measured by the adaptive threshold.
  double min_range = 0.5;
  double max_range = 100.0;
  // Edge of the voxel grid the scan is thinned with before ICP (one point per voxel). Larger is
  // faster; it should stay below the size of the structures that constrain the pose. 0: the map
  // voxel (chosen automatically when map_voxel_size is 0 too).
  double voxel_size = 0.0;

  // --- Local map --------------------------------------------------------------------------
  // Edge of the map's hash voxels. Neighbours are searched in the 27 voxels around a point, so
  // this is also the correspondence search reach: with sparse keyframes and erratic motion it must
  // cover the prediction error (1 m handles ~20 degree surprises in 0.5 s on BALM; 0.6 m does not).
  // The scan is added to the map thinned to half this edge.
  // 0 (the default): chosen from the data (see autoMapVoxelSize), so one setting serves dense
  // 10 Hz sweeps indoors and sparse keyframes outdoors alike.
  double map_voxel_size = 0.0;
  // The automatic map voxel is the larger of two needs, within [0.2, 3] m:
  //  - reach: the search must cover the motion model's error, which grows with the time between
  //    scans: reach_speed times the median scan interval (1 m for keyframes 0.5 s apart, 0.2 m
  //    at 10 Hz);
  //  - density: a plane fit needs several map points within reach, so density_factor times the
  //    scan's median nearest-neighbour spacing (1.5 m for keyframes already thinned to ~0.5 m).
  double reach_speed = 2.0;
  double density_factor = 3.0;
  // Points kept per map voxel, at least map_voxel_size / sqrt(N) apart. Enough for plane fits,
  // few enough that the search stays cheap.
  int max_points_per_voxel = 20;
  // Voxels farther than this from the current sensor position are dropped after every scan, so
  // memory stays flat on long paths (the map is local; the pose graph is the global model).
  double map_radius = 100.0;

  // --- Adaptive correspondence threshold ---------------------------------------------------
  // Correspondence distance used until the motion model has been checked on a moving scan.
  double initial_threshold = 2.0;
  // Only scans whose motion exceeds this (metres, rotation counted at max_range) feed the
  // threshold statistics: standing still says nothing about how wrong the model can be.
  double min_motion = 0.1;
  // The threshold never drops below this: a perfectly predicted motion would otherwise shrink it
  // under the spacing of map points and starve ICP of correspondences. (Its ceiling is the map
  // voxel, the search reach.)
  double min_threshold = 0.3;

  // --- ICP (robust Gauss-Newton on SE(3)) ----------------------------------------------------
  // Association rounds (nearest-neighbour searches), each followed by a few Gauss-Newton steps.
  int icp_max_iterations = 50;
  // Converged when a round at the final kernel scale moves the pose by less than this
  // (|log(T_before^-1 T_after)|, metres and radians together).
  double icp_convergence = 1e-4;
  // Map points used to fit the local plane of a correspondence (four times as many are tried
  // when the nearest ones do not make a plane, e.g. on one sparse scan line).
  int plane_neighbours = 5;
  // A neighbourhood is a plane when its smallest covariance eigenvalue is below this fraction of
  // the middle one and the middle one is above this fraction of the largest (thin in one
  // direction, spread in two).
  double planarity_ratio = 0.1;
  // Where no plane fits, a point-to-point residual is used when the nearest map point lies within
  // this many map voxels; farther, the gap between map samples biases it. 0 disables it.
  double point_to_point_reach = 0.5;
  // When ICP from the constant-velocity prediction does not converge, also start from the previous
  // pose and keep the better fit: hand-held sensors and sparse keyframes turn erratically.
  bool retry_from_previous_pose = true;
  // When ICP from the prediction does not converge, also register the scan onto the previous
  // one (kd-tree point-to-plane ICP with a wide 2 -> 1 -> 0.5 m schedule, not limited by the map
  // voxels' search reach) and align to the map from there as a further hypothesis. Sparse
  // keyframes turn 5-10 degrees between scans, which moves far points metres beyond the map's
  // reach from a constant-velocity guess; two consecutive scans still share most of their view.
  bool scan_to_scan_retry = true;
  // See ScanToMapIcpOptions::degeneracy_ratio: directions the scan leaves unconstrained keep the
  // motion model's prediction; the scan result counts them. 0 turns the check off.
  double degeneracy_ratio = 2e-3;

  // --- Motion model -------------------------------------------------------------------------
  // The constant-velocity prediction extrapolates at most this long (seconds). Keyframe
  // sequences have gaps of many seconds where the platform stood or crept (hku_mb: 0.5 s median,
  // 13.5 s longest); extrapolating the last interval's velocity over such a gap predicts tens of
  // metres of motion that never happened.
  double max_prediction_interval = 1.0;

  // --- Motion compensation ------------------------------------------------------------------
  // Deskew points with the per-point times and the constant-velocity model (ignored when a scan
  // has no per-point times).
  bool deskew = true;
  // After ICP the velocity is re-estimated from the new pose and the scan deskewed and aligned
  // again, up to this many times (0 keeps the prediction's velocity, as KISS-ICP does).
  int deskew_refinements = 1;

  // --- Output / execution -------------------------------------------------------------------
  // Copy the deskewed full-resolution points into every ScanResult (for maps built from them).
  bool return_deskewed_points = true;
  // Threads for the correspondence search and linearization: 1 is the serial reference path,
  // 0 means all hardware threads. Scoped to each registration (no process-wide TBB setting).
  int threads = 1;

  // Empty when the options are usable, else a sentence naming the first bad field.
  std::string validate() const;

  // The map voxel for scans whose points lie `median_spacing` apart (nearest neighbours) and
  // arrive `median_interval` seconds apart (<= 0: unknown, the reach term is left out).
  double autoMapVoxelSize(double median_spacing, double median_interval) const;

  // Walking speed (about 1 m/s) in rooms and corridors: short ranges, fine voxels.
  static LidarOdometryOptions indoorWalking();
  // Vehicles outdoors (up to about 15 m/s): long ranges, coarse voxels, the vehicle body cropped.
  static LidarOdometryOptions outdoorVehicle();
};

}  // namespace mapstation::odometry
