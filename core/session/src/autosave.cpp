// Autosave side file (see autosave.hpp). Layout of session.autosave.json:
//   {"autosave_version": 1, "written_unix_ms": <int>, "base": "<fnv1a64 of session.json or ''>",
//    "session": <the session.json object>,
//    "grid": "session.autosave.grid.yaml" (optional: the unsaved grid, written beside),
//    "plan_data": {"csv": <text>, "report": <json or null>} (optional: the unsaved plan)}
#include "mapstation/session/autosave.hpp"

#include <chrono>
#include <cstdio>

#include "json_fields.hpp"
#include "mapstation/io/nogo_mask_io.hpp"
#include "mapstation/session/session_parts.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::session {
namespace {

using nlohmann::json;

// FNV-1a: stable across builds and platforms (std::hash is not), enough to tell two saves apart.
std::string contentHash(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// Hash of the folder's session.json, "" when there is none.
std::string savedHash(const std::filesystem::path& folder) {
  const auto file = folder / kSessionFileName;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return "";
  return contentHash(io::readWholeFile(file));
}

std::filesystem::path autosaveFile(const std::filesystem::path& folder) { return folder / kAutosaveFileName; }
std::filesystem::path gridAutosaveFile(const std::filesystem::path& folder) { return folder / kGridAutosaveFileName; }

bool gridUnsaved(const Session& s) {
  return s.grid_data && !s.grid_map.empty() &&
         (s.on_disk.grid_revision != s.revisions.grid || s.on_disk.grid_map != s.grid_map);
}
bool planUnsaved(const Session& s) {
  return s.plan_data && !s.plan.empty() && (s.on_disk.plan_revision != s.revisions.plan || s.on_disk.plan != s.plan);
}

struct ParsedAutosave {
  std::int64_t written_unix_ms = 0;
  std::string base;
  Session session;
  bool has_grid = false, has_plan = false;
};

ParsedAutosave parseAutosave(const std::filesystem::path& folder) {
  const auto file = autosaveFile(folder);
  const json root = detail::parseJsonFile(file, kMaxJsonDepth);
  const detail::JsonFields f(file);
  f.expectObject(root, "");
  f.rejectUnknownKeys(root, {"autosave_version", "written_unix_ms", "base", "session", "grid", "plan_data"}, "");
  const std::int64_t version = f.integer(f.require(root, "autosave_version", ""), "autosave_version");
  if (version != kAutosaveFormatVersion) {
    f.fail("autosave_version", "unsupported autosave version " + std::to_string(version) + " (this build reads " +
                                   std::to_string(kAutosaveFormatVersion) + ")");
  }
  ParsedAutosave p;
  p.written_unix_ms = f.integer(f.require(root, "written_unix_ms", ""), "written_unix_ms");
  p.base = f.string(f.require(root, "base", ""), "base");
  p.session = sessionFromJson(f.require(root, "session", ""), file);
  p.session.folder = folder;
  p.session.on_disk.grid_map = p.session.grid_map;
  p.session.on_disk.plan = p.session.plan;
  if (root.contains("grid")) {
    const std::string name = f.string(root["grid"], "grid");
    if (name.empty() || std::filesystem::path(name).has_parent_path()) f.fail("grid", "must name a file in the session folder");
    if (p.session.grid_map.empty()) f.fail("grid", "an autosaved grid for a session without grid_map");
    p.session.grid_data = readGridFiles(folder / name);
    p.session.on_disk.grid_revision.reset();  // not on disk under grid_map: the next save writes it
    p.has_grid = true;
  }
  if (root.contains("plan_data")) {
    const json& plan = root["plan_data"];
    f.expectObject(plan, "plan_data");
    f.rejectUnknownKeys(plan, {"csv", "report"}, "plan_data");
    if (p.session.plan.empty()) f.fail("plan_data", "an autosaved plan for a session without plan");
    auto data = std::make_shared<PlanData>();
    data->csv = f.string(f.require(plan, "csv", "plan_data"), "plan_data.csv");
    data->report = plan.contains("report") ? plan["report"] : json(nullptr);
    p.session.plan_data = std::move(data);
    p.session.on_disk.plan_revision.reset();
    p.has_plan = true;
  }
  return p;
}

}  // namespace

const char* autosaveStateName(AutosaveState state) {
  switch (state) {
    case AutosaveState::None: return "none";
    case AutosaveState::Recoverable: return "recoverable";
    case AutosaveState::Stale: return "stale";
    case AutosaveState::Identical: return "identical";
    case AutosaveState::Unreadable: return "unreadable";
  }
  return "?";
}

void writeAutosave(const Session& session) {
  if (session.folder.empty()) {
    io::fail(kAutosaveFileName, "the session has no folder yet; save it into a folder first");
  }
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  json root = json::object();
  root["autosave_version"] = kAutosaveFormatVersion;
  root["written_unix_ms"] = std::chrono::duration_cast<std::chrono::milliseconds>(now).count();
  root["base"] = savedHash(session.folder);
  root["session"] = toJson(session);
  // The grid's files first: the autosave must never name a grid that is not written yet.
  if (gridUnsaved(session)) {
    const auto yaml = gridAutosaveFile(session.folder);
    std::error_code ec;
    for (const auto& f : gridFiles(*session.grid_data, yaml, std::filesystem::exists(io::noGoMaskPathFor(yaml), ec))) {
      io::writeFileAtomically(f.path, f.bytes);
    }
    root["grid"] = kGridAutosaveFileName;
  }
  if (planUnsaved(session)) root["plan_data"] = {{"csv", session.plan_data->csv}, {"report", session.plan_data->report}};
  io::writeFileAtomically(autosaveFile(session.folder), root.dump(1) + "\n");
}

AutosaveInfo inspectAutosave(const std::filesystem::path& folder) {
  AutosaveInfo info;
  info.file = autosaveFile(folder);
  std::error_code ec;
  if (!std::filesystem::exists(info.file, ec)) return info;
  try {
    const ParsedAutosave p = parseAutosave(folder);
    info.written_unix_ms = p.written_unix_ms;
    info.scan_count = p.session.scans.size();
    info.loop_count = p.session.loop_closures.size();
    info.has_grid = p.has_grid;
    info.has_plan = p.has_plan;
    const std::string current = savedHash(folder);
    if (p.base != current) {
      info.state = AutosaveState::Stale;
    } else if (!current.empty() && !p.has_grid && !p.has_plan && toJson(p.session) == toJson(loadSession(folder))) {
      info.state = AutosaveState::Identical;
    } else {
      info.state = AutosaveState::Recoverable;
    }
  } catch (const io::IoError& e) {
    info.state = AutosaveState::Unreadable;
    info.problem = e.what();
  }
  return info;
}

Session loadAutosave(const std::filesystem::path& folder) { return parseAutosave(folder).session; }

void discardAutosave(const std::filesystem::path& folder) {
  std::error_code ec;
  // The JSON first: a grid copy left behind is never offered without the JSON naming it.
  std::filesystem::remove(autosaveFile(folder), ec);
  if (ec) io::fail(autosaveFile(folder), "cannot remove: " + ec.message());
  const auto yaml = gridAutosaveFile(folder);
  for (const auto& file : {yaml, yaml.parent_path() / (yaml.stem().string() + ".pgm"), io::noGoMaskPathFor(yaml)}) {
    std::filesystem::remove(file, ec);
    if (ec) io::fail(file, "cannot remove: " + ec.message());
  }
}

}  // namespace mapstation::session
