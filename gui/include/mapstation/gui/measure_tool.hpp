#pragma once
// Measure (#18): a mode of the 3D view in which a click picks the map point drawn nearest the
// cursor (point_pick.hpp) and shows its world coordinates and scan; a second click shows the
// distance between the two (3D, horizontal, height), both marked in the view (markers, a line and
// a distance label). A third click starts a new measurement; Esc or leaving the mode clears.
// Display only: nothing here touches the session.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/gui/point_pick.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct MeasuredPoint {
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
  std::optional<session::ScanId> scan;            // the scan the point belongs to (its layer's pick)
  Eigen::Vector3d local = Eigen::Vector3d::Zero();  // in the scan's frame: the marker follows a pose change
};

struct Measurement {
  double distance = 0.0;    // 3D, metres
  double horizontal = 0.0;  // in the xy plane
  double height = 0.0;      // second minus first, z
};

// Marker and line colours of the measurement (bright yellow in a black ring, apart from the
// trajectory's white and the selection's magenta and cyan).
namespace measure_palette {
constexpr Rgba kMarker = {255, 235, 0, 255};
constexpr Rgba kRing = {0, 0, 0, 255};
constexpr Rgba kLine = {255, 235, 0, 255};
}  // namespace measure_palette

// Line layer keys of the overlay, apart from the session scene's (1-7, 20-23) and the grid editor's.
constexpr std::uint64_t kMeasureLineKey = 0x4d45000001ull, kMeasureRingKey = 0x4d45000002ull,
                        kMeasureMarkerKey = 0x4d45000003ull, kMeasureLineOutlineKey = 0x4d45000004ull;

struct MeasureState {
  bool active = false;
  std::vector<MeasuredPoint> points;  // 0, 1 or 2
  PointPickOptions pick;
  // The last frame drawn while measuring: the click is picked against the picture on the screen.
  DrawnPoints drawn;
  std::uint64_t pose_revision = 0;  // of the session when the points' world positions were last set
  std::string note;                 // the last click's outcome ("no map point within 6 px")
  Scene overlay_scene;              // the frame's scene with the markers (withMeasureOverlay)

  void clear();  // the points and the note (the mode stays)
};

void setMeasureActive(MeasureState& measure, bool active);  // leaving clears
std::optional<Measurement> measurement(const MeasureState& measure);

// A click at framebuffer pixel `cursor` in measure mode: picks among the points drawn in the last
// frame, records the point (a third click starts again) and returns the log line ("" when
// nothing was picked; measure.note says why).
std::string measureClick(MeasureState& measure, const session::Session& session, const Eigen::Vector2f& cursor);

// After a pose change (undo, a pose-graph result) the points move with their scans.
void followScanPoses(MeasureState& measure, const session::Session& session);

// The scene as drawn this frame plus the measurement's markers and line (the scene itself when
// there is nothing to mark). The copy lives in `measure` until the next call.
const Scene& withMeasureOverlay(const Scene& scene, MeasureState& measure);

// Remembers what the frame drew (only while measuring).
void noteDrawnForMeasure(MeasureState& measure, const Scene& scene, const OrbitCamera& camera, int width, int height,
                         std::size_t budget);

// "x 1.234  y -5.000  z 0.250 m" and the like, shared by the window, the label and the log.
std::string formatPoint(const Eigen::Vector3d& p);
std::string formatMeasurement(const Measurement& m);

}  // namespace mapstation::gui
