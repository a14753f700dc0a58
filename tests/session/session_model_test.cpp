// The model helpers: enum names as stored, pose-set access, look-ups by id, paths.
#include <gtest/gtest.h>

#include "mapstation/session/session.hpp"
#include "session_fixtures.hpp"

namespace mapstation::session {
namespace {

TEST(SessionModel, EnumNamesRoundTrip) {
  for (PoseSet set : kAllPoseSets) EXPECT_EQ(poseSetFromName(poseSetName(set)), set);
  EXPECT_STREQ(poseSetName(PoseSet::Optimized), "optimized");
  EXPECT_FALSE(poseSetFromName("Optimized").has_value());  // names are exact
  for (LoopStatus st : {LoopStatus::Proposed, LoopStatus::Accepted, LoopStatus::Rejected}) {
    EXPECT_EQ(loopStatusFromName(loopStatusName(st)), st);
  }
  EXPECT_EQ(loopOriginFromName("manual"), LoopOrigin::Manual);
  EXPECT_FALSE(loopOriginFromName("human").has_value());
}

TEST(SessionModel, BestPoseTakesTheMostProcessedSet) {
  Scan scan;
  EXPECT_FALSE(scan.bestPose().has_value());
  scan.initial = test::samplePose(0.1, 1.0);
  EXPECT_EQ(scan.bestPose()->matrix(), scan.initial->matrix());
  scan.optimized = test::samplePose(0.2, 2.0);
  EXPECT_EQ(scan.bestPose()->matrix(), scan.optimized->matrix());
  scan.odometry = test::samplePose(0.3, 3.0);  // less processed than optimized
  EXPECT_EQ(scan.bestPose()->matrix(), scan.optimized->matrix());
  scan.refined = test::samplePose(0.4, 4.0);
  EXPECT_EQ(scan.bestPose()->matrix(), scan.refined->matrix());
  scan.pose(PoseSet::Refined).reset();
  EXPECT_FALSE(scan.refined.has_value());
}

TEST(SessionModel, FindsByIdAndCountsAndNextIds) {
  Session s = test::fullSession();
  ASSERT_NE(s.findScan(12), nullptr);
  EXPECT_EQ(s.findScan(12)->file, "scans/scan2.pcd");
  EXPECT_EQ(s.findScan(0), nullptr);
  EXPECT_EQ(s.findLoop(7)->method, "ndt");
  EXPECT_EQ(s.findLoop(4), nullptr);
  EXPECT_EQ(s.nextScanId(), 14);
  EXPECT_EQ(s.nextLoopId(), 9);
  EXPECT_EQ(Session{}.nextScanId(), 0);
  EXPECT_EQ(s.countLoops(LoopStatus::Accepted), 1u);
  EXPECT_EQ(s.countLoops(LoopStatus::Rejected), 1u);
  EXPECT_EQ(s.countLoops(LoopStatus::Proposed), 1u);
}

TEST(SessionModel, ResolvesAndRelativizesPaths) {
  Session s;
  EXPECT_EQ(s.resolve("a/b.pcd"), "a/b.pcd");  // no folder yet
  s.folder = "/data/run1/session";
  EXPECT_EQ(s.resolve("../scans/b.pcd"), "/data/run1/session/../scans/b.pcd");
  EXPECT_EQ(s.resolve("/abs/c.pcd"), "/abs/c.pcd");
  EXPECT_EQ(pathRelativeTo("/data/run1/scans/b.pcd", "/data/run1/session"), "../scans/b.pcd");
  EXPECT_EQ(pathRelativeTo("/data/run1/session/imu.csv", "/data/run1/session/"), "imu.csv");
  EXPECT_EQ(pathRelativeTo("/data/./run1/x/../y.pcd", "/data/run1"), "y.pcd");
}

}  // namespace
}  // namespace mapstation::session
