// HDMapping `.mjs` session import (the mapping is described in hdmapping.hpp).
#include "mapstation/session/hdmapping.hpp"

#include <algorithm>
#include <map>

#include "json_fields.hpp"
#include "mapstation/geometry/rotation.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/scan_poses_io.hpp"

namespace mapstation::session {
namespace {

using detail::childPath;
using detail::indexPath;
using detail::JsonFields;
using nlohmann::json;

constexpr const char* kSettings = "Session Settings";

// HDMapping writes the paths of the machine that saved the session (often Windows ones) and, on
// loading, looks every file up in the .mjs folder by its file name. We do the same.
std::filesystem::path inSessionFolder(const std::filesystem::path& mjs_folder, std::string written) {
  std::replace(written.begin(), written.end(), '\\', '/');
  return mjs_folder / std::filesystem::path(written).filename();
}

std::string fileNameOf(const std::string& written) {
  std::string s = written;
  std::replace(s.begin(), s.end(), '\\', '/');
  return std::filesystem::path(s).filename().string();
}

// Poses of a RESSO file by the file name of each entry.
std::map<std::string, Pose3> posesByFileName(const std::filesystem::path& file) {
  std::map<std::string, Pose3> out;
  for (const io::ScanPose& p : io::readScanPoses(file)) {
    if (!out.emplace(fileNameOf(p.file), p.pose).second) {
      io::fail(file, "two poses for the file name '" + fileNameOf(p.file) + "'");
    }
  }
  return out;
}

// One pose per scan, matched by file name; `require_same_count` as HDMapping for poses_file_name.
std::vector<Pose3> posesForScans(const std::filesystem::path& file, const std::vector<std::string>& scan_names,
                                 bool require_same_count) {
  const auto by_name = posesByFileName(file);
  if (require_same_count && by_name.size() != scan_names.size()) {
    io::fail(file, "has " + std::to_string(by_name.size()) + " poses for " + std::to_string(scan_names.size()) +
                       " scans in the session");
  }
  std::vector<Pose3> out;
  for (const std::string& name : scan_names) {
    const auto it = by_name.find(name);
    if (it == by_name.end()) io::fail(file, "no pose for scan '" + name + "'");
    out.push_back(it->second);
  }
  return out;
}

bool samePoses(const std::vector<Pose3>& a, const std::vector<Pose3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if ((a[i].matrix() - b[i].matrix()).cwiseAbs().maxCoeff() > 1e-12) return false;
  }
  return true;
}

LoopClosure loopFromEdge(const JsonFields& f, const json& e, const std::string& path, std::size_t scan_count) {
  f.expectObject(e, path);
  LoopClosure l;
  l.from = f.integer(f.require(e, "index_from", path), childPath(path, "index_from"));
  l.to = f.integer(f.require(e, "index_to", path), childPath(path, "index_to"));
  for (const auto& [key, index] : {std::pair<const char*, ScanId>{"index_from", l.from}, {"index_to", l.to}}) {
    if (index < 0 || static_cast<std::size_t>(index) >= scan_count) {
      f.fail(childPath(path, key), "scan index " + std::to_string(index) + " is outside the " +
                                       std::to_string(scan_count) + " scans of laz_file_names");
    }
  }
  if (l.from == l.to) f.fail(path, "index_from and index_to are the same scan " + std::to_string(l.from));
  // HDMapping reads every component with a default of 0 (a missing weight disables that axis).
  auto num = [&](const char* key) { return f.numberOr(e, key, 0.0, path); };
  geometry::TaitBryan angles;
  angles.om = num("om");
  angles.fi = num("fi");
  angles.ka = num("ka");
  l.measurement = geometry::poseFromTaitBryan(Eigen::Vector3d(num("px"), num("py"), num("pz")), angles);
  l.information = Matrix6d::Zero();
  const char* weights[] = {"w_px", "w_py", "w_pz", "w_om", "w_fi", "w_ka"};
  for (int i = 0; i < 6; ++i) {
    const double w = num(weights[i]);
    if (w < 0.0) f.fail(childPath(path, weights[i]), "negative weight");
    l.information(i, i) = w;
  }
  for (const char* key : {"is_fixed_px", "is_fixed_py", "is_fixed_pz", "is_fixed_om", "is_fixed_fi", "is_fixed_ka"}) {
    f.booleanOr(e, key, false, path);  // type-checked; fixing edge components has no equivalent here
  }
  l.status = LoopStatus::Accepted;
  l.origin = LoopOrigin::Manual;
  l.method = "hdmapping";
  return l;
}

// Settings we do not model, kept for later steps (and to write an .mjs back one day).
json keptSettings(const JsonFields& f, const json& root, const json& settings, const std::filesystem::path& mjs) {
  json kept = json::object();
  kept["source"] = mjs.filename().string();
  auto vec3 = [&](const char* prefix) {
    const std::string p(prefix);
    return json::array({f.numberOr(settings, (p + "_x").c_str(), 0.0, kSettings),
                        f.numberOr(settings, (p + "_y").c_str(), 0.0, kSettings),
                        f.numberOr(settings, (p + "_z").c_str(), 0.0, kSettings)});
  };
  kept["offset"] = vec3("offset");
  kept["offset_to_apply"] = vec3("offset_to_apply");
  for (const char* key : {"folder_name", "out_folder_name", "out_poses_file_name", "exporting_software_version"}) {
    if (f.find(settings, key)) kept[key] = f.string(settings[key], childPath(kSettings, key));
  }
  kept["ground_truth"] = f.booleanOr(settings, "ground_truth", false, kSettings);
  for (const char* key : {"ground_control_points", "control_points"}) {
    if (const json* points = f.find(root, key)) {
      if (points->is_null()) continue;  // HDMapping writes null for an empty list
      f.expectArray(*points, key);
      for (std::size_t i = 0; i < points->size(); ++i) f.expectObject((*points)[i], indexPath(key, i));
      kept[key] = *points;
    }
  }
  return kept;
}

}  // namespace

