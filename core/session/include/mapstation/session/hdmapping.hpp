#pragma once
// Reading HDMapping sessions (`.mjs`): its settings, scan (LAZ/LAS) file names, poses file and
// loop-closure edges, converted into our Session (paths made relative to `session.folder`).
#include <filesystem>

#include "mapstation/session/session.hpp"

namespace mapstation::session {

Session importHdmappingSession(const std::filesystem::path& mjs_file);

}  // namespace mapstation::session
