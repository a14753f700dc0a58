#include "mapstation/planning/uncovered_area.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace mapstation::planning {
namespace {

// Distance (cells, centre to centre, exact Euclidean) from every cell to the nearest cell of `m`.
cv::Mat distanceTo(const Mask& m) {
  cv::Mat outside(m.height, m.width, CV_8U);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) outside.at<std::uint8_t>(y, x) = m.on(x, y) ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(outside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return dist;
}

}  // namespace

UncoveredArea classifyUncovered(const ConfigurationSpace& cs, const Mask& covered, double cover_radius) {
  UncoveredArea out;
  const double cell_area = cs.resolution * cs.resolution;
  // The same reach as SweptDisc's stamp: centres within radius + half a cell.
  const double reach = cover_radius / cs.resolution + 0.5 + 1e-6;
  const cv::Mat to_reachable = distanceTo(cs.reachable);
  const bool any_cspace = cs.cspace_cells > 0;
  const cv::Mat to_cspace = any_cspace ? distanceTo(cs.cspace) : cv::Mat();
  for (int y = 0; y < cs.free.height; ++y) {
    for (int x = 0; x < cs.free.width; ++x) {
      if (!cs.free.on(x, y) || covered.on(x, y)) continue;
      if (cs.reachable.on(x, y)) {
        out.missed_reachable_m2 += cell_area;
      } else if (to_reachable.at<float>(y, x) <= reach) {
        out.missed_within_reach_m2 += cell_area;
      } else if (any_cspace && to_cspace.at<float>(y, x) <= reach) {
        out.disconnected_m2 += cell_area;
      } else {
        out.too_narrow_m2 += cell_area;
      }
    }
  }
  return out;
}

}  // namespace mapstation::planning
