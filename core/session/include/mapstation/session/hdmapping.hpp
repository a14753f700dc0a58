#pragma once
// Reading HDMapping sessions (`.mjs`): its settings, scan (LAZ/LAS) file names, poses file and
// loop-closure edges, converted into our Session (paths made relative to `session.folder`).
//
// How the .mjs maps onto the Session (HDMapping's own loader is the reference for the meaning):
//  - like HDMapping, every file named in the .mjs is looked up in the .mjs folder by its file name
//    (the folders written in it are those of the machine that saved it);
//  - scans: `laz_file_names[i].file_name` -> scan id i (HDMapping refers to scans by index); the
//    names are kept as they are (HDMapping's scans are .laz files, which io reads);
//  - "Session Settings".initial_poses_file_name (RESSO .reg) -> initial poses; poses_file_name
//    (the poses after HDMapping's registration / pose graph) -> optimized poses, unless it is the
//    same file or equal to the initial poses; when only poses_file_name is set it gives the
//    initial poses. Poses are matched to scans by file name, as HDMapping does, and every scan
//    must have one;
//  - `loop_closure_edges` are made by the operator in HDMapping's manual loop-closure tool, so
//    they become Accepted loops with origin Manual and method "hdmapping": measurement from
//    (px, py, pz, om, fi, ka) = T_from^-1 T_to, information diag(w_px, w_py, w_pz, w_om, w_fi,
//    w_ka) (to first order the Tait-Bryan angle errors are the tangent rotation errors);
//  - the rest (offsets, output folders, ground_truth, per-scan fixed_* flags, ground and plain
//    control points) is kept verbatim in settings["hdmapping"] for the steps that will use it.
// Unknown keys are ignored (HDMapping adds keys over versions); known keys must have the right type.
#include <filesystem>

#include "mapstation/session/session.hpp"

namespace mapstation::session {

struct HdmappingImportOptions {
  // Folder the new session will be saved in; scan paths are made relative to it. Empty: the
  // folder of the .mjs file.
  std::filesystem::path session_folder;
};

// Fails with IoError naming the .mjs (or the poses file) and the JSON path of the problem.
Session importHdmappingSession(const std::filesystem::path& mjs_file, const HdmappingImportOptions& options = {});

}  // namespace mapstation::session
