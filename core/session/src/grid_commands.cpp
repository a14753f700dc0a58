// The grid edit Command (see grid_commands.hpp).
#include "mapstation/session/grid_commands.hpp"

#include <stdexcept>
#include <string>

#include "mapstation/session/session_parts.hpp"

namespace mapstation::session {
namespace {

class GridEditCommand : public Command {
 public:
  GridEditCommand(std::string grid_map, mapping::GridDiff diff) : grid_map_(std::move(grid_map)), diff_(std::move(diff)) {}

  void apply(Session& session) override { run(session, true); }
  void revert(Session& session) override { run(session, false); }
  std::string label() const override { return diff_.label.empty() ? "grid edit" : diff_.label; }

 private:
  void run(Session& session, bool forward) {
    if (session.grid_map.empty() || session.grid_map != grid_map_) {
      throw std::invalid_argument("grid edit '" + label() + "' was made on " + grid_map_ + ", the session now names " +
                                  (session.grid_map.empty() ? "no grid" : session.grid_map));
    }
    loadGrid(session);  // not a change: the content on disk
    // A refused diff changes nothing (applyDiff checks first); at worst the grid was copied.
    mapping::GridLayers* layers = writableGrid(session);
    if (forward) {
      mapping::applyDiff(*layers, diff_);  // checks everything before changing anything
    } else {
      mapping::revertDiff(*layers, diff_);
    }
    ++session.revisions.grid;
  }

  std::string grid_map_;
  mapping::GridDiff diff_;
};

}  // namespace

mapping::GridLayers* writableGrid(Session& session) {
  if (!session.grid_data) return nullptr;
  if (session.grid_data.use_count() > 1) session.grid_data = std::make_shared<mapping::GridLayers>(*session.grid_data);
  // Every GridLayers the session holds was made non-const (make_shared<GridLayers>) and is now
  // shared with nobody, so changing it through the const pointer is defined and unseen by others.
  return const_cast<mapping::GridLayers*>(session.grid_data.get());
}

std::unique_ptr<Command> makeGridEditCommand(const Session& session, mapping::GridDiff diff) {
  return std::make_unique<GridEditCommand>(session.grid_map, std::move(diff));
}

}  // namespace mapstation::session
