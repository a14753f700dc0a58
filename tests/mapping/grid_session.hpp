#pragma once
// A session holding only a grid, with its one undo history: what the grid edit tests apply their
// diffs through (session::makeGridEditCommand on a CommandStack, as the GUI does).
#include <filesystem>
#include <memory>
#include <string>

#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/grid_commands.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::test {

class GridSession {
 public:
  explicit GridSession(mapping::GridLayers layers) {
    session_.grid_map = "grid.yaml";
    session_.grid_data = std::make_shared<mapping::GridLayers>(std::move(layers));
  }
  // The session of a map on disk, its grid read as the session reads it (session::loadGrid).
  static GridSession load(const std::filesystem::path& yaml) {
    GridSession g{mapping::GridLayers{}};
    g.session_.grid_data.reset();
    g.session_.folder = yaml.parent_path();
    g.session_.grid_map = yaml.filename().string();
    g.session_.on_disk.grid_map = g.session_.grid_map;
    session::loadGrid(g.session_);
    return g;
  }

  const mapping::GridLayers& layers() const { return *session_.grid_data; }
  const session::Session& session() const { return session_; }
  // One command per non-empty diff (false, nothing pushed, for an empty one).
  bool apply(mapping::GridDiff diff) {
    if (diff.empty()) return false;
    stack_.push(session_, session::makeGridEditCommand(session_, std::move(diff)));
    return true;
  }
  bool canUndo() const { return stack_.canUndo(); }
  bool canRedo() const { return stack_.canRedo(); }
  void undo() { stack_.undo(session_); }
  void redo() { stack_.redo(session_); }
  std::string undoLabel() const { return stack_.undoLabel(); }
  std::size_t historySize() const { return stack_.size(); }
  bool isClean() const { return stack_.isClean(); }
  void markClean() { stack_.markClean(); }
  // saveSession into the map's folder, the map named `yaml`'s file name there.
  void save(const std::filesystem::path& yaml) {
    session_.grid_map = yaml.filename().string();
    session::saveSession(session_, yaml.parent_path());
    stack_.markClean();
  }

 private:
  session::Session session_;
  session::CommandStack stack_;
};

}  // namespace mapstation::test
