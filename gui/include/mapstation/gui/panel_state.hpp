#pragma once
// What the panels keep between frames (throwaway UI state only: selections, text fields, the log)
// and what they ask for (UiCommands). Panels never change the session: they queue edits and step
// runs, which GuiApp applies after the frame (one Command each, so every edit is one undo).
#include <array>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/gui/loop_workbench.hpp"  // loop workbench (#18)
#include "mapstation/gui/map_editor_ui.hpp"
// Measure and per-scan show / hide / isolate (#18).
#include "mapstation/gui/measure_tool.hpp"
#include "mapstation/gui/scan_visibility.hpp"
// Export panel and file dialog (GUI issue #18: export).
#include "mapstation/gui/export_panel.hpp"
#include "mapstation/gui/file_dialog.hpp"
#include "mapstation/gui/scene.hpp"
#include "mapstation/gui/session_scene.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/plan_staleness.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

enum class LogLevel { Info, Warning, Error };

struct LogLine {
  LogLevel level = LogLevel::Info;
  std::string text;
};

// A key that went down between two frames (GLFW key number, GLFW_MOD_* bits): the shortcuts read
// these, not the key state at frame time, so a quick tap is never lost.
struct KeyPress {
  int key = 0;
  int mods = 0;
};

// An answer to one of the prompts ("Save changes?" on close or open, "Recover unsaved changes?",
// "Flattening replaces the edited map").
enum class PromptChoice { None, Save, Discard, Cancel, Recover, Later };

struct UiCommands {
  std::vector<std::unique_ptr<session::Command>> edits;  // pushed onto the CommandStack in order
  std::vector<std::string> run_steps;                     // started on the JobRunner (one at a time)
  bool undo = false, redo = false, save = false, cancel_job = false, quit = false;
  bool capture = false;  // write the whole window to a PNG ($MAPSTATION_CAPTURE or mapstation-window.png)
  std::optional<std::filesystem::path> open;              // a session folder
  std::optional<std::filesystem::path> save_as;
  std::optional<session::LoopId> align_loop;  // re-register the pair (ICP) in the background
  PromptChoice close_choice = PromptChoice::None;    // Save / Discard / Cancel
  PromptChoice recover_choice = PromptChoice::None;  // Recover / Discard / Later
  PromptChoice backup_choice = PromptChoice::None;   // Recover (open session.json.bak) / Cancel (#18)
  // Export panel: a part to write (its output chosen in the file dialog), started in the background.
  std::optional<pipeline::ExportRequest> export_request;

  bool empty() const {
    return edits.empty() && run_steps.empty() && !undo && !redo && !save && !cancel_job && !quit && !capture && !align_loop && !open && !save_as &&
           close_choice == PromptChoice::None && recover_choice == PromptChoice::None &&
           backup_choice == PromptChoice::None && !export_request;
  }
};

struct PlanMotion;  // step_panels.hpp

struct PanelState {
  // The 3D view.
  View view = View::Map;
  PointColoring coloring = PointColoring::Height;
  float clip_above_track = 1.2f;   // metres above the highest pose (0: no cut)
  // Points per frame: llvmpipe draws 150k in ~65 ms at 1280x720 (gui_bench), so a 10 M map
  // stays above 10 fps; raise it (View panel) on a real GPU.
  int point_budget = 150000;
  float point_size = 2.0f;
  // Render on demand: a frame whose picture would not change (camera, size, scene, budget) keeps
  // the last 3D frame and only redraws the panels.
  bool render_on_demand = true;
  // While the camera moves the budget is scaled so the 3D render stays under move_target_ms
  // (never below 20k points); at rest the next frames add the points left out (refinement).
  bool adaptive_budget = true;
  float move_target_ms = 35.0f;
  std::size_t moving_budget = 0;  // the adaptive budget now (0: the full one), shown in the View panel
  bool request_top_view = false, request_frame = true;
  std::optional<session::ScanId> request_frame_scan;  // frame this scan (the session panel's list)
  // The part of the window the 3D view shows unobstructed (x0, y0, x1, y1 in pixels): right of
  // the main panel, above the log. "Frame all" and the view's first framing fit the scene in it.
  std::array<float, 4> map_viewport{0.f, 0.f, 0.f, 0.f};
  Overlays overlays;  // what the 3D view draws over the view's subject (overlays.hpp, #18)

