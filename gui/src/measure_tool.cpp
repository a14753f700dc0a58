#include "mapstation/gui/measure_tool.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "mapstation/gui/pick_id.hpp"

namespace mapstation::gui {

void MeasureState::clear() {
  points.clear();
  note.clear();
}

void setMeasureActive(MeasureState& measure, bool active) {
  if (!active) {
    measure.clear();
    measure.drawn = DrawnPoints();  // drops the frame's layers (and their point data references)
  }
  measure.active = active;
}

std::optional<Measurement> measurement(const MeasureState& measure) {
  if (measure.points.size() < 2) return std::nullopt;
  const Eigen::Vector3d d = measure.points[1].world - measure.points[0].world;
  Measurement m;
  m.distance = d.norm();
  m.horizontal = d.head<2>().norm();
  m.height = d.z();
  return m;
}

std::string formatPoint(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "x %.3f  y %.3f  z %.3f m", p.x(), p.y(), p.z());
  return text;
}

std::string formatMeasurement(const Measurement& m) {
  char text[128];
  std::snprintf(text, sizeof text, "%.3f m (horizontal %.3f m, height %+.3f m)", m.distance, m.horizontal, m.height);
  return text;
}

std::string measureClick(MeasureState& measure, const session::Session& session, const Eigen::Vector2f& cursor) {
  const auto pick = pickDrawnPoint(measure.drawn, cursor, measure.pick);
  if (!pick) {
    char text[96];
    std::snprintf(text, sizeof text, "no map point drawn within %.0f px of the cursor", measure.pick.radius_px);
    measure.note = text;
    return {};
  }
  if (measure.points.size() >= 2) measure.points.clear();  // a third click starts a new measurement
  MeasuredPoint p;
  p.world = pick->world.cast<double>();
  p.local = pick->local.cast<double>();
  const Pick owner = decodePick(pick->pick_id);
  if (owner.kind == PickKind::Scan) p.scan = owner.id;
  measure.points.push_back(p);
  measure.pose_revision = session.revisions.poses;
  measure.note.clear();
  std::string line = "measure: point " + std::to_string(measure.points.size()) + " at " + formatPoint(p.world);
  if (p.scan) line += " (scan " + std::to_string(*p.scan) + ")";
  if (const auto m = measurement(measure)) line += "; distance " + formatMeasurement(*m);
  return line;
}

void followScanPoses(MeasureState& measure, const session::Session& session) {
  if (measure.points.empty() || measure.pose_revision == session.revisions.poses) return;
  for (auto& p : measure.points) {
    if (!p.scan) continue;
    const session::Scan* scan = session.findScan(*p.scan);
    const auto pose = scan ? scan->bestPose() : std::nullopt;
    if (pose) p.world = *pose * p.local;
  }
  measure.pose_revision = session.revisions.poses;
}

const Scene& withMeasureOverlay(const Scene& scene, MeasureState& measure) {
  if (!measure.active || measure.points.empty()) return scene;
  Scene& out = measure.overlay_scene;
  out = scene;
  // The revision moves with the points (the renderer uploads a layer again only then).
  std::uint64_t hash = 1469598103934665603ull;
  for (const auto& p : measure.points) {
    for (int k = 0; k < 3; ++k) {
      const float v = static_cast<float>(p.world[k]);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      hash = (hash ^ bits) * 1099511628211ull;
    }
  }
  hash ^= measure.points.size();
  auto layer = [&](std::uint64_t key, Primitive primitive, float width) {
    LineLayer l;
    l.key = key;
    l.revision = hash;
    l.primitive = primitive;
    l.width = width;
    l.on_top = true;  // never hidden behind the points they mark
    return l;
  };
  if (measure.points.size() == 2) {
    // A yellow line over a wider black one: it reads on every point colour.
    LineLayer outline = layer(kMeasureLineOutlineKey, Primitive::Lines, 5.f);
    LineLayer line = layer(kMeasureLineKey, Primitive::Lines, 3.f);
    for (const auto& p : measure.points) {
      outline.vertices.push_back({p.world.cast<float>(), measure_palette::kRing, 0});
      line.vertices.push_back({p.world.cast<float>(), measure_palette::kLine, 0});
    }
    out.lines.push_back(std::move(outline));
    out.lines.push_back(std::move(line));
  }
  LineLayer ring = layer(kMeasureRingKey, Primitive::Points, 13.f);
  LineLayer marker = layer(kMeasureMarkerKey, Primitive::Points, 9.f);
  for (const auto& p : measure.points) {
    ring.vertices.push_back({p.world.cast<float>(), measure_palette::kRing, 0});
    marker.vertices.push_back({p.world.cast<float>(), measure_palette::kMarker, 0});
  }
  out.lines.push_back(std::move(ring));
  out.lines.push_back(std::move(marker));
  return out;
}

void noteDrawnForMeasure(MeasureState& measure, const Scene& scene, const OrbitCamera& camera, int width, int height,
                         std::size_t budget) {
  if (!measure.active) return;
  measure.drawn = drawnPointsOf(scene, camera, width, height, budget);
}

}  // namespace mapstation::gui
