// Undistortion on real data: gtsam_points/newer_06 holds three Newer College (Ouster OS1-64) frames
// as raw points with per-point times and the same points deskewed by gtsam_points' continuous-time
// ICP. We estimate the intra-scan motion ourselves (a constant twist over the sweep, registered
// against a map) and deskew the raw points; after a rigid fit (the reference's frame and reference
// time are its own) the two clouds are compared point by point (issue 6 asks for 2 cm on average).
// Two maps: the frame's own reference cloud (the first test: the answer is in the input, so it
// measures how closely our motion model can reproduce the reference when handed it, an upper bound
// on agreement, not an independent estimate), and another frame's reference cloud (the second test:
// nothing of the scored frame's reference is used, the honest figure).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "mapstation/evaluation/alignment.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/kitti_bin.hpp"
#include "mapstation/odometry/continuous_scan_alignment.hpp"
#include "mapstation/geometry/voxel_downsample.hpp"
#include "mapstation/odometry/scan_preprocessing.hpp"
#include "mapstation/odometry/scan_to_map_icp.hpp"
#include "mapstation/odometry/voxel_hash_map.hpp"
#include "test_data.hpp"

namespace mapstation::odometry {
namespace {

std::vector<double> readTimes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) io::fail(file, "cannot open");
  std::vector<double> times;
  float t = 0.0f;
  while (in.read(reinterpret_cast<char*>(&t), sizeof t)) times.push_back(t);
  return times;
}

struct Frame {
  std::vector<Eigen::Vector3d> raw, deskewed;
  std::vector<double> times;
};

Frame readFrame(const std::filesystem::path& dir, int index) {
  char name[32];
  Frame f;
  std::snprintf(name, sizeof name, "raw_%02d.bin", index);
  f.raw = io::readKittiBin(dir / name, io::KittiBinLayout::Xyz).points;
  std::snprintf(name, sizeof name, "deskewed_%02d.bin", index);
  f.deskewed = io::readKittiBin(dir / name, io::KittiBinLayout::Xyz).points;
  std::snprintf(name, sizeof name, "times_%02d.bin", index);
  f.times = readTimes(dir / name);
  // The upstream demo turns the raw points by 180 degrees about z before use (its quaternion
  // (w, x, y, z) = (0, 0, 0, 1)): the deskewed clouds are in that frame.
  for (auto& p : f.raw) p = Eigen::Vector3d(-p.x(), -p.y(), p.z());
  return f;
}

// The registration's input of both tests: the raw points 0.5-100 m away, one per 0.4 m voxel, with
// their times.
struct Samples {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> times;
};
Samples registrationSamples(const Frame& f) {
  Samples s;
  for (std::size_t j : geometry::voxelFirstPoints(f.raw, selectInRange(f.raw, f.times, 0.5, 100.0), 0.4)) {
    s.points.push_back(f.raw[j]);
    s.times.push_back(f.times[j]);
  }
  return s;
}

// The rigid scan-to-map ICP (the odometry's) both tests start the continuous-time refinement from.
ScanToMapIcpOptions rigidStartOptions() {
  ScanToMapIcpOptions rigid;
  rigid.max_correspondence_distance = 1.0;
  rigid.kernel_scale = 0.2;
  return rigid;
}

// Mean distance between corresponding points after the best rigid fit of `a` onto `b`.
double meanDistanceAfterFit(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  const auto fit = evaluation::umeyamaAlignment(a, b, false);
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (fit.transform * a[i] - b[i]).norm();
  return sum / static_cast<double>(a.size());
}

