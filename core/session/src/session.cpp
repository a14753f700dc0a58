// The session model's small helpers: names of the enums (as stored in session.json), pose-set
// access and look-ups by id.
#include "mapstation/session/session.hpp"

#include <algorithm>

namespace mapstation::session {

const char* poseSetName(PoseSet set) {
  switch (set) {
    case PoseSet::Initial: return "initial";
    case PoseSet::Odometry: return "odometry";
    case PoseSet::Optimized: return "optimized";
    case PoseSet::Refined: return "refined";
  }
  return "unknown";
}

std::optional<PoseSet> poseSetFromName(const std::string& name) {
  for (PoseSet set : kAllPoseSets) {
    if (name == poseSetName(set)) return set;
  }
  return std::nullopt;
}

const char* loopStatusName(LoopStatus status) {
  switch (status) {
    case LoopStatus::Proposed: return "proposed";
    case LoopStatus::Accepted: return "accepted";
    case LoopStatus::Rejected: return "rejected";
  }
  return "unknown";
}

const char* loopOriginName(LoopOrigin origin) {
  switch (origin) {
    case LoopOrigin::Auto: return "auto";
    case LoopOrigin::Manual: return "manual";
  }
  return "unknown";
}

std::optional<LoopStatus> loopStatusFromName(const std::string& name) {
  for (LoopStatus s : {LoopStatus::Proposed, LoopStatus::Accepted, LoopStatus::Rejected}) {
    if (name == loopStatusName(s)) return s;
  }
  return std::nullopt;
}

std::optional<LoopOrigin> loopOriginFromName(const std::string& name) {
  for (LoopOrigin o : {LoopOrigin::Auto, LoopOrigin::Manual}) {
    if (name == loopOriginName(o)) return o;
  }
  return std::nullopt;
}

const std::optional<Pose3>& Scan::pose(PoseSet set) const {
  switch (set) {
    case PoseSet::Initial: return initial;
    case PoseSet::Odometry: return odometry;
    case PoseSet::Optimized: return optimized;
    case PoseSet::Refined: return refined;
  }
  return initial;  // unreachable for valid enum values
}

std::optional<Pose3>& Scan::pose(PoseSet set) {
  return const_cast<std::optional<Pose3>&>(static_cast<const Scan&>(*this).pose(set));
}

std::optional<Pose3> Scan::bestPose() const {
  if (refined) return refined;
  if (optimized) return optimized;
  if (odometry) return odometry;
  return initial;
}

const Scan* Session::findScan(ScanId id) const {
  const auto it = std::find_if(scans.begin(), scans.end(), [id](const Scan& s) { return s.id == id; });
  return it == scans.end() ? nullptr : &*it;
}

Scan* Session::findScan(ScanId id) {
  return const_cast<Scan*>(static_cast<const Session&>(*this).findScan(id));
}

const LoopClosure* Session::findLoop(LoopId id) const {
  const auto it = std::find_if(loop_closures.begin(), loop_closures.end(),
                               [id](const LoopClosure& l) { return l.id == id; });
  return it == loop_closures.end() ? nullptr : &*it;
}

LoopClosure* Session::findLoop(LoopId id) {
  return const_cast<LoopClosure*>(static_cast<const Session&>(*this).findLoop(id));
}

// max + 1 rather than the first free id, so ids keep the order in which things were added (and
// the undo stack, being last-in first-out, never sees two live objects with one id).
ScanId Session::nextScanId() const {
  ScanId next = 0;
  for (const Scan& s : scans) next = std::max(next, s.id + 1);
  return next;
}

LoopId Session::nextLoopId() const {
  LoopId next = 0;
  for (const LoopClosure& l : loop_closures) next = std::max(next, l.id + 1);
  return next;
}

std::filesystem::path Session::resolve(const std::string& relative) const {
  const std::filesystem::path p(relative);
  if (p.is_absolute() || folder.empty()) return p;
  return folder / p;
}

std::string pathRelativeTo(const std::filesystem::path& file, const std::filesystem::path& folder) {
  const auto abs_file = std::filesystem::absolute(file).lexically_normal();
  auto abs_folder = std::filesystem::absolute(folder).lexically_normal();
  // "a/b/" normalizes to a trailing empty element, which lexically_relative would count as a level.
  if (!abs_folder.has_filename() && abs_folder.has_parent_path()) abs_folder = abs_folder.parent_path();
  const auto relative = abs_file.lexically_relative(abs_folder);
  return relative.empty() ? abs_file.string() : relative.string();
}

std::size_t Session::countLoops(LoopStatus status) const {
  return static_cast<std::size_t>(std::count_if(loop_closures.begin(), loop_closures.end(),
                                                [status](const LoopClosure& l) { return l.status == status; }));
}

}  // namespace mapstation::session
