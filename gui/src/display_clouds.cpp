#include "mapstation/gui/display_clouds.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/geometry/voxel_downsample.hpp"

namespace mapstation::gui {

std::string DisplayCloudOptions::validate() const {
  if (!std::isfinite(voxel_size) || voxel_size < 0.0) return "voxel_size must be finite and >= 0 (0 keeps every point)";
  return {};
}

std::shared_ptr<const DisplayPoints> makeDisplayPoints(const geometry::PointCloud& cloud,
                                                       const DisplayCloudOptions& options) {
  const std::string problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument("display cloud options: " + problem);
  const geometry::PointCloud reduced =
      options.voxel_size > 0.0 ? geometry::voxelDownsample(cloud, options.voxel_size) : geometry::PointCloud{};
  const geometry::PointCloud& source = options.voxel_size > 0.0 ? reduced : cloud;
  auto out = std::make_shared<DisplayPoints>();
  out->reserve(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d& p = source.points[i];
    out->emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                      source.hasIntensity() ? source.intensity[i] : 0.f);
  }
  std::mt19937 rng(options.shuffle_seed);
  std::shuffle(out->begin(), out->end(), rng);
  return out;
}

std::shared_ptr<const DisplayPoints> DisplayCloudCache::get(session::ScanId id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clouds_.find(id);
  return it == clouds_.end() ? nullptr : it->second;
}

std::uint64_t DisplayCloudCache::generation() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return generation_;
}

std::size_t DisplayCloudCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clouds_.size();
}

void DisplayCloudCache::put(session::ScanId id, std::shared_ptr<const DisplayPoints> points) {
  std::lock_guard<std::mutex> lock(mutex_);
  clouds_[id] = std::move(points);
  ++generation_;
}

void DisplayCloudCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  clouds_.clear();
  errors_.clear();
  ++generation_;
}

std::vector<std::string> DisplayCloudCache::errors() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return errors_;
}

void DisplayCloudCache::loadMissing(const session::Session& snapshot, const DisplayCloudOptions& options,
                                    pipeline::Progress& progress) {
  const std::size_t n = snapshot.scans.size();
  for (std::size_t i = 0; i < n; ++i) {
    pipeline::throwIfCancelled(progress);
    const session::Scan& scan = snapshot.scans[i];
    if (get(scan.id)) continue;
    progress.report(static_cast<double>(i) / static_cast<double>(std::max<std::size_t>(n, 1)),
                    "reading scan " + std::to_string(i + 1) + " of " + std::to_string(n));
    try {
      put(scan.id, makeDisplayPoints(io::readPointCloud(snapshot.resolve(scan.file)), options));
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      errors_.push_back(e.what());
    }
  }
  progress.report(1.0, "scans loaded");
}

}  // namespace mapstation::gui
