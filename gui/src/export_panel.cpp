// The Export section and the export job (export_panel.hpp).
#include "mapstation/gui/export_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "mapstation/gui/file_dialog.hpp"
#include "mapstation/gui/panels.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

namespace fs = std::filesystem;
using pipeline::ExportPart;

const char* kPoseSets[] = {"initial", "odometry", "optimized", "refined"};
const char* kPoseFormats[] = {"tum", "kitti", "g2o"};
const char* kGridImages[] = {"image as saved", "PGM image", "PNG image"};
const char* kPlanFormats[] = {"path CSV", "report JSON", "picture PNG", "robot path YAML", "robot path CSV"};

ExportPart planPart(int format) {
  switch (format) {
    case 1: return ExportPart::PlanReport;
    case 2: return ExportPart::PlanImage;
    case 3:
    case 4: return ExportPart::RobotPath;
    default: return ExportPart::Plan;
  }
}

// The file name the dialog proposes: the session's name (or folder's) and the part.
std::string defaultName(const session::Session& s, const pipeline::ExportRequest& r, const ExportUi& ui) {
  std::string base = s.name.empty() ? s.folder.filename().string() : s.name;
  if (base.empty()) base = "session";
  for (char& ch : base) {
    if (ch == ' ' || ch == '/' || ch == '\\') ch = '-';  // a name that is easy to type in a shell
  }
  switch (r.part) {
    case ExportPart::Poses:
      return base + "-" + session::poseSetName(r.pose_set) + (r.pose_format == pipeline::PoseExportFormat::G2o ? ".g2o" : ".txt");
    case ExportPart::Map: return base + "-map" + pipeline::exportExtensions(ExportPart::Map)[static_cast<std::size_t>(ui.map_format)];
    case ExportPart::Grid: return base + "-grid.yaml";
    case ExportPart::Plan: return base + "-plan.csv";
    case ExportPart::PlanReport: return base + "-plan.json";
    case ExportPart::PlanImage: return base + "-plan.png";
    case ExportPart::RobotPath: return base + (ui.plan_format == 4 ? "-robot-path.csv" : "-robot-path.yaml");
  }
  return base;
}

// The dialog's filters: the format chosen first, then the part's others.
std::vector<std::string> filtersFor(const pipeline::ExportRequest& r, const ExportUi& ui) {
  if (r.part == ExportPart::Map) return {pipeline::exportExtensions(ExportPart::Map)[static_cast<std::size_t>(ui.map_format)]};
  if (r.part == ExportPart::Poses) return {r.pose_format == pipeline::PoseExportFormat::G2o ? ".g2o" : ".txt"};
  if (r.part == ExportPart::RobotPath) return {ui.plan_format == 4 ? ".csv" : ".yaml"};
  return {pipeline::exportExtensions(r.part).front()};
}

// One part's button: disabled with the reason when the session lacks it or an export runs.
void exportButton(const PanelContext& c, PanelState& state, const std::string& key, ExportPart part, const char* label) {
  ExportUi& ui = state.export_ui;
  const pipeline::ExportRequest request = exportRequestFor(ui, part);
  std::string why = c.has_session ? pipeline::exportUnavailable(c.session, part, request.pose_set) : "open a session first";
  if (why.empty() && c.exporting.running) why = "an export is running (" + c.exporting.name + ")";
  ui.disabled[key] = why;
  ImGui::BeginDisabled(!why.empty());
  if (ImGui::Button(label)) {
    ui.awaiting_path = request;
    const fs::path start = !ui.last_folder.empty() ? fs::path(ui.last_folder) : c.session.folder;
    openFileDialog(state.file_dialog, FileDialogMode::SaveFile, std::string("Export ") + pipeline::exportPartName(part), "export",
                   start, filtersFor(request, ui), defaultName(c.session, request, ui));
  }
  record(state, "export/" + key);
  ImGui::EndDisabled();
  if (!why.empty()) tooltip(why.c_str());
}

}  // namespace

pipeline::ExportRequest exportRequestFor(const ExportUi& ui, ExportPart part) {
  pipeline::ExportRequest r;
  r.part = part;
  r.pose_set = session::kAllPoseSets[std::clamp(ui.pose_set, 0, 3)];
  r.pose_format = ui.pose_format == 1 ? pipeline::PoseExportFormat::Kitti
                  : ui.pose_format == 2 ? pipeline::PoseExportFormat::G2o
                                        : pipeline::PoseExportFormat::Tum;
  r.map.voxel_size = std::max(0.0, ui.voxel);
  r.grid_image = ui.grid_image == 1 ? ".pgm" : ui.grid_image == 2 ? ".png" : "";
  return r;
}

