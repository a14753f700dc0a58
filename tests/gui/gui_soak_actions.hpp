#pragma once
// The actions of the GUI soak (issue #18's crash hunt), each one thing an operator does through
// the GUI test driver: widget clicks, key taps, undo / redo, picks, orbit and zoom, the real steps
// started from their Run buttons (loops, posegraph, refine, flatten, plan, Align; odometry is a
// 0.6 s stand-in, posegraph and refine start 2 s late, see soakRegistry), jobs cancelled and jobs whose result is refused because the
// session changed under them, Add loop by two picks, accept / reject / delete, typed values far
// out of range (point budget, point size, plan time and speed), grid strokes and no-go polygons
// with their undo, the plan animation (play, pause, seek, 50x), view switches, session reopened
// and recovered from its autosave; and the tools of #18: the loop workbench (open, nudge by
// buttons, typed values and Ctrl+drag, Align, before / after, accept / reject / leave), Measure,
// per-scan show / hide / isolate, Crop (box and polygon around drawn points, delete, undo of the
// deletion, clear), the Export panel through the file dialog into a temp folder, overlay toggles
// and the legend, and the backup prompt of an unreadable session.json. gui_soak_test.cpp runs them
// at random with a fixed seed; gui_soak_replay_test.cpp replays the sequence with them.
//
// The code, one file a panel: gui_soak_actions.cpp (the random choice, the checks after every
// action, the undo at the end), gui_soak_session.cpp (the session, its steps, the fingerprint),
// gui_soak_input.cpp (clicks, keys, drags, typed values), gui_soak_steps.cpp (Run, Cancel, refused
// results, the plan animation), gui_soak_loops.cpp (the loop table and the workbench),
// gui_soak_editor.cpp (grid strokes, no-go polygons), gui_soak_session_panel.cpp (reopen, recover,
// backup, scan visibility), gui_soak_view.cpp (views, Measure, overlays), gui_soak_crop.cpp,
// gui_soak_export.cpp.
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "gui_test_driver.hpp"
#include "mapstation/gui/map_editor_ui.hpp"

namespace mapstation::test::soak {

// The standard steps with "odometry" replaced by a ~0.6 s stand-in that moves every pose 1 cm up
// (the real odometry has nothing to track in the synthetic room: identical scans), and the real
// posegraph and refine started 2 s late (cancellable), so that a Cancel or a stroke can reach
// them before they end (a few ms on this session).
pipeline::StepRegistry soakRegistry();
// The delay of posegraph and refine runs started from now on (default 2000 ms).
void setStepDelay(int milliseconds);

// The soak's session in a fresh temp folder: 6 scans of the GUI test room with odometry that
// wanders sideways (the pose graph has something to correct), 3 proposed loops, a 16 x 12 m grid
// map with a wall, and settings that keep the real steps short on this session (posegraph from
// the poses, refine 3 iterations, plan with a small generation budget).
std::filesystem::path makeSoakSession(const std::string& name);

// What a run did (printed at the end, and the replay test asserts on it).
struct SoakCounts {
  int actions = 0, jobs_started = 0, jobs_applied = 0, jobs_cancelled = 0, jobs_refused = 0, jobs_failed = 0;
  int strokes = 0, polygons = 0, typed = 0, loops_added = 0, reopened = 0, recovered = 0, undone = 0;
  // The tools of #18.
  int workbench = 0, measured = 0, visibility = 0, crops = 0, overlays = 0, backups = 0;
  int crop_selections = 0, crops_deleted = 0, crops_undone = 0;  // boxes that selected points; deletions; their undos
  // Exports written through the file dialog, by part (map, poses, grid, plan), and dialogs cancelled.
  int exports_map = 0, exports_poses = 0, exports_grid = 0, exports_plan = 0, exports_cancelled = 0;
  int exports() const { return exports_map + exports_poses + exports_grid + exports_plan; }
  std::string summary() const;
};

// The table randomAction() draws from: the current one, or the one a kept seed was found with.
enum class ActionWeights { Current, BeforeCropAim };

class Soak {
 public:
  Soak(GuiTestDriver& driver, std::filesystem::path folder, std::uint32_t seed, ActionWeights weights = ActionWeights::Current);

  // Opens the session (waits for its clouds) and remembers it as the state to undo back to.
  void open();

