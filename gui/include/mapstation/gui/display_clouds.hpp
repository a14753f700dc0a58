#pragma once
// The display copies of the scans: read from disk, voxel-downsampled (or kept at full
// resolution for screenshots) and shuffled, so the renderer's budget can draw any prefix as a
// uniform sample. Loading is plain I/O and runs on a worker thread; the cache is thread-safe and
// the UI thread reads whatever has arrived.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mapstation/geometry/point_cloud.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/pipeline/progress.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct DisplayCloudOptions {
  // Edge of the display voxel in metres; 0 keeps every point (screenshots). 10 cm keeps a garage
  // readable at about a tenth of the points.
  double voxel_size = 0.10;
  std::uint32_t shuffle_seed = 1;  // the same seed draws the same sample
  // Empty when valid, else which field is wrong.
  std::string validate() const;
};

// Voxel-downsampled (when voxel_size > 0) and shuffled copy of a cloud, in its own frame.
std::shared_ptr<const DisplayPoints> makeDisplayPoints(const geometry::PointCloud& cloud,
                                                       const DisplayCloudOptions& options);

class DisplayCloudCache {
 public:
  std::shared_ptr<const DisplayPoints> get(session::ScanId id) const;
  // Bumped at every change, so a view rebuilds its layers only when something arrived.
  std::uint64_t generation() const;
  std::size_t size() const;
  void put(session::ScanId id, std::shared_ptr<const DisplayPoints> points);
  void clear();
  // Problems met while loading ("scans/x.pcd: ..."), one per scan that could not be read.
  std::vector<std::string> errors() const;

  // Reads every scan of `snapshot` that is not cached yet (reporting progress, stopping by
  // throwing pipeline::Cancelled). A scan that cannot be read is recorded in errors() and
  // skipped, so one bad file never hides the rest of the map. Safe on a worker thread.
  void loadMissing(const session::Session& snapshot, const DisplayCloudOptions& options,
                   pipeline::Progress& progress);

 private:
  mutable std::mutex mutex_;
  std::map<session::ScanId, std::shared_ptr<const DisplayPoints>> clouds_;
  std::vector<std::string> errors_;
  std::uint64_t generation_ = 0;
};

}  // namespace mapstation::gui