void drawExportPanel(const PanelContext& c, PanelState& state, UiCommands& commands) {
  (void)commands;
  ExportUi& ui = state.export_ui;
  ImGui::PushID("export");
  if (c.exporting.running) {
    char overlay[160];
    std::snprintf(overlay, sizeof overlay, "%s %.0f%%", c.exporting.name.c_str(), 100.0 * c.exporting.fraction);
    ImGui::ProgressBar(static_cast<float>(c.exporting.fraction), ImVec2(-80, 0), overlay);
    record(state, "export/progress");
    ImGui::SameLine();
    ImGui::BeginDisabled(c.exporting.cancel_requested);
    if (ImGui::Button("Cancel")) ui.cancel = true;
    record(state, "export/cancel");
    ImGui::EndDisabled();
  }
  // The map: every scan by its best pose, merged.
  const auto& map_ext = pipeline::exportExtensions(ExportPart::Map);
  std::vector<const char*> map_names;
  for (const auto& e : map_ext) map_names.push_back(e.c_str());
  ImGui::SetNextItemWidth(90.f);
  ImGui::Combo("##mapformat", &ui.map_format, map_names.data(), static_cast<int>(map_names.size()));
  record(state, "export/map_format");
  tooltip(".laz is LASzip-compressed LAS (our own encoder); .bin is KITTI float32 x y z intensity");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90.f);
  ImGui::InputDouble("voxel m", &ui.voxel, 0.0, 0.0, "%.2f");
  ui.voxel = std::clamp(ui.voxel, 0.0, 100.0);
  tooltip("keep one point (the centroid) per voxel of this size; 0 keeps every point");
  ImGui::SameLine();
  exportButton(c, state, "map", ExportPart::Map, "Export map...");

  ImGui::SetNextItemWidth(90.f);
  ImGui::Combo("##poseset", &ui.pose_set, kPoseSets, 4);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70.f);
  ImGui::Combo("##poseformat", &ui.pose_format, kPoseFormats, 3);
  tooltip("tum: t x y z qx qy qz qw; kitti: 12 numbers a line; g2o: vertices and the session's edges");
  ImGui::SameLine();
  exportButton(c, state, "poses", ExportPart::Poses, "Export poses...");

  ImGui::SetNextItemWidth(150.f);
  ImGui::Combo("##gridimage", &ui.grid_image, kGridImages, 3);
  record(state, "export/grid_image");
  tooltip("the map_server YAML with its image beside it: the session's image copied, or made from the grid as PGM or PNG");
  ImGui::SameLine();
  exportButton(c, state, "grid", ExportPart::Grid, "Export grid...");

  ImGui::SetNextItemWidth(150.f);
  ImGui::Combo("##planformat", &ui.plan_format, kPlanFormats, 5);
  record(state, "export/plan_format");
  ImGui::SameLine();
  exportButton(c, state, "plan", planPart(ui.plan_format), "Export plan...");
  ImGui::PopID();
}

void drawFileDialogAndRoute(const PanelContext& c, PanelState& state, UiCommands& commands) {
  FileDialog& dialog = state.file_dialog;
  // The recent sessions' folders and their parents help the first opening.
  if (dialog.open && dialog.recent.empty()) {
    for (const auto& r : state.recent) dialog.recent.push_back(fs::path(r).parent_path().string());
  }
  drawFileDialog(dialog, state);
  if (!dialog.open && dialog.purpose == "export" && !dialog.chosen) state.export_ui.awaiting_path.reset();  // cancelled
  const auto chosen = takeChoice(dialog);
  if (!chosen) return;
  if (dialog.purpose == "open") {
    state.open_path = chosen->string();
    commands.open = *chosen;
  } else if (dialog.purpose == "save_as") {
    if (c.has_session) commands.save_as = *chosen;
  } else if (dialog.purpose == "export" && state.export_ui.awaiting_path) {
    pipeline::ExportRequest request = *state.export_ui.awaiting_path;
    state.export_ui.awaiting_path.reset();
    request.output = *chosen;
    state.export_ui.last_folder = chosen->parent_path().string();
    commands.export_request = request;
  }
}

void startExport(BackgroundTask& task, const session::Session& session, const pipeline::ExportRequest& request,
                 PanelState& state) {
  const std::string what = std::string(pipeline::exportPartName(request.part));
  if (task.running()) {
    state.addLog(LogLevel::Error, "export of the " + what + " to " + request.output.string() + " not started: an export is running");
    return;
  }
  auto snapshot = std::make_shared<const session::Session>(session);
  auto result = std::make_shared<pipeline::ExportResult>();
  state.export_ui.running = request;
  state.export_ui.result = result;
  task.start("exporting the " + what, [snapshot, request, result](pipeline::Progress& progress) {
    *result = pipeline::exportPart(*snapshot, request, progress);
  });
  state.addLog(LogLevel::Info, "exporting the " + what + " to " + request.output.string());
}

void pollExport(BackgroundTask& task, PanelState& state) {
  if (std::exchange(state.export_ui.cancel, false) && task.running()) task.cancel();
  if (!task.takeFinished()) return;
  const auto& request = state.export_ui.running;
  const std::string what = pipeline::exportPartName(request.part);
  const std::string error = task.error();
  if (!error.empty()) {
    // The writers' errors name their file; the output is named too, for the ones that do not.
    const bool names_output = error.find(request.output.string()) != std::string::npos;
    state.addLog(error == "cancelled" ? LogLevel::Warning : LogLevel::Error,
                 "export of the " + what + " failed" + (names_output ? "" : " (" + request.output.string() + ")") + ": " + error);
  } else if (state.export_ui.result) {
    for (const auto& w : state.export_ui.result->warnings) state.addLog(LogLevel::Warning, "export: " + w);
    state.addLog(LogLevel::Info, "exported the " + what + ": " + state.export_ui.result->summary);
  }
  state.export_ui.result.reset();
}

}  // namespace mapstation::gui
