#pragma once
// The session's parts kept in files of their own: the grid map (ROS map_server YAML + image,
// with its no-go mask `<stem>.nogo.png`) and the plan (CSV, with its JSON report `<stem>.json`).
// Session::grid_data / plan_data hold their content once read or made by a step; these functions
// read them on demand and give the files a save writes.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session {

// Reads a grid map and its no-go mask (when the mask file exists). Gray 205 (map_server's
// unknown) is read as unknown even when the YAML's thresholds would make it free, so the grid
// the operator edits is the one the planner plans on. IoError naming the file on bad input;
// `warnings` receives the reader's (optional).
std::shared_ptr<const mapping::GridLayers> readGridFiles(const std::filesystem::path& yaml,
                                                         std::vector<std::string>* warnings = nullptr);
// Reads a plan CSV as text and its JSON report when present (null when absent). IoError naming
// the file when the CSV cannot be read or the report is not JSON.
std::shared_ptr<const PlanData> readPlanFiles(const std::filesystem::path& csv);

// The content of the session's grid / plan: in memory, else read from the files named (not kept:
// the session is const; a snapshot for a step reads what the live session holds). Null when the
// session names none. IoError as above.
std::shared_ptr<const mapping::GridLayers> gridOf(const Session& session, std::vector<std::string>* warnings = nullptr);
std::shared_ptr<const PlanData> planOf(const Session& session);

// Reads the part into the session when it names one not in memory yet; returns what the session
// then holds (null when it names none). Not a change (the content is what is on disk): no
// revision moves. IoError as above, the session unchanged.
const mapping::GridLayers* loadGrid(Session& session);
const PlanData* loadPlan(Session& session);

// The files of a grid as a save writes them: image, YAML, then the mask when it has a no-go cell
// or `rewrite_mask` (a mask file existed: left alone it would bring back erased zones).
std::vector<io::GridMapFile> gridFiles(const mapping::GridLayers& layers, const std::filesystem::path& yaml,
                                       bool rewrite_mask);
// Writes them, each atomically (for tools writing a grid outside a session save).
void writeGridFiles(const mapping::GridLayers& layers, const std::filesystem::path& yaml);
// The CSV and, when the plan has a report, `<stem>.json`.
std::vector<io::GridMapFile> planFiles(const PlanData& plan, const std::filesystem::path& csv);

// The files `saveSession(session, folder)` writes besides session.json: the parts in memory that
// are not on disk yet (or all of them when `folder` is not the session's own), at the paths the
// session names relative to `folder`.
std::vector<io::GridMapFile> unsavedPartFiles(const Session& session, const std::filesystem::path& folder);

}  // namespace mapstation::session
