#include "mapstation/planning/polygonization.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "grid_distance.hpp"

namespace mapstation::planning {
namespace {

std::vector<Eigen::Vector2d> toPoints(const std::vector<cv::Point>& c) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(c.size());
  for (const auto& p : c) out.emplace_back(p.x, p.y);
  return out;
}

double angularDistance(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}

}  // namespace

Polygonization polygonize(const Mask& region, double tolerance_cells, bool rasterize) {
  Polygonization out;
  cv::Mat m(region.height, region.width, CV_8U);
  for (int y = 0; y < region.height; ++y) {
    for (int x = 0; x < region.width; ++x) m.at<std::uint8_t>(y, x) = region.v[static_cast<std::size_t>(y) * region.width + x] ? 255 : 0;
  }
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(m, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<std::vector<cv::Point>> simplified(contours.size());
  for (std::size_t i = 0; i < contours.size(); ++i) {
    cv::approxPolyDP(contours[i], simplified[i], tolerance_cells, true);
    out.vertices += simplified[i].size();
  }
  // RETR_CCOMP: top-level contours are outer boundaries, their children the holes.
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;
    PolygonWithHoles poly;
    poly.outer = toPoints(simplified[i]);
    for (int c = hierarchy[i][2]; c >= 0; c = hierarchy[c][0]) poly.holes.push_back(toPoints(simplified[c]));
    out.polygons.push_back(std::move(poly));
  }
  if (!rasterize) return out;
  cv::Mat raster(region.height, region.width, CV_8U, cv::Scalar(0));
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] < 0) cv::fillPoly(raster, std::vector<std::vector<cv::Point>>{simplified[i]}, cv::Scalar(255));
  }
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] < 0) continue;
    // Holes are cut out without their boundary pixels, which belong to the free region.
    cv::fillPoly(raster, std::vector<std::vector<cv::Point>>{simplified[i]}, cv::Scalar(0));
    cv::polylines(raster, std::vector<std::vector<cv::Point>>{simplified[i]}, true, cv::Scalar(255));
  }
  out.simplified = Mask(region.width, region.height);
  for (int y = 0; y < region.height; ++y) {
    for (int x = 0; x < region.width; ++x) out.simplified.at(x, y) = raster.at<std::uint8_t>(y, x) != 0;
  }
  return out;
}

std::size_t fillSmallHoles(Mask& shape, std::size_t max_cells) {
  if (max_cells == 0 || shape.width == 0 || shape.height == 0) return 0;
  // The holes: 4-connected components of the cells outside the shape that do not touch the grid's
  // border (on the calling thread, grid_distance.hpp).
  Mask outside(shape.width, shape.height);
  for (std::size_t i = 0; i < shape.v.size(); ++i) outside.v[i] = shape.v[i] ? 0 : 1;
  const Components comps = components4(outside);
  std::vector<char> border(comps.area.size(), 0), fill(comps.area.size(), 0);
  const int w = shape.width, h = shape.height;
  for (int x = 0; x < w; ++x) border[comps.label[x]] = border[comps.label[static_cast<std::size_t>(h - 1) * w + x]] = 1;
  for (int y = 0; y < h; ++y) border[comps.label[static_cast<std::size_t>(y) * w]] = border[comps.label[static_cast<std::size_t>(y) * w + w - 1]] = 1;
  std::size_t filled = 0;
  for (std::size_t i = 1; i < comps.area.size(); ++i) {
    if (!border[i] && comps.area[i] <= max_cells) fill[i] = 1, ++filled;
  }
  if (filled == 0) return 0;
  for (std::size_t i = 0; i < shape.v.size(); ++i)
    if (fill[comps.label[i]]) shape.v[i] = 1;
  return filled;
}

std::vector<double> dominantDirections(const Polygonization& polygons, int max_directions) {
  std::vector<double> hist(180, 0.0);
  const auto add = [&](const std::vector<Eigen::Vector2d>& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d d = ring[(i + 1) % ring.size()] - ring[i];
      const double len = d.norm();
      if (len < 1e-9) continue;
      double a = std::atan2(d.y(), d.x());
      if (a < 0) a += M_PI;
      hist[static_cast<int>(std::floor(a * 180.0 / M_PI + 0.5)) % 180] += len;
    }
  };
  for (const auto& p : polygons.polygons) {
    add(p.outer);
    for (const auto& h : p.holes) add(h);
  }
  std::vector<double> smooth(180, 0.0);
  for (int i = 0; i < 180; ++i) {
    for (int k = -2; k <= 2; ++k) smooth[i] += hist[(i + k + 180) % 180] * (3 - std::abs(k));
  }
  std::vector<double> out;
  std::vector<int> order(180);
  for (int i = 0; i < 180; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return smooth[a] > smooth[b]; });
  const auto accept = [&](double a) {
    for (double b : out) {
      if (angularDistance(a, b) < 10.0 * M_PI / 180.0) return false;
    }
    return true;
  };
  for (int i : order) {
    if (static_cast<int>(out.size()) >= max_directions || smooth[i] <= 0.0) break;
    // Only local maxima count as directions.
    if (smooth[i] < smooth[(i + 1) % 180] || smooth[i] < smooth[(i + 179) % 180]) continue;
    const double a = i * M_PI / 180.0;
    if (!accept(a)) continue;
    out.push_back(a);
    if (out.size() == 1) {
      const double perp = std::fmod(a + M_PI / 2.0, M_PI);
      if (accept(perp)) out.push_back(perp);
    }
  }
  if (out.empty()) out = {0.0, M_PI / 2.0};
  if (static_cast<int>(out.size()) > max_directions) out.resize(max_directions);
  return out;
}

}  // namespace mapstation::planning
