// The loop workbench's move / rotate handle (#18) as math: which part is under a pixel and how a
// drag of it changes the nudge, for top, oblique, low and turned cameras. No GL.
#include <gtest/gtest.h>

#include <cmath>

#include "mapstation/gui/loop_workbench.hpp"
#include "mapstation/gui/loop_workbench_gizmo.hpp"

namespace mapstation::gui {
namespace {

constexpr int kW = 1280, kH = 720;

GizmoScreen screenOf(const OrbitCamera& camera) { return {camera.viewProjection(kW, kH), kW, kH}; }

Eigen::Vector2f pixelOf(const GizmoScreen& s, const Eigen::Vector3f& p) {
  Eigen::Vector2f px;
  EXPECT_TRUE(projectToPixel(s, p, px));
  return px;
}

OrbitCamera topCamera(const Eigen::Vector3f& target) {
  OrbitCamera c;
  c.target = target;
  c.distance = 20.f;
  c.topView();
  return c;
}

OrbitCamera obliqueCamera(const Eigen::Vector3f& target, float yaw, float pitch) {
  OrbitCamera c;
  c.target = target;
  c.distance = 15.f;
  c.yaw = yaw;
  c.pitch = pitch;
  return c;
}

// The target scan turned 30 degrees about z and a little about x: the handle's axes are its own.
Eigen::Matrix3f turnedAxes() {
  return (Eigen::AngleAxisf(0.52f, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(0.05f, Eigen::Vector3f::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3f ringAt(const GizmoFrame& f, float angle) {
  return f.centre + kGizmoRingScale * f.arrow_length * (std::cos(angle) * f.axes.col(0) + std::sin(angle) * f.axes.col(1));
}

TEST(WorkbenchGizmo, HitsEachPartFromTheTopAndNothingAway) {
  const Eigen::Vector3f centre(3.f, -2.f, 0.5f);
  const OrbitCamera camera = topCamera(centre);
  const GizmoScreen s = screenOf(camera);
  const GizmoFrame f = makeGizmoFrame(centre, turnedAxes(), camera);
  const float L = f.arrow_length;
  EXPECT_EQ(hitGizmo(f, s, pixelOf(s, centre + 0.6f * L * f.axes.col(0))), GizmoPart::AxisX);
  EXPECT_EQ(hitGizmo(f, s, pixelOf(s, centre + 0.6f * L * f.axes.col(1))), GizmoPart::AxisY);
  EXPECT_EQ(hitGizmo(f, s, pixelOf(s, ringAt(f, 2.3f))), GizmoPart::YawRing);
  // A few pixels off the arrow still hits it; halfway between the arrows and the ring nothing.
  const Eigen::Vector2f mid = pixelOf(s, centre + 0.6f * L * f.axes.col(1));
  EXPECT_EQ(hitGizmo(f, s, mid + Eigen::Vector2f(5.f, 0.f)), GizmoPart::AxisY);
  EXPECT_EQ(hitGizmo(f, s, pixelOf(s, centre + 0.7f * L * (f.axes.col(0) + f.axes.col(1)).normalized())), GizmoPart::None);
  EXPECT_EQ(hitGizmo(f, s, pixelOf(s, centre) + Eigen::Vector2f(300.f, 200.f)), GizmoPart::None);
  // From the top the z arrow points at the eye: no target even at its tip.
  const Eigen::Vector2f tip = pixelOf(s, centre + L * f.axes.col(2));
  EXPECT_LT((tip - pixelOf(s, centre)).norm(), 12.f);
  EXPECT_NE(hitGizmo(f, s, tip), GizmoPart::AxisZ);
}

TEST(WorkbenchGizmo, TheHandleKeepsItsSizeOnTheScreen) {
  const Eigen::Vector3f centre(1.f, 1.f, 0.f);
  std::vector<float> pixels;
  for (const float distance : {5.f, 20.f, 80.f}) {
    OrbitCamera c = obliqueCamera(centre, -2.2f, 0.6f);
    c.distance = distance;
    const GizmoScreen s = screenOf(c);
    const GizmoFrame f = makeGizmoFrame(centre, Eigen::Matrix3f::Identity(), c);
    pixels.push_back((pixelOf(s, centre + f.arrow_length * Eigen::Vector3f::UnitZ()) - pixelOf(s, centre)).norm());
  }
  EXPECT_GT(pixels[0], 40.f);
  EXPECT_NEAR(pixels[1], pixels[0], 0.02f * pixels[0]);
  EXPECT_NEAR(pixels[2], pixels[0], 0.02f * pixels[0]);
}

// Drags arrow `i` (grabbed at 0.6 of its length) to the pixel of the point `metres` further along
// it: the nudge's component i changes by `metres`, the others not at all.
void expectAxisDrag(const OrbitCamera& camera, int i, float metres) {
  const Eigen::Vector3f centre(-4.f, 6.f, 1.f);
  const GizmoScreen s = screenOf(camera);
  const GizmoFrame f = makeGizmoFrame(centre, turnedAxes(), camera);
  const Eigen::Vector3f grabbed = centre + 0.6f * f.arrow_length * f.axes.col(i);
  const Eigen::Vector2f press = pixelOf(s, grabbed);
  const GizmoPart part = static_cast<GizmoPart>(static_cast<int>(GizmoPart::AxisX) + i);
  ASSERT_EQ(hitGizmo(f, s, press), part);
  const std::array<float, 4> start{0.1f, -0.2f, 0.3f, 4.f};
  const GizmoDrag drag = beginGizmoDrag(part, f, s, press, start);
  ASSERT_EQ(drag.part, part);
  const auto after = dragGizmo(drag, s, pixelOf(s, grabbed + metres * f.axes.col(i)));
  for (int k = 0; k < 4; ++k) {
    if (k == i) {
      EXPECT_NEAR(after[k], start[k] + metres, 0.01f * std::abs(metres) + 1e-3f) << "axis " << i;
    } else {
      EXPECT_EQ(after[k], start[k]) << "axis " << i << " changed component " << k;
    }
  }
  // The release where it was pressed: back to the start (offsets from the press, no drift).
  EXPECT_NEAR(dragGizmo(drag, s, press)[i], start[i], 1e-4f);
}

TEST(WorkbenchGizmo, AnArrowDragMovesAlongItsAxisOnly) {
  const Eigen::Vector3f centre(-4.f, 6.f, 1.f);
  expectAxisDrag(topCamera(centre), 0, 1.5f);
  expectAxisDrag(topCamera(centre), 1, -0.8f);
  for (const float yaw : {-2.2f, 0.3f, 1.9f, 3.0f}) {
    for (const float pitch : {0.25f, 0.6f, 1.1f}) {
      SCOPED_TRACE(testing::Message() << "yaw " << yaw << " pitch " << pitch);
      const OrbitCamera c = obliqueCamera(centre, yaw, pitch);
      expectAxisDrag(c, 0, 0.7f);
      expectAxisDrag(c, 1, -0.4f);
      expectAxisDrag(c, 2, 0.5f);
    }
  }
  OrbitCamera ortho = obliqueCamera(centre, 0.8f, 0.5f);
  ortho.orthographic = true;
  expectAxisDrag(ortho, 2, -1.2f);
}

TEST(WorkbenchGizmo, TheRingTurnsTheYawOnlyByTheAngleDragged) {
  const Eigen::Vector3f centre(2.f, 2.f, 0.f);
  for (const OrbitCamera& camera : {topCamera(centre), obliqueCamera(centre, -2.2f, 0.7f), obliqueCamera(centre, 1.0f, 1.2f)}) {
    const GizmoScreen s = screenOf(camera);
    const GizmoFrame f = makeGizmoFrame(centre, turnedAxes(), camera);
    const Eigen::Vector2f press = pixelOf(s, ringAt(f, 0.4f));
    ASSERT_EQ(hitGizmo(f, s, press), GizmoPart::YawRing);
    const std::array<float, 4> start{0.5f, 0.f, -0.1f, 10.f};
    const GizmoDrag drag = beginGizmoDrag(GizmoPart::YawRing, f, s, press, start);
    EXPECT_FALSE(drag.ring_edge_on);
    const auto after = dragGizmo(drag, s, pixelOf(s, ringAt(f, 0.4f + 0.5f)));  // 28.6 degrees on
    EXPECT_NEAR(after[3], 10.f + 28.648f, 0.05f);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(after[k], start[k]);
    // Past 180 degrees the yaw wraps, as the panel's field reads.
    GizmoDrag near_end = drag;
    near_end.start_nudge[3] = 170.f;
    EXPECT_NEAR(dragGizmo(near_end, s, pixelOf(s, ringAt(f, 0.9f)))[3], -161.35f, 0.05f);
  }
}

TEST(WorkbenchGizmo, ARingSeenEdgeOnFollowsItsTangent) {
  const Eigen::Vector3f centre(0.f, 0.f, 0.f);
  const OrbitCamera camera = obliqueCamera(centre, -1.2f, 0.08f);  // just above the ring's plane
  const GizmoScreen s = screenOf(camera);
  const GizmoFrame f = makeGizmoFrame(centre, Eigen::Matrix3f::Identity(), camera);
  // Near the front of the ring, off the arrows: a few pixels below the centre line.
  float best = 1e9f, grab = 0.f;
  for (int k = 0; k < 360; ++k) {
    const float a = static_cast<float>(k) * static_cast<float>(M_PI) / 180.f;
    const Eigen::Vector2f p = pixelOf(s, ringAt(f, a));
    const float dx = std::abs(p.x() - pixelOf(s, centre).x());
    // The front half is the one nearer the eye.
    if ((ringAt(f, a) - camera.eye()).norm() < (centre - camera.eye()).norm() && dx > 25.f && dx < best) best = dx, grab = a;
  }
  const Eigen::Vector2f press = pixelOf(s, ringAt(f, grab));
  ASSERT_EQ(hitGizmo(f, s, press), GizmoPart::YawRing);
  const GizmoDrag drag = beginGizmoDrag(GizmoPart::YawRing, f, s, press, {0.f, 0.f, 0.f, 0.f});
  EXPECT_TRUE(drag.ring_edge_on);
  // Dragged along the ring's own motion for +10 degrees: about +10 degrees, the rest unchanged.
  const Eigen::Vector2f to = pixelOf(s, ringAt(f, grab + 0.1745f));
  const auto after = dragGizmo(drag, s, to);
  EXPECT_NEAR(after[3], 10.f, 1.5f);
  EXPECT_EQ(after[0], 0.f);
  EXPECT_EQ(after[1], 0.f);
  EXPECT_EQ(after[2], 0.f);
}

TEST(WorkbenchGizmo, TheLitPartIsDrawnInTheHighlightAndTheRestInItsColours) {
  const GizmoFrame f = makeGizmoFrame(Eigen::Vector3f(1.f, 2.f, 3.f), Eigen::Matrix3f::Identity(), topCamera({1.f, 2.f, 3.f}));
  auto count = [](const LineLayer& l, const Rgba& c) {
    return std::count_if(l.vertices.begin(), l.vertices.end(), [&](const LineVertex& v) { return v.color == c; });
  };
  const auto plain = gizmoLayers(f, GizmoPart::None, 100, 7);
  ASSERT_EQ(plain.size(), 4u);  // outline, lines, lit lines, markers
  for (const auto& l : plain) {
    EXPECT_TRUE(l.on_top);
    EXPECT_EQ(l.revision, 7u);
  }
  EXPECT_EQ(plain[0].vertices.size(), plain[1].vertices.size()) << "every line outlined";
  EXPECT_EQ(count(plain[0], gizmo_color::kOutline), static_cast<long>(plain[0].vertices.size()));
  EXPECT_GT(plain[0].width, plain[1].width);
  EXPECT_TRUE(plain[2].vertices.empty());
  EXPECT_GT(count(plain[1], gizmo_color::kAxisX), 0);
  EXPECT_GT(count(plain[1], gizmo_color::kYawRing), 100);
  EXPECT_EQ(count(plain[1], gizmo_color::kHighlight), 0);
  const auto lit = gizmoLayers(f, GizmoPart::YawRing, 100, 8);
  EXPECT_EQ(count(lit[1], gizmo_color::kYawRing), 0);
  EXPECT_EQ(count(lit[2], gizmo_color::kHighlight), count(plain[1], gizmo_color::kYawRing));
  EXPECT_EQ(count(lit[1], gizmo_color::kAxisX), count(plain[1], gizmo_color::kAxisX));
  EXPECT_EQ(lit[0].vertices.size(), plain[0].vertices.size());
  // Every vertex lies within the ring's radius of the centre.
  for (const auto& l : plain) {
    for (const auto& v : l.vertices) EXPECT_LE((v.position - f.centre).norm(), kGizmoRingScale * f.arrow_length * 1.001f);
  }
}

// The yaw nudge turns the source about its centre: that point stays where the translation puts
// it, and every other point turns about it by the yaw.
TEST(WorkbenchGizmo, TheYawNudgeTurnsTheSourceAboutItsCentre) {
  session::Pose3 m = session::Pose3::Identity();
  m.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  m.translation() = Eigen::Vector3d(2.0, -1.0, 0.3);
  const std::array<float, 3> pivot{6.f, 1.f, -0.5f};  // ahead of the sensor, as a forward LiDAR's points
  const Eigen::Vector3d c(6.0, 1.0, -0.5), other(9.0, -2.0, 1.0);
  const session::Pose3 turned = nudgedMeasurement(m, {0.f, 0.f, 0.f, 30.f}, pivot);
  EXPECT_TRUE((turned * c).isApprox(m * c, 1e-9)) << "the centre stays";
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE((turned * other).isApprox(m * c + rz * (m * other - m * c), 1e-6));  // the yaw is a float
  const session::Pose3 moved = nudgedMeasurement(m, {0.5f, -0.25f, 0.125f, 30.f}, pivot);
  EXPECT_TRUE((moved * c).isApprox(m * c + Eigen::Vector3d(0.5, -0.25, 0.125), 1e-6));
  // Without a pivot: about the source's origin, as before.
  EXPECT_TRUE(nudgedMeasurement(m, {0.f, 0.f, 0.f, 30.f}).translation().isApprox(m.translation(), 1e-12));
}

}  // namespace
}  // namespace mapstation::gui
