#include "mapstation/planning/polygonization.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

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

Polygonization polygonize(const Mask& region, double tolerance_cells) {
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
  cv::Mat raster(region.height, region.width, CV_8U, cv::Scalar(0));
  // RETR_CCOMP: top-level contours are outer boundaries, their children the holes.
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;
    PolygonWithHoles poly;
    poly.outer = toPoints(simplified[i]);
    cv::fillPoly(raster, std::vector<std::vector<cv::Point>>{simplified[i]}, cv::Scalar(255));
    for (int c = hierarchy[i][2]; c >= 0; c = hierarchy[c][0]) poly.holes.push_back(toPoints(simplified[c]));
    out.polygons.push_back(std::move(poly));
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
  cv::Mat outside(shape.height, shape.width, CV_8U);
  for (int y = 0; y < shape.height; ++y)
    for (int x = 0; x < shape.width; ++x) outside.at<std::uint8_t>(y, x) = shape.on(x, y) ? 0 : 255;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(outside, labels, stats, centroids, 4, CV_32S);
  std::vector<char> fill(n, 0);
  std::size_t filled = 0;
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const bool border = x == 0 || y == 0 || x + w == shape.width || y + h == shape.height;
    if (!border && static_cast<std::size_t>(stats.at<int>(i, cv::CC_STAT_AREA)) <= max_cells) fill[i] = 1, ++filled;
  }
  if (filled == 0) return 0;
  for (int y = 0; y < shape.height; ++y)
    for (int x = 0; x < shape.width; ++x)
      if (fill[labels.at<int>(y, x)]) shape.at(x, y) = 1;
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
