// Session <-> JSON (the session.json layout documented in session.hpp). Reading validates every
// value and cross-reference, so the rest of MapStation can trust a loaded Session.
#include <cmath>
#include <set>

#include "json_fields.hpp"
#include "point_deletions_json.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {
namespace {

using detail::childPath;
using detail::indexPath;
using detail::JsonFields;
using nlohmann::json;

json timeToJson(double t) { return std::isfinite(t) ? json(t) : json(nullptr); }

json optionalPoseToJson(const std::optional<Pose3>& pose) {
  return pose ? detail::poseToJson(*pose) : json(nullptr);
}

Scan scanFromJson(const JsonFields& f, const json& j, const std::string& path) {
  f.expectObject(j, path);
  f.rejectUnknownKeys(j, {"id", "file", "t_begin", "t_end", "sensor_id", "initial", "odometry", "optimized", "refined"},
                      path);
  Scan s;
  s.id = f.integer(f.require(j, "id", path), childPath(path, "id"));
  if (s.id < 0) f.fail(childPath(path, "id"), "scan ids must be >= 0");
  s.file = f.string(f.require(j, "file", path), childPath(path, "file"));
  if (s.file.empty()) f.fail(childPath(path, "file"), "empty file name");
  for (const char* key : {"t_begin", "t_end"}) {
    if (const json* t = f.find(j, key)) {
      const auto value = f.finiteNumberOrNull(*t, childPath(path, key));
      (std::string(key) == "t_begin" ? s.t_begin : s.t_end) = value.value_or(std::nan(""));
    }
  }
  if (std::isfinite(s.t_begin) && std::isfinite(s.t_end) && s.t_end < s.t_begin) {
    f.fail(childPath(path, "t_end"), "t_end is before t_begin");
  }
  s.sensor_id = f.stringOr(j, "sensor_id", "", path);
  for (PoseSet set : kAllPoseSets) {
    const json* p = f.find(j, poseSetName(set));
    if (p && !p->is_null()) s.pose(set) = f.pose(*p, childPath(path, poseSetName(set)));
  }
  return s;
}

// `from`/`to` must name scans, and differ: an edge from a scan to itself constrains nothing.
void checkScanPair(const JsonFields& f, const std::set<ScanId>& scan_ids, ScanId from, ScanId to,
                   const std::string& path) {
  if (!scan_ids.count(from)) f.fail(childPath(path, "from"), "unknown scan id " + std::to_string(from));
  if (!scan_ids.count(to)) f.fail(childPath(path, "to"), "unknown scan id " + std::to_string(to));
  if (from == to) f.fail(path, "from and to are the same scan " + std::to_string(from));
}

PoseGraphEdge edgeFromJson(const JsonFields& f, const json& j, const std::string& path,
                           const std::set<ScanId>& scan_ids) {
  f.expectObject(j, path);
  f.rejectUnknownKeys(j, {"from", "to", "kind", "measurement", "information"}, path);
  PoseGraphEdge e;
  e.from = f.integer(f.require(j, "from", path), childPath(path, "from"));
  e.to = f.integer(f.require(j, "to", path), childPath(path, "to"));
  checkScanPair(f, scan_ids, e.from, e.to, path);
  e.kind = f.stringOr(j, "kind", "odometry", path);
  if (e.kind.empty()) f.fail(childPath(path, "kind"), "empty edge kind");
  e.measurement = f.pose(f.require(j, "measurement", path), childPath(path, "measurement"));
  e.information = f.information(f.require(j, "information", path), childPath(path, "information"));
  return e;
}

LoopClosure loopFromJson(const JsonFields& f, const json& j, const std::string& path,
                         const std::set<ScanId>& scan_ids) {
  f.expectObject(j, path);
  f.rejectUnknownKeys(j, {"id", "from", "to", "measurement", "information", "status", "origin", "fitness",
                          "inlier_rmse", "method", "score", "verified", "reason"},
                      path);
  LoopClosure l;
  l.id = f.integer(f.require(j, "id", path), childPath(path, "id"));
  if (l.id < 0) f.fail(childPath(path, "id"), "loop ids must be >= 0");
  l.from = f.integer(f.require(j, "from", path), childPath(path, "from"));
  l.to = f.integer(f.require(j, "to", path), childPath(path, "to"));
  checkScanPair(f, scan_ids, l.from, l.to, path);
  l.measurement = f.pose(f.require(j, "measurement", path), childPath(path, "measurement"));
  l.information = f.information(f.require(j, "information", path), childPath(path, "information"));
  const std::string status = f.string(f.require(j, "status", path), childPath(path, "status"));
  const auto parsed_status = loopStatusFromName(status);
  if (!parsed_status) f.fail(childPath(path, "status"), "unknown status '" + status + "' (proposed, accepted, rejected)");
  l.status = *parsed_status;
  const std::string origin = f.stringOr(j, "origin", "auto", path);
  const auto parsed_origin = loopOriginFromName(origin);
  if (!parsed_origin) f.fail(childPath(path, "origin"), "unknown origin '" + origin + "' (auto, manual)");
  l.origin = *parsed_origin;
  l.fitness = f.numberOr(j, "fitness", 0.0, path);
  if (l.fitness < 0.0 || l.fitness > 1.0) f.fail(childPath(path, "fitness"), "fitness must lie in [0, 1]");
  l.inlier_rmse = f.numberOr(j, "inlier_rmse", 0.0, path);
  if (l.inlier_rmse < 0.0) f.fail(childPath(path, "inlier_rmse"), "inlier_rmse must be >= 0");
  l.method = f.stringOr(j, "method", "", path);
  // Optional (written by the verifying loops step; older files have none of them).
  l.score = f.numberOr(j, "score", 0.0, path);
  if (!(l.score >= 0.0 && l.score <= 1.0)) f.fail(childPath(path, "score"), "score must lie in [0, 1]");
  if (const json* v = f.find(j, "verified")) {
    if (!v->is_boolean()) f.fail(childPath(path, "verified"), "verified must be true or false");
    l.verified = v->get<bool>();
  }
  l.reason = f.stringOr(j, "reason", "", path);
  return l;
}

}  // namespace