  // One random action (what gui_soak_test.cpp repeats).
  void randomAction();

  // ---- The actions (also called one by one by the replay) -----------------------------------
  bool press(const std::string& widget);        // drawn in a fresh frame, scrolled to, clicked
  void clickAnyWidget();                        // a widget the last frame drew (never quit / open / save)
  void tapKey();                                // a view, top view, frame, accept / reject, Esc, F1
  void undoOrRedo(bool undo);                   // Ctrl+Z / Ctrl+Y
  void pickInView();                            // a click in the 3D view
  void orbitOrZoom();                           // a drag (orbit or pan) or a wheel step in the view
  bool runStep(const std::string& step);        // its section opened, its Run button pressed
  void cancelJob();                             // the job bar's Cancel, when a job runs
  void strokeDuringJob(const std::string& step);  // Run, a grid stroke while it runs, wait: nothing refused
  void addLoopByPicks();                        // Add loop, then two scans picked in the view
  bool addLoopBetween(int a, int b);            // the same for the scans at these indices; true when added
  bool selectLoop(int index);                   // a row of the loop table (index into the session's loops)
  void loopButton(const std::string& button);   // "accept", "reject", "delete", "align"
  void typeInto(const std::string& widget, const std::string& text);  // Ctrl+click, type, Enter
  void typeExtremeValue();                      // point budget / size, plan time / speed, brush radius
  void paintStroke(std::optional<gui::GridTool> tool = std::nullopt);  // a brush tool (random), a drag over the grid
  void noGoPolygon();                           // vertices clicked, then closed (Enter) or cancelled (Esc)
  void planAnimation();                         // Play / Pause / Restart / seek / speed
  void switchView();                            // the view combo's key or another one
  void reopen();                                // the session opened again (its undo history starts anew)
  void recoverAutosave();                       // an autosave written, reopened, Recover / Discard / Later
  void timePasses(int frames);                  // frames drawn (jobs end, results are taken)
  // The tools of #18.
  void loopWorkbench();                         // opened on a loop, then one of its controls
  void measure();                               // M or the View button, clicks on the map, Clear / Done
  void scanVisibility();                        // a scan's shown toggle, isolate, show all: no session edit
  void crop();                                  // C or the button, a box drag or polygon clicks, delete / clear
  void exportPart();                            // an Export button, the dialog into a temp folder, Save or Cancel
  void overlayToggle();                         // an overlay checkbox of the View panel or a click on the legend
  void backupPrompt();                          // session.json made unreadable beside its .bak, reopened, answered
  void waitForJob() { d_.waitForJob(); }

  // Counts the job outcomes in the log lines written since the last call.
  void scanLog();
  // What must hold after every action (a test failure naming the action otherwise).
  void checkConsistent();
  // Undoes everything since the last open (or recovery): the session must be as opened.
  void undoAllAndCompare();

  GuiTestDriver& driver() { return d_; }
  SoakCounts counts;
  std::string last_action;  // named in failures
  // The last few actions, oldest first (printed with a failure).
  std::deque<std::string> recent_actions;
  void rememberAction() {
    recent_actions.push_back(last_action);
    if (recent_actions.size() > 8) recent_actions.pop_front();
  }

 private:
  int pick(int n);
  ImVec2 inView();
  bool drawn(const std::string& widget);  // drawn in a fresh frame (not a stale hit box)
  void openSectionOf(const std::string& step);
  void ensureGridView();
  void ctrlDrag(bool ctrl);                  // a left drag in the view (Ctrl held: the workbench nudge)
  bool noJobs();                             // neither a step nor an export runs
  void expectOpenedDisplay();                // after an open: every scan shown again
  std::optional<ImVec2> drawnPointPixel();   // a drawn point of a shown scan in the visible view (crop)

  GuiTestDriver& d_;
  std::filesystem::path folder_;
  std::mt19937 rng_;
  ActionWeights weights_;
  std::string opened_;               // fingerprint of the session as last opened
  const void* last_log_ = nullptr;   // the last log line scanLog() saw
  std::filesystem::path export_dir_;  // where exportPart() writes (a temp folder of its own)
};

// The parts of a session the actions can change, as text: loops, every pose set, grid and no-go
// cells, the plan, the settings.
std::string fingerprint(const session::Session& s);

}  // namespace mapstation::test::soak