// The three frames are not consecutive (the upstream demo treats each on its own), so there is no
// neighbouring pose to take a velocity from. The intra-scan motion is estimated from each raw
// sweep's own geometry: our continuous-time registration (pose at the scan end + constant twist over
// the sweep) of the raw points with their times against a map made of the frame's own reference
// cloud, the very cloud it is then scored against (as the upstream demo fits its CT-ICP factor to
// it). The figure says how well one constant twist can reproduce the reference, not how well we
// undistort a sweep on our own: see MotionEstimatedAgainstAnotherFramesCloud for that.
TEST(NewerCollegeDeskew, ConstantTwistReproducesTheReferenceItIsRegisteredTo) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/gtsam_points/newer_06");
  for (int i = 0; i < 3; ++i) {
    const Frame f = readFrame(dir, i);
    ASSERT_EQ(f.raw.size(), f.times.size()) << i;
    ASSERT_EQ(f.raw.size(), f.deskewed.size()) << i;
    VoxelHashMap map(0.5, 20);
    map.insert(f.deskewed);
    const Samples samples = registrationSamples(f);
    const std::vector<Eigen::Vector3d>& source = samples.points;
    const std::vector<double>& source_times = samples.times;
    // A rigid scan-to-map ICP first (the odometry's), then the continuous-time refinement from there.
    const ScanToMapIcpOptions rigid = rigidStartOptions();
    const ScanToMapIcpResult start = alignScanToMap(source, map, geometry::Pose3::Identity(), rigid);
    ASSERT_TRUE(start.ok) << start.message;
    ContinuousAlignmentOptions ct;
    ct.max_correspondence_distance = 0.5;
    ct.max_iterations = 60;
    const ContinuousAlignmentResult motion =
        alignScanContinuous(source, source_times, map, start.pose, geometry::Vector6d::Zero(), ct);
    ASSERT_TRUE(motion.ok) << "frame " << i << ": " << motion.message;
    const std::vector<Eigen::Vector3d> ours = deskewPoints(f.raw, f.times, motion.velocity);
    double direct = 0.0;
    for (std::size_t j = 0; j < ours.size(); ++j) direct += (motion.pose * ours[j] - f.deskewed[j]).norm();
    direct /= static_cast<double>(ours.size());
    const double raw_error = meanDistanceAfterFit(f.raw, f.deskewed);
    const double our_error = meanDistanceAfterFit(ours, f.deskewed);
    std::printf("newer_06 frame %d: %zu points, sweep motion %.3f m %.1f deg; mean distance to the reference: raw "
                "%.2f cm, ours %.2f cm after a rigid fit (%.2f cm as registered); %d iterations, %s\n",
                i, f.raw.size(), 0.1 * motion.velocity.head<3>().norm(),
                0.1 * motion.velocity.tail<3>().norm() * 180.0 / M_PI, 100.0 * raw_error, 100.0 * our_error,
                100.0 * direct, motion.iterations, motion.message.c_str());
    // Issue 6 asks for 2 cm. Frame 1 (3.8 degrees over the sweep) gets 1.0 cm; frames 0 and 2 stay
    // at 5-6 cm: 2 (10 degrees in 0.1 s, newer_06 is the "dynamic spinning" sequence) turns with
    // changing speed inside the sweep, which one constant twist cannot follow. The bounds pin what
    // holds today so a regression fails.
    EXPECT_LT(our_error, i == 1 ? 0.02 : 0.08) << "frame " << i;
    EXPECT_LT(our_error, 0.2 * raw_error) << "frame " << i;
  }
}


// The same motion estimate without the answer in its input. The test above puts frame i's own
// reference cloud into the map, so the registration is handed the answer it is scored against;
// here the map is another frame's shipped deskewed cloud (in that frame's coordinates), nothing of
// frame i's reference enters the registration, and frame i's reference only scores the result.
// The rigid start is the best of 12 yaw guesses (the sequence spins; the frames are not
// consecutive), kept by fitness. Frames 1 and 2 register onto frame 0's cloud; frame 0 onto
// neither (fitness 0.15 / 0.37, rigid rmse 0.2-0.3 m: too little overlap), so it is not scored, nor
// are the pairs (0 -> 1, 1 -> 2, 2 -> 1) that fail the same way.
TEST(NewerCollegeDeskew, MotionEstimatedAgainstAnotherFramesCloud) {
  MAPSTATION_SHARED_DATA_OR_SKIP(dir, "lidar/gtsam_points/newer_06");
  std::vector<Frame> frames;
  for (int i = 0; i < 3; ++i) frames.push_back(readFrame(dir, i));
  const int map_frame = 0;
  for (int i : {1, 2}) {
    const Frame& f = frames[i];
    VoxelHashMap map(0.5, 20);
    map.insert(frames[map_frame].deskewed);
    const Samples samples = registrationSamples(f);
    const std::vector<Eigen::Vector3d>& source = samples.points;
    const std::vector<double>& source_times = samples.times;
    const ScanToMapIcpOptions rigid = rigidStartOptions();
    ScanToMapIcpResult start;
    for (int yaw = 0; yaw < 12; ++yaw) {
      const geometry::Pose3 guess = geometry::makePose(
          Eigen::AngleAxisd(yaw * M_PI / 6.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero());
      const ScanToMapIcpResult r = alignScanToMap(source, map, guess, rigid);
      if (r.ok && (!start.ok || r.fitness > start.fitness)) start = r;
    }
    ASSERT_TRUE(start.ok) << "frame " << i << ": " << start.message;
    ContinuousAlignmentOptions ct;
    ct.max_correspondence_distance = 0.5;
    ct.max_iterations = 60;
    const ContinuousAlignmentResult motion =
        alignScanContinuous(source, source_times, map, start.pose, geometry::Vector6d::Zero(), ct);
    ASSERT_TRUE(motion.ok) << "frame " << i << ": " << motion.message;
    const std::vector<Eigen::Vector3d> ours = deskewPoints(f.raw, f.times, motion.velocity);
    const double raw_error = meanDistanceAfterFit(f.raw, f.deskewed);
    const double our_error = meanDistanceAfterFit(ours, f.deskewed);
    std::printf("newer_06 frame %d against frame %d's cloud: rigid fitness %.2f, continuous-time rmse %.3f m; mean "
                "distance to frame %d's reference: raw %.2f cm, ours %.2f cm after a rigid fit\n",
                i, map_frame, start.fitness, motion.rmse, i, 100.0 * raw_error, 100.0 * our_error);
    // Measured: frame 1 7.2 cm (1.0 cm with its own reference as the map), frame 2 6.6 cm (6.2 cm).
    // Issue 6's 2 cm is not met on either.
    EXPECT_LT(our_error, 0.09) << "frame " << i;
    EXPECT_LT(our_error, 0.25 * raw_error) << "frame " << i;
  }
}

}  // namespace
}  // namespace mapstation::odometry
