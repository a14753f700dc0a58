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

#include "mapstation/gui/scene.hpp"
#include "mapstation/gui/session_scene.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

enum class LogLevel { Info, Warning, Error };

struct LogLine {
  LogLevel level = LogLevel::Info;
  std::string text;
};

struct UiCommands {
  std::vector<std::unique_ptr<session::Command>> edits;  // pushed onto the CommandStack in order
  std::vector<std::string> run_steps;                     // started on the JobRunner (one at a time)
  bool undo = false, redo = false, save = false, cancel_job = false, quit = false;
  bool capture = false;  // write the whole window to a PNG ($MAPSTATION_CAPTURE or mapstation-window.png)
  std::optional<std::filesystem::path> open;              // a session folder
  std::optional<std::filesystem::path> save_as;
  std::optional<session::LoopId> align_loop;  // re-register the pair (ICP) in the background

  bool empty() const {
    return edits.empty() && run_steps.empty() && !undo && !redo && !save && !cancel_job && !quit && !capture && !align_loop && !open && !save_as;
  }
};

struct PanelState {
  // The 3D view.
  View view = View::Map;
  PointColoring coloring = PointColoring::Height;
  float clip_above_track = 1.2f;   // metres above the highest pose (0: no cut)
  // Points per frame: llvmpipe draws 150k in ~65 ms at 1280x720 (gui_bench), so a 10 M map
  // stays above 10 fps; raise it (View panel) on a real GPU.
  int point_budget = 150000;
  float point_size = 2.0f;
  bool request_top_view = false, request_frame = true;

  // Selections and the two-pick "Add loop" mode.
  std::optional<session::LoopId> selected_loop;
  std::optional<session::ScanId> selected_scan;
  bool adding_loop = false;
  std::vector<session::ScanId> add_loop_picks;
  int loop_filter = 0;  // 0 all, 1 proposed, 2 accepted, 3 rejected

  // Session panel.
  std::string open_path;
  std::vector<std::string> recent;  // most recent first

  // Step parameter editors: the JSON text per step, and its parse error.
  std::map<std::string, std::string> options_text;
  std::map<std::string, std::string> options_error;
  // What the last run of each step reported (its summary line and figures).
  std::map<std::string, std::string> last_summary;
  std::map<std::string, nlohmann::json> last_figures;

  // Windows shown.
  bool show_help = false, show_log = true;

  // Where named widgets were drawn in the last frame (x0, y0, x1, y1 in pixels), e.g.
  // "loops/accept", "loops/row/3": the synthetic-input tests and the window smoke test click them.
  std::map<std::string, std::array<float, 4>> hit_boxes;

  std::deque<LogLine> log;
  void addLog(LogLevel level, std::string text);  // keeps the last 500 lines
};

void rememberRecent(PanelState& state, const std::string& folder);  // front, no duplicates, at most 8

}  // namespace mapstation::gui
