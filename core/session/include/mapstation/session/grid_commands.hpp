#pragma once
// Grid edits as session Commands: the operator's brush strokes, polygons and clean-ups of the
// session's grid map (core/mapping's edits compute the GridDiff), so grid edits share the one undo
// history with loop edits and pipeline steps, and saveSession writes the edited grid.
#include <memory>

#include "mapstation/mapping/grid_diff.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::session {

// apply() applies the diff to session.grid_data (reading the grid named by grid_map first when it
// is not in memory yet), revert() reverts it exactly; both bump session.revisions.grid. A grid
// still shared with a snapshot (a running step, an autosave) is copied before it changes, so the
// snapshot keeps what it was given. apply() throws std::invalid_argument, changing nothing, when
// the session names another grid map than the one the diff was made on, has none, or the diff
// does not fit (io::IoError when the grid cannot be read).
std::unique_ptr<Command> makeGridEditCommand(const Session& session, mapping::GridDiff diff);

// The grid of the session for changing in place: copied first when a snapshot shares it. The
// caller bumps revisions.grid. Null when the session holds no grid in memory.
mapping::GridLayers* writableGrid(Session& session);

}  // namespace mapstation::session
