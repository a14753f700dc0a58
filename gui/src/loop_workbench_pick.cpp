#include "mapstation/gui/loop_workbench_pick.hpp"

#include <algorithm>
#include <limits>

namespace mapstation::gui {

Pick nearestScanOnTrajectory(const session::Session& session, const OrbitCamera& camera, int width, int height,
                             const Pick& pick, float px, float py) {
  if (pick.kind != PickKind::Vertex) return pick;
  const auto& scans = session.scans;
  const auto it = std::find_if(scans.begin(), scans.end(), [&](const session::Scan& s) { return s.id == pick.id; });
  if (it == scans.end()) return pick;
  const auto index = static_cast<std::size_t>(it - scans.begin());
  const Eigen::Matrix4f vp = camera.viewProjection(std::max(1, width), std::max(1, height));
  Pick best = pick;
  float best_d2 = std::numeric_limits<float>::infinity();
  // The neighbours along the trajectory: the next scan with a pose each way.
  std::vector<std::size_t> candidates{index};
  for (std::size_t i = index; i-- > 0;) {
    if (scans[i].bestPose()) {
      candidates.push_back(i);
      break;
    }
  }
  for (std::size_t i = index + 1; i < scans.size(); ++i) {
    if (scans[i].bestPose()) {
      candidates.push_back(i);
      break;
    }
  }
  for (const std::size_t i : candidates) {
    const auto pose = scans[i].bestPose();
    if (!pose) continue;
    const Eigen::Vector4f clip = vp * pose->translation().cast<float>().homogeneous();
    if (clip.w() <= 0.f) continue;  // behind the camera
    const float x = (clip.x() / clip.w() + 1.f) * 0.5f * static_cast<float>(width);
    const float y = (1.f - clip.y() / clip.w()) * 0.5f * static_cast<float>(height);
    const float d2 = (x - px) * (x - px) + (y - py) * (y - py);
    if (d2 < best_d2) {
      best_d2 = d2;
      best.id = scans[i].id;
    }
  }
  return best;
}

}  // namespace mapstation::gui
