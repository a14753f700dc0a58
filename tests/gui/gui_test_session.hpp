#pragma once
// A small session on disk for the GUI tests: a few scans of a synthetic room (PCD files), their
// odometry poses along x, odometry edges, and proposed loop closures.
#include <filesystem>
#include <functional>

#include "mapstation/session/session.hpp"

namespace mapstation::test {

// Writes scans/ and session.json into `folder` and returns the loaded session. `loops` proposed
// loops are added between scan 0 and the last scans.
session::Session makeGuiTestSession(const std::filesystem::path& folder, int scans = 4, int loops = 2);
// The same, then `change` applied (a test's own variant: moved poses, settings, a grid map
// written beside it) and saved again. Returns the saved session.
session::Session makeGuiTestSession(const std::filesystem::path& folder, int scans, int loops,
                                    const std::function<void(session::Session&)>& change);
// For a `change`: an 8 x 5 m room with walls around written as `folder`/map.yaml (0.1 m cells,
// origin (-1, -2.5), the test scans inside), the session's grid, and a quick plan setting.
void addRoomGridAndQuickPlan(const std::filesystem::path& folder, session::Session& s);

}  // namespace mapstation::test