Session importHdmappingSession(const std::filesystem::path& mjs_file, const HdmappingImportOptions& options) {
  const json root = detail::parseJsonFile(mjs_file, kMaxJsonDepth);
  const JsonFields f(mjs_file);
  f.expectObject(root, "");
  const std::filesystem::path mjs_folder = mjs_file.parent_path().empty() ? "." : mjs_file.parent_path();

  Session s;
  s.folder = options.session_folder.empty() ? mjs_folder : options.session_folder;
  s.name = mjs_file.stem().string();

  const json& settings = f.require(root, kSettings, "");
  f.expectObject(settings, kSettings);

  const json& laz = f.require(root, "laz_file_names", "");
  f.expectArray(laz, "laz_file_names");
  std::vector<std::string> scan_names;
  json scan_flags = json::array();
  for (std::size_t i = 0; i < laz.size(); ++i) {
    const std::string path = indexPath("laz_file_names", i);
    f.expectObject(laz[i], path);
    const std::string written = f.string(f.require(laz[i], "file_name", path), childPath(path, "file_name"));
    const std::string name = fileNameOf(written);
    if (name.empty()) f.fail(childPath(path, "file_name"), "no file name in '" + written + "'");
    if (std::find(scan_names.begin(), scan_names.end(), name) != scan_names.end()) {
      f.fail(childPath(path, "file_name"), "file name '" + name + "' appears twice");
    }
    scan_names.push_back(name);
    Scan scan;
    scan.id = static_cast<ScanId>(i);
    scan.file = pathRelativeTo(inSessionFolder(mjs_folder, written), s.folder);
    s.scans.push_back(std::move(scan));

    json flags = json::object();
    for (const char* key : {"fixed_x", "fixed_y", "fixed_z", "fixed_om", "fixed_fi", "fixed_ka", "fuse_inclination_from_IMU"}) {
      if (f.booleanOr(laz[i], key, false, path)) flags[key] = true;
    }
    if (!flags.empty()) {
      flags["id"] = static_cast<ScanId>(i);
      scan_flags.push_back(std::move(flags));
    }
  }

  const std::string initial_name = f.stringOr(settings, "initial_poses_file_name", "", kSettings);
  const std::string poses_name = f.stringOr(settings, "poses_file_name", "", kSettings);
  if (!s.scans.empty()) {
    if (initial_name.empty() && poses_name.empty()) {
      f.fail(kSettings, "neither initial_poses_file_name nor poses_file_name is set: the scans have no poses");
    }
    const auto initial_file = inSessionFolder(mjs_folder, initial_name.empty() ? poses_name : initial_name);
    const std::vector<Pose3> initial = posesForScans(initial_file, scan_names, false);
    for (std::size_t i = 0; i < s.scans.size(); ++i) s.scans[i].initial = initial[i];
    if (!initial_name.empty() && !poses_name.empty() && fileNameOf(poses_name) != fileNameOf(initial_name)) {
      const std::vector<Pose3> current = posesForScans(inSessionFolder(mjs_folder, poses_name), scan_names, true);
      if (!samePoses(initial, current)) {
        for (std::size_t i = 0; i < s.scans.size(); ++i) s.scans[i].optimized = current[i];
      }
    }
  }

  if (const json* edges = f.find(root, "loop_closure_edges"); edges && !edges->is_null()) {
    f.expectArray(*edges, "loop_closure_edges");
    for (std::size_t i = 0; i < edges->size(); ++i) {
      LoopClosure l = loopFromEdge(f, (*edges)[i], indexPath("loop_closure_edges", i), s.scans.size());
      l.id = static_cast<LoopId>(i);
      s.loop_closures.push_back(std::move(l));
    }
  }

  json kept = keptSettings(f, root, settings, mjs_file);
  if (!scan_flags.empty()) kept["scan_flags"] = std::move(scan_flags);
  s.settings["hdmapping"] = std::move(kept);
  return s;
}

Session createSessionFromHdmapping(const std::filesystem::path& mjs_file, const std::filesystem::path& session_dir,
                                   bool force) {
  existingSessionMayBeReplaced(session_dir, force);
  std::error_code ec;
  HdmappingImportOptions options;
  options.session_folder = session_dir;
  Session s = importHdmappingSession(mjs_file, options);
  std::filesystem::create_directories(session_dir, ec);
  if (ec) io::fail(session_dir, "cannot create the session folder: " + ec.message());
  saveSession(s, session_dir);
  return s;
}

}  // namespace mapstation::session
