// Undo/redo over Commands, with the "clean" position of the last save.
#include "mapstation/session/command.hpp"

namespace mapstation::session {

void CommandStack::push(Session& session, std::unique_ptr<Command> command) {
  command->apply(session);  // first: a command that throws is not pushed
  commands_.resize(position_);
  // The saved state was among the redo entries just dropped: no position can be clean any more.
  if (clean_ && *clean_ > position_) clean_.reset();
  commands_.push_back(std::move(command));
  ++position_;
}

bool CommandStack::canUndo() const { return position_ > 0; }
bool CommandStack::canRedo() const { return position_ < commands_.size(); }

void CommandStack::undo(Session& session) {
  if (!canUndo()) return;
  commands_[position_ - 1]->revert(session);
  --position_;
}

void CommandStack::redo(Session& session) {
  if (!canRedo()) return;
  commands_[position_]->apply(session);
  ++position_;
}

std::string CommandStack::undoLabel() const { return canUndo() ? commands_[position_ - 1]->label() : ""; }
std::string CommandStack::redoLabel() const { return canRedo() ? commands_[position_]->label() : ""; }

}  // namespace mapstation::session
