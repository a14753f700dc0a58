#pragma once
// session.json's optional "point_deletions" (the crop edits, point_deletion.hpp). Private to
// core/session: session_json.cpp reads and writes it with the rest of the session.
//
//   point_deletions  array (optional; written only when not empty, so sessions without crop
//                    edits keep their files as they were); each
//                    {scan (a scan id), projection (16 numbers, the 4x4 matrix row by row),
//                     outline (at least 3 [u, v] pairs), depth ([min, max], min <= max),
//                     ceiling (optional: 4 numbers, the plane a x + b y + c z + d <= 0 of the
//                     points kept in the volume; a crop made under the view's ceiling cut)}
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "json_fields.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::session::detail {

nlohmann::json pointDeletionsToJson(const std::vector<PointDeletion>& deletions);
// Errors through `f` at "point_deletions[i].<key>": not an array / object, unknown keys, wrong
// counts or types, NaN/Inf, an empty depth span, unknown scan ids.
std::vector<PointDeletion> pointDeletionsFromJson(const JsonFields& f, const nlohmann::json& value,
                                                  const std::set<ScanId>& scan_ids);

}  // namespace mapstation::session::detail
