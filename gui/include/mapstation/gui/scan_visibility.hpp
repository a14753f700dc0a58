#pragma once
// Per-scan show / hide / isolate (#18): which scans the 3D view leaves out. A display setting
// only: not a session edit (no undo entry, nothing in session.json), and export, flatten and every
// step read the session, never this. Hidden scans are not drawn, so they cannot be picked either.
#include <cstddef>
#include <set>

#include "mapstation/session/session.hpp"

namespace mapstation::gui {

struct ScanVisibility {
  std::set<session::ScanId> hidden;

  bool shown(session::ScanId id) const { return hidden.count(id) == 0; }
  void setShown(session::ScanId id, bool shown);
  // Only `id` is shown: every other scan of the session is hidden.
  void isolate(const session::Session& session, session::ScanId id);
  // Whether `id` is the only scan of the session shown.
  bool isolated(const session::Session& session, session::ScanId id) const;
  void showAll() { hidden.clear(); }
  // Hidden scans that are in the session (ids of scans removed since are not counted).
  std::size_t hiddenCount(const session::Session& session) const;
};

}  // namespace mapstation::gui