  // Selections and the two-pick "Add loop" mode.
  std::optional<session::LoopId> selected_loop;
  std::optional<session::ScanId> selected_scan;
  bool adding_loop = false;
  std::vector<session::ScanId> add_loop_picks;
  int loop_filter = 0;  // 0 all, 1 proposed, 2 accepted, 3 rejected
  // Loop workbench (#18): the loop open in it, its nudge, Align run and figures.
  LoopWorkbenchState workbench;

  // Session panel.
  std::string open_path;
  std::vector<std::string> recent;  // most recent first

  // Step parameter editors: the JSON text per step, and its parse error.
  std::map<std::string, std::string> options_text;
  std::map<std::string, std::string> options_error;
  // What the last run of each step reported (its summary line and figures).
  std::map<std::string, std::string> last_summary;
  std::map<std::string, nlohmann::json> last_figures;

  // Pose graph and Plan panels (step_panels.hpp).
  std::vector<std::pair<int, double>> cost_history;  // (iteration, chi2) of the last posegraph run, live while it runs
  std::uint64_t cost_run = 0;                        // the job run they came from
  std::size_t cost_iterations_seen = 0;             // of the job's iterations, already in cost_history
  // Scan positions before the last posegraph/refine result was applied: the ghost trajectory
  // (show_before) and the "correction size" colouring.
  std::shared_ptr<const std::map<session::ScanId, Eigen::Vector3d>> before_positions;
  std::string before_step;
  bool show_before = false;
  bool cost_log_scale = true;
  // The cost plot's axis label as last drawn ("posegraph/axis"; the GUI tests read it) (#18).
  std::string cost_axis_label;
  // The settings text of each step panel, dumped once per settings revision, not every frame.
  std::map<std::string, std::pair<std::string, std::string>> settings_dump;  // step -> (folder#revision, JSON)
  bool plan_animate = false, plan_playing = false;  // animate: robot marker and split path shown
  double plan_time = 0.0;                           // s along the plan (time model)
  float plan_speed = 1.0f;                          // multiplier of real time
  std::shared_ptr<const PlanMotion> plan_motion;  // timing of files.plan, rebuilt when the plan moves
  std::uint64_t plan_motion_revision = ~0ull;
  // Plan staleness (#18): the plan checked against the grid as it is now, and what it was checked for.
  std::shared_ptr<const session::PlanStaleness> plan_check;
  std::string plan_check_key;

  // The key presses of this frame (GuiApp::onKey's events, taps between frames included), for the
  // tools that read Enter / Esc outside the shortcuts panel: see keyPressedThisFrame.
  std::vector<KeyPress> keys_this_frame;

  // Measure mode and per-scan show / hide / isolate (#18): display settings, never session edits.
  MeasureState measure;
  ScanVisibility scan_visibility;

  // Windows shown.
  bool show_help = false, show_log = true;

  // The grid editor (Map panel), autosave, and the prompts.
  GridEditorUi editor;
  // Select and crop (crop_tool.hpp).
  CropUi crop;
  bool autosave = true;
  float autosave_seconds = 60.f;  // of unsaved edits before the side file is written (0: at once)
  bool close_prompt = false;      // "Save changes?" is open
  std::string open_after_prompt;  // it asks before opening this session ("": before closing)
  bool recover_prompt = false;    // "Recover unsaved changes?" is open
  std::string recover_text;       // what the autosave holds and when it was written
  bool recover_possible = true;   // false for an unreadable autosave (Discard / Later only)
  // "Open the backup?" (#18): session.json of backup_folder cannot be read, its .bak can.
  bool backup_prompt = false;
  std::string backup_text, backup_folder;

  // Where named widgets were drawn in the last frame (x0, y0, x1, y1 in pixels), e.g.
  // "loops/accept", "loops/row/3": the synthetic-input tests and the window smoke test click them.
  std::map<std::string, std::array<float, 4>> hit_boxes;

  // Export panel and file dialog (Open, Save as, Export).
  ExportUi export_ui;
  FileDialog file_dialog;

  std::deque<LogLine> log;
  void addLog(LogLevel level, std::string text);  // keeps the last 500 lines
};

void rememberRecent(PanelState& state, const std::string& folder);  // front, no duplicates, at most 8

}  // namespace mapstation::gui
