#pragma once
// Every change to a Session goes through a Command (apply / revert / label), so one operator
// action or one pipeline step is one undo. The CommandStack keeps them, knows the "clean" (saved)
// position, and each part of the session has a revision counter so views know what to refresh.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mapstation/session/session.hpp"

namespace mapstation::session {

// apply() validates before it changes anything and throws std::invalid_argument when the command
// does not fit the session (unknown scan or loop ids), leaving the session untouched.
class Command {
 public:
  virtual ~Command() = default;
  virtual void apply(Session& session) = 0;
  virtual void revert(Session& session) = 0;  // exactly undoes the last apply
  virtual std::string label() const = 0;      // e.g. "accept loop 12", "odometry"
};

// The general command of the pipeline steps: replaces whole parts of the session, keeping the
// previous values for revert. Only the parts that are set are touched.
struct SessionPatch {
  // New poses for one pose set, by scan id (nullopt clears the pose).
  std::map<PoseSet, std::map<ScanId, std::optional<Pose3>>> poses;
  std::optional<std::vector<PoseGraphEdge>> edges;
  std::optional<std::vector<LoopClosure>> loop_closures;
  // With grid_map / plan: the content (null: the files named hold it, read on demand). A step
  // returns what it made here instead of writing files; saveSession writes them.
  std::optional<std::string> grid_map;
  std::shared_ptr<const mapping::GridLayers> grid_data;
  std::optional<std::string> plan;
  std::shared_ptr<const PlanData> plan_data;
  // Settings keys (step names) replaced as a whole; a null json removes the key.
  std::map<std::string, nlohmann::json> settings;
};

// Revisions bumped: poses, edges, loops, grid (grid_map), plan, settings, for the parts present.
// Grid edits: session/grid_commands.hpp.
std::unique_ptr<Command> makePatchCommand(std::string label, SessionPatch patch);
// The loop commands bump revisions.loops.
std::unique_ptr<Command> makeSetLoopStatusCommand(LoopId id, LoopStatus status);
std::unique_ptr<Command> makeAddLoopCommand(LoopClosure loop);  // id assigned on first apply
std::unique_ptr<Command> makeRemoveLoopCommand(LoopId id);      // revert puts it back in place

class CommandStack {
 public:
  // Applies and pushes; drops the redo tail. When apply throws, nothing is pushed.
  void push(Session& session, std::unique_ptr<Command> command);
  bool canUndo() const;
  bool canRedo() const;
  void undo(Session& session);  // does nothing when !canUndo()
  void redo(Session& session);  // does nothing when !canRedo()
  std::string undoLabel() const;  // "" when there is nothing to undo
  std::string redoLabel() const;
  std::size_t size() const { return commands_.size(); }
  // "Unsaved changes" is position() != cleanIndex(); markClean() after a save.
  void markClean() { clean_ = position_; }
  bool isClean() const { return clean_ == position_; }
  std::size_t position() const { return position_; }

 private:
  std::vector<std::unique_ptr<Command>> commands_;
  std::size_t position_ = 0;       // commands_[0, position_) are applied
  std::optional<std::size_t> clean_ = 0;  // nullopt when the clean state was dropped from redo
};

}  // namespace mapstation::session