json toJson(const Session& session) {
  json j = json::object();
  j["format_version"] = kSessionFormatVersion;
  j["name"] = session.name;
  json scans = json::array();
  for (const Scan& s : session.scans) {
    json js = json::object();
    js["id"] = s.id;
    js["file"] = s.file;
    js["t_begin"] = timeToJson(s.t_begin);
    js["t_end"] = timeToJson(s.t_end);
    js["sensor_id"] = s.sensor_id;
    for (PoseSet set : kAllPoseSets) js[poseSetName(set)] = optionalPoseToJson(s.pose(set));
    scans.push_back(std::move(js));
  }
  j["scans"] = std::move(scans);
  j["imu_file"] = session.imu_file;
  j["grid_map"] = session.grid_map;
  j["plan"] = session.plan;
  json edges = json::array();
  for (const PoseGraphEdge& e : session.edges) {
    edges.push_back({{"from", e.from},
                     {"to", e.to},
                     {"kind", e.kind},
                     {"measurement", detail::poseToJson(e.measurement)},
                     {"information", detail::informationToJson(e.information)}});
  }
  j["edges"] = std::move(edges);
  json loops = json::array();
  for (const LoopClosure& l : session.loop_closures) {
    loops.push_back({{"id", l.id},
                     {"from", l.from},
                     {"to", l.to},
                     {"measurement", detail::poseToJson(l.measurement)},
                     {"information", detail::informationToJson(l.information)},
                     {"status", loopStatusName(l.status)},
                     {"origin", loopOriginName(l.origin)},
                     {"fitness", l.fitness},
                     {"inlier_rmse", l.inlier_rmse},
                     {"method", l.method}});
    // Only when set, so sessions without verification keep their files byte for byte.
    if (l.score != 0.0) loops.back()["score"] = l.score;
    if (l.verified) loops.back()["verified"] = true;
    if (!l.reason.empty()) loops.back()["reason"] = l.reason;
  }
  j["loop_closures"] = std::move(loops);
  j["settings"] = session.settings.is_object() ? session.settings : json::object();
  // Crop edits: only when there are some, so sessions without them keep their files as they were.
  if (!session.point_deletions.empty()) j["point_deletions"] = detail::pointDeletionsToJson(session.point_deletions);
  return j;
}

Session sessionFromJson(const json& j, const std::filesystem::path& source) {
  const JsonFields f(source);
  f.expectObject(j, "");
  f.rejectUnknownKeys(j, {"format_version", "name", "scans", "imu_file", "grid_map", "plan", "edges",
                          "loop_closures", "settings", "point_deletions"},
                      "");
  Session s;
  const std::int64_t version = f.integer(f.require(j, "format_version", ""), "format_version");
  if (version > kSessionFormatVersion) {
    f.fail("format_version", "version " + std::to_string(version) + " is newer than this MapStation reads (" +
                                 std::to_string(kSessionFormatVersion) + "); update MapStation");
  }
  if (version < 1) f.fail("format_version", "unknown version " + std::to_string(version));
  s.format_version = static_cast<int>(version);
  s.name = f.stringOr(j, "name", "", "");

  const json& scans = f.require(j, "scans", "");
  f.expectArray(scans, "scans");
  std::set<ScanId> scan_ids;
  s.scans.reserve(scans.size());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const std::string path = indexPath("scans", i);
    Scan scan = scanFromJson(f, scans[i], path);
    if (!scan_ids.insert(scan.id).second) f.fail(childPath(path, "id"), "duplicate scan id " + std::to_string(scan.id));
    s.scans.push_back(std::move(scan));
  }

  s.imu_file = f.stringOr(j, "imu_file", "", "");
  s.grid_map = f.stringOr(j, "grid_map", "", "");
  s.plan = f.stringOr(j, "plan", "", "");

  if (const json* edges = f.find(j, "edges")) {
    f.expectArray(*edges, "edges");
    for (std::size_t i = 0; i < edges->size(); ++i) {
      s.edges.push_back(edgeFromJson(f, (*edges)[i], indexPath("edges", i), scan_ids));
    }
  }
  if (const json* loops = f.find(j, "loop_closures")) {
    f.expectArray(*loops, "loop_closures");
    std::set<LoopId> loop_ids;
    for (std::size_t i = 0; i < loops->size(); ++i) {
      const std::string path = indexPath("loop_closures", i);
      LoopClosure loop = loopFromJson(f, (*loops)[i], path, scan_ids);
      if (!loop_ids.insert(loop.id).second) f.fail(childPath(path, "id"), "duplicate loop id " + std::to_string(loop.id));
      s.loop_closures.push_back(std::move(loop));
    }
  }
  if (const json* settings = f.find(j, "settings")) {
    f.expectObject(*settings, "settings");
    s.settings = *settings;
  }
  // Crop edits (optional; older sessions have none).
  if (const json* deletions = f.find(j, "point_deletions")) s.point_deletions = detail::pointDeletionsFromJson(f, *deletions, scan_ids);
  return s;
}

}  // namespace mapstation::session
