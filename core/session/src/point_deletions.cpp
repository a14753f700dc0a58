// Crop edits: the removal volume test, the filtered scan reading and the Command (see
// point_deletions.hpp).
#include "mapstation/session/point_deletions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mapstation::session {

bool PointDeletion::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector4d q = projection * p.homogeneous();
  if (!(q.w() > 1e-12) || q.z() < depth_min || q.z() > depth_max) return false;
  if (ceiling && ceiling->dot(p.homogeneous()) > 0.0) return false;  // above the cut: never drawn
  const double u = q.x() / q.w(), v = q.y() / q.w();
  // Even-odd rule: a horizontal ray from (u, v) crosses the outline an odd number of times.
  bool inside = false;
  const std::size_t n = outline.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = outline[i];
    const Eigen::Vector2d& b = outline[j];
    if ((a.y() > v) != (b.y() > v) && u < (b.x() - a.x()) * (v - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
  }
  return inside;
}

bool PointDeletion::operator==(const PointDeletion& o) const {
  return scan == o.scan && projection == o.projection && outline == o.outline && depth_min == o.depth_min &&
         depth_max == o.depth_max && ceiling == o.ceiling;
}

std::string pointDeletionProblem(const PointDeletion& d) {
  if (!d.projection.allFinite()) return "the projection has NaN/Inf entries";
  if (d.outline.size() < 3) return "the outline needs at least 3 vertices, it has " + std::to_string(d.outline.size());
  for (const auto& v : d.outline) {
    if (!v.allFinite()) return "an outline vertex is NaN/Inf";
  }
  if (!std::isfinite(d.depth_min) || !std::isfinite(d.depth_max)) return "the depth span is NaN/Inf";
  if (d.depth_min > d.depth_max) return "the depth span is empty (depth_min > depth_max)";
  if (d.ceiling && !d.ceiling->allFinite()) return "the ceiling plane has NaN/Inf entries";
  if (d.ceiling && d.ceiling->head<3>().norm() < 1e-9) return "the ceiling plane has no normal";
  return {};
}

std::vector<const PointDeletion*> deletionsOf(const Session& session, ScanId scan) {
  std::vector<const PointDeletion*> out;
  for (const PointDeletion& d : session.point_deletions) {
    if (d.scan == scan) out.push_back(&d);
  }
  return out;
}

std::size_t removeDeletedPoints(const std::vector<const PointDeletion*>& deletions, geometry::PointCloud& cloud) {
  if (deletions.empty()) return 0;
  const auto deleted = [&](const Eigen::Vector3d& p) {
    return std::any_of(deletions.begin(), deletions.end(), [&](const PointDeletion* d) { return d->contains(p); });
  };
  // Compacted in place, every optional field moving with its point.
  std::size_t kept = 0;
  const std::size_t n = cloud.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (deleted(cloud.points[i])) continue;
    if (kept != i) {
      cloud.points[kept] = cloud.points[i];
      if (cloud.hasIntensity()) cloud.intensity[kept] = cloud.intensity[i];
      if (cloud.hasTime()) cloud.time[kept] = cloud.time[i];
      if (cloud.hasRgb()) cloud.rgb[kept] = cloud.rgb[i];
    }
    ++kept;
  }
  cloud.points.resize(kept);
  if (cloud.hasIntensity()) cloud.intensity.resize(kept);
  if (cloud.hasTime()) cloud.time.resize(kept);
  if (cloud.hasRgb()) cloud.rgb.resize(kept);
  return n - kept;
}

geometry::PointCloud readScanCloud(const Session& session, const Scan& scan, io::ReadReport* report, std::size_t* removed) {
  geometry::PointCloud cloud = io::readPointCloud(session.resolve(scan.file), report);
  const std::size_t n = removeDeletedPoints(deletionsOf(session, scan.id), cloud);
  if (removed) *removed = n;
  return cloud;
}

namespace {

class DeletePointsCommand : public Command {
 public:
  DeletePointsCommand(std::vector<PointDeletion> deletions, std::string label)
      : deletions_(std::move(deletions)), label_(std::move(label)) {}

  void apply(Session& session) override {
    if (deletions_.empty()) throw std::invalid_argument(label_ + ": nothing to delete");
    for (const PointDeletion& d : deletions_) {
      if (!session.findScan(d.scan)) throw std::invalid_argument(label_ + ": unknown scan id " + std::to_string(d.scan));
      if (const std::string problem = pointDeletionProblem(d); !problem.empty()) {
        throw std::invalid_argument(label_ + ": scan " + std::to_string(d.scan) + ": " + problem);
      }
    }
    session.point_deletions.insert(session.point_deletions.end(), deletions_.begin(), deletions_.end());
    ++session.revisions.deletions;
  }

  void revert(Session& session) override {
    // Undo is last in, first out: what this command appended is the tail.
    auto& all = session.point_deletions;
    const std::size_t n = deletions_.size();
    if (all.size() < n || !std::equal(deletions_.begin(), deletions_.end(), all.end() - static_cast<std::ptrdiff_t>(n))) {
      throw std::invalid_argument(label_ + ": the session's last deletions are not this edit's");
    }
    all.erase(all.end() - static_cast<std::ptrdiff_t>(n), all.end());
    ++session.revisions.deletions;
  }

  std::string label() const override { return label_; }

 private:
  std::vector<PointDeletion> deletions_;
  std::string label_;
};

}  // namespace

std::unique_ptr<Command> makeDeletePointsCommand(std::vector<PointDeletion> deletions, std::string label) {
  return std::make_unique<DeletePointsCommand>(std::move(deletions), std::move(label));
}

}  // namespace mapstation::session
