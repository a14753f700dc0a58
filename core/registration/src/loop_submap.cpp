#include "loop_submap.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mapstation/registration/preprocessing.hpp"

namespace mapstation::registration::detail {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

std::vector<std::size_t> submapMembers(std::size_t target, const std::vector<TrackPosition>& track,
                                       const SubmapOptions& options) {
  const TrackPosition& t = track.at(target);
  const auto member = [&](std::size_t i) {
    const TrackPosition& p = track[i];
    if (std::abs(p.path - t.path) > options.path_metres) return false;
    return !(std::isfinite(p.time) && std::isfinite(t.time)) || std::abs(p.time - t.time) <= options.seconds;
  };
  // Neighbours are contiguous along the sequence (path length only grows).
  std::size_t first = target, last = target;
  while (first > 0 && member(first - 1)) --first;
  while (last + 1 < track.size() && member(last + 1)) ++last;
  const std::size_t count = last - first + 1;
  if (options.max_scans <= 1) return {target};
  if (count <= options.max_scans) {
    std::vector<std::size_t> all;
    for (std::size_t i = first; i <= last; ++i) all.push_back(i);
    return all;
  }
  // Evenly spread, the ends of the window included, then the target itself if missed.
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < options.max_scans; ++k) {
    out.push_back(first + static_cast<std::size_t>(std::llround(static_cast<double>(k) * static_cast<double>(count - 1) /
                                                                static_cast<double>(options.max_scans - 1))));
  }
  if (!std::binary_search(out.begin(), out.end(), target)) {
    auto nearest = std::min_element(out.begin(), out.end(), [&](std::size_t a, std::size_t b) {
      return (a > target ? a - target : target - a) < (b > target ? b - target : target - b);
    });
    *nearest = target;
    std::sort(out.begin(), out.end());
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

LoopClouds::LoopClouds(Loader load, const RegistrationOptions& registration, SubmapOptions submap,
                       const std::vector<geometry::Pose3>& poses, const std::vector<TrackPosition>& track)
    : load_(std::move(load)), registration_(registration), submap_options_(submap), poses_(poses), track_(track) {}

namespace {
template <typename Cache>
void dropOldest(Cache& cache, std::map<std::size_t, std::uint64_t>& use, std::size_t limit) {
  if (cache.size() <= limit) return;
  std::vector<std::pair<std::uint64_t, std::size_t>> by_age;
  for (const auto& [index, when] : use) by_age.push_back({when, index});
  std::sort(by_age.begin(), by_age.end());
  for (std::size_t k = 0; k < by_age.size() && cache.size() > limit; ++k) {
    cache.erase(by_age[k].second);
    use.erase(by_age[k].second);
  }
}
}  // namespace

void LoopClouds::trim(std::size_t max_scans, std::size_t max_submaps) {
  dropOldest(scans_, scan_use_, max_scans);
  dropOldest(submaps_, submap_use_, max_submaps);
}

const LoopClouds::Scan& LoopClouds::scan(std::size_t i) {
  scan_use_[i] = ++clock_;
  auto it = scans_.find(i);
  if (it != scans_.end()) return it->second;
  const auto start = Clock::now();
  const std::vector<Eigen::Vector3d> raw = load_(i);
  Scan s;
  s.source = preprocessForRegistration(raw, registration_);
  s.target = registration_.method == RegistrationMethod::Ndt ? preprocessTargetForRegistration(raw, registration_) : s.source;
  loading_seconds += secondsSince(start);
  ++scans_read;
  return scans_.emplace(i, std::move(s)).first->second;
}

const std::vector<Eigen::Vector3d>& LoopClouds::source(std::size_t i) { return scan(i).source; }

const LoopClouds::Submap& LoopClouds::submap(std::size_t i) {
  submap_use_[i] = ++clock_;
  auto it = submaps_.find(i);
  if (it != submaps_.end()) return it->second;
  const std::vector<std::size_t> members = submapMembers(i, track_, submap_options_);
  Submap m;
  m.members = members.size();
  if (members.size() == 1) {
    m.points = scan(i).source;
    m.target = scan(i).target;
  } else {
    std::vector<Eigen::Vector3d> points, target;
    for (const std::size_t k : members) {
      const Scan& s = scan(k);
      const auto start = Clock::now();
      // Into the target scan's frame by the current poses: T_i_k = T_world_i^-1 T_world_k.
      const geometry::Pose3 T = geometry::relativePose(poses_.at(i), poses_.at(k));
      for (const auto& p : s.source) points.push_back(T * p);
      if (registration_.method == RegistrationMethod::Ndt) {
        for (const auto& p : s.target) target.push_back(T * p);
      }
      submap_seconds += secondsSince(start);
    }
    const auto start = Clock::now();
    // Merged clouds are thinned again, so overlapping scans do not weigh the submap's middle.
    m.points = voxelDownsample(points, registration_.voxel_size, registration_.threads);
    m.target = registration_.method == RegistrationMethod::Ndt
                   ? voxelDownsample(target, std::min(registration_.voxel_size, registration_.ndt.target_voxel_size),
                                     registration_.threads)
                   : m.points;
    submap_seconds += secondsSince(start);
  }
  m.tree = std::make_unique<KdTree>(m.points);
  return submaps_.emplace(i, std::move(m)).first->second;
}

}  // namespace mapstation::registration::detail
