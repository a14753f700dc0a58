#pragma once
// A small session on disk for the GUI tests: a few scans of a synthetic room (PCD files), their
// odometry poses along x, odometry edges, and proposed loop closures.
#include <filesystem>

#include "mapstation/session/session.hpp"

namespace mapstation::test {

// Writes scans/ and session.json into `folder` and returns the loaded session. `loops` proposed
// loops are added between scan 0 and the last scans.
session::Session makeGuiTestSession(const std::filesystem::path& folder, int scans = 4, int loops = 2);

}  // namespace mapstation::test
