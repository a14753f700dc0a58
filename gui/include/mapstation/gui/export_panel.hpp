#pragma once
// The Export section of the main panel and the export job: the map (PCD / PLY / LAS / LAZ /
// KITTI .bin, optional voxel), a pose set (TUM / KITTI / g2o), the grid map (YAML + its image)
// and the plan (CSV, JSON report, PNG picture, robot path YAML / CSV), each written by
// pipeline::exportPart, the call `mapstation export` makes, on a worker thread with a snapshot of
// the session. A part the session does not have is disabled with the reason as its tooltip.
// Exporting changes nothing in the session (no Command, no revision).
//
// Also the routing of the file dialog's choice by purpose: "open" and "save_as" become the
// UiCommands the Session panel's buttons give, "export" starts the export.
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "mapstation/gui/job_runner.hpp"
#include "mapstation/pipeline/session_export.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct PanelContext;
struct PanelState;
struct UiCommands;

// What the Export section keeps between frames.
struct ExportUi {
  int map_format = 0;    // index into exportExtensions(Map)
  double voxel = 0.0;    // m; 0 keeps every point (double: 0.2 typed is the CLI's --voxel 0.2)
  int pose_set = 3;      // initial, odometry, optimized, refined
  int pose_format = 0;   // tum, kitti, g2o
  int grid_image = 0;    // the session's image as it is, PGM, PNG
  int plan_format = 0;   // csv, json report, png picture, robot path yaml, robot path csv
  // The request the file dialog will complete with its path (part and options chosen above).
  std::optional<pipeline::ExportRequest> awaiting_path;
  // Why each part's button is disabled this frame ("" when enabled), by part name ("map",
  // "poses", "grid", "plan"): the tooltip's text, kept for the tests.
  std::map<std::string, std::string> disabled;
  std::string last_folder;  // where the last export went (the dialog starts there)
  // The export running (or last run): its request, and the result the worker fills in.
  pipeline::ExportRequest running;
  std::shared_ptr<pipeline::ExportResult> result;
  bool cancel = false;  // the Cancel button beside the progress (pollExport passes it on)
};

// The Export section (inside the main panel).
void drawExportPanel(const PanelContext& context, PanelState& state, UiCommands& commands);

// The file dialog's window (when open) and its choice routed by purpose (see above).
void drawFileDialogAndRoute(const PanelContext& context, PanelState& state, UiCommands& commands);

// The request as the panel builds it for a part (no output yet).
pipeline::ExportRequest exportRequestFor(const ExportUi& ui, pipeline::ExportPart part);

// Starts `request` on `task` with a copy of `session` (the grid and plan it holds in memory are
// shared, not copied). Logs "exporting ..." or why it did not start (one export at a time).
void startExport(BackgroundTask& task, const session::Session& session, const pipeline::ExportRequest& request,
                 PanelState& state);
// Once the export ended: logs the files written and the warnings, or the error naming the file.
void pollExport(BackgroundTask& task, PanelState& state);

}  // namespace mapstation::gui
