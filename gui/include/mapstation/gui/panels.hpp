#pragma once
// The panels: free functions over a read-only view of the application (the session, the undo
// stack, the job in flight) that draw ImGui widgets, keep UI state in PanelState and queue what
// the operator asked for in UiCommands. They never call an algorithm or change the session.
#include <array>
#include <string>

#include "mapstation/gui/job_runner.hpp"
#include "mapstation/gui/panel_state.hpp"
#include "mapstation/pipeline/step_registry.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct PanelContext {
  PanelContext(const session::Session& s, bool open, const session::CommandStack& st, const pipeline::StepRegistry& r)
      : session(s), has_session(open), stack(st), registry(r) {}
  const session::Session& session;
  bool has_session = false;
  const session::CommandStack& stack;
  const pipeline::StepRegistry& registry;
  TaskProgress job;            // the step job (current or last)
  TaskProgress loading;        // the display-cloud loader
  TaskProgress exporting;      // the export job (Export panel)
  std::size_t clouds_loaded = 0;
  std::string gl_description;
  double frame_ms = 0.0;
  std::size_t points_drawn = 0, points_total = 0;
  bool can_align = false;  // the registry has the on-demand step "align"
  const SessionFiles* files = nullptr;  // the grid and plan files (Plan panel); null without a session
  std::vector<KeyPress> keys;           // the keys pressed since the last frame (handleShortcuts)
};

// The left column: job bar, then one collapsing section per panel.
void drawMainPanel(const PanelContext& context, PanelState& state, UiCommands& commands);

void drawJobBar(const PanelContext& context, PanelState& state, UiCommands& commands);
void drawSessionPanel(const PanelContext& context, PanelState& state, UiCommands& commands);
void drawViewPanel(const PanelContext& context, PanelState& state, UiCommands& commands);
// Odometry, Pose graph, Refine, Map (flatten), Plan: parameters (session.settings[step], an
// undoable edit), Run (or "not built yet"), the last summary and its figures.
// `figures`: also the last summary and its figures (false: the step's own panel shows them).
void drawStepPanel(const std::string& step, const PanelContext& context, PanelState& state, UiCommands& commands,
                   bool figures = true);
void drawLoopPanel(const PanelContext& context, PanelState& state, UiCommands& commands);
void drawLogPanel(const PanelContext& context, PanelState& state, UiCommands& commands);
void drawHelpPanel(const PanelContext& context, PanelState& state, UiCommands& commands);

// The note of a view with nothing of its kind to draw (emptyViewReason), centred in `viewport`
// (x0, y0, x1, y1 pixels; all zero: the window). Nothing for an empty note.
void drawEmptyViewNote(const std::string& note, const std::array<float, 4>& viewport);

// Ctrl+Z, Ctrl+Shift+Z / Ctrl+Y, Ctrl+S, F1, Esc, 1-5 (views), T (top view), F (frame all).
void handleShortcuts(const PanelContext& context, PanelState& state, UiCommands& commands);

// The rows of the Help panel: {keys, what they do}.
struct Shortcut {
  const char* keys;
  const char* action;
};
const std::vector<Shortcut>& shortcuts();

// A loop's status as the loop table shows it: "accepted (auto)" for one the loops step accepted,
// "... (manual)" for one added by hand, the plain status otherwise.
std::string loopStatusLabel(const session::LoopClosure& loop);

// The loop measured at the current estimate, T_from_to = T_world_from^-1 T_world_to: what "Add
// loop" proposes for two picked scans. nullopt when either scan has no pose.
std::optional<session::LoopClosure> loopFromCurrentEstimate(const session::Session& session, session::ScanId from,
                                                            session::ScanId to);

}  // namespace mapstation::gui
