#include "mapstation/mapping/grid_render.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mapstation/io/error.hpp"
#include "mapstation/io/png_writer.hpp"
#include "mapstation/mapping/grid_edits.hpp"

namespace mapstation::mapping {

using geometry::Occupancy;

void writeGridPng(const std::filesystem::path& file, const GridLayers& layers, const GridRenderOptions& options) {
  const geometry::OccupancyGrid& g = layers.grid;
  if (g.width <= 0 || g.height <= 0) io::fail(file, "cannot render an empty grid");
  const int s = std::max(1, options.scale);
  cv::Mat image(g.height * s, g.width * s, CV_8UC3);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Occupancy v = g.at(x, y);
      cv::Vec3b colour = v == Occupancy::Occupied ? cv::Vec3b(0, 0, 0)
                         : v == Occupancy::Free   ? cv::Vec3b(255, 255, 255)
                                                  : cv::Vec3b(205, 205, 205);
      if (layers.nogo.isNoGo(x, y)) colour = cv::Vec3b(colour[0] / 2, colour[1] / 2, 128 + colour[2] / 2);  // BGR
      image(cv::Rect(x * s, (g.height - 1 - y) * s, s, s)).setTo(colour);
    }
  }
  std::vector<cv::Point> points;
  for (const Eigen::Vector2d& p : options.path) {
    // Pixel of a map point: through the cell it falls in, at sub-cell precision.
    const Eigen::Vector2i cell = cellOf(g, p);
    const Eigen::Vector2d offset = (p - cellCenter(g, cell.x(), cell.y())) / g.resolution;
    points.emplace_back(static_cast<int>((cell.x() + 0.5 + offset.x()) * s),
                        static_cast<int>((g.height - 1 - cell.y() + 0.5 - offset.y()) * s));
  }
  if (points.size() >= 2) cv::polylines(image, points, false, cv::Scalar(220, 80, 0), std::max(1, s), cv::LINE_AA);
  io::writePng(file, image.cols, image.rows, 3, std::vector<std::uint8_t>(image.datastart, image.dataend),
               io::ChannelOrder::Bgr);
}

}  // namespace mapstation::mapping
