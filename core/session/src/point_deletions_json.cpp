// session.json's "point_deletions" (see point_deletions_json.hpp).
#include "point_deletions_json.hpp"

#include <string>

#include "mapstation/session/point_deletions.hpp"

namespace mapstation::session::detail {
namespace {

using nlohmann::json;

// Exactly `count` finite numbers.
std::vector<double> numbers(const JsonFields& f, const json& value, std::size_t count, const std::string& path,
                            const std::string& what) {
  f.expectArray(value, path);
  if (value.size() != count) {
    f.fail(path, "expected " + what + ", got " + std::to_string(value.size()) + " values");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(f.finiteNumber(value[i], indexPath(path, i)));
  return out;
}

PointDeletion deletionFromJson(const JsonFields& f, const json& j, const std::string& path,
                               const std::set<ScanId>& scan_ids) {
  f.expectObject(j, path);
  f.rejectUnknownKeys(j, {"scan", "projection", "outline", "depth", "ceiling"}, path);
  PointDeletion d;
  d.scan = f.integer(f.require(j, "scan", path), childPath(path, "scan"));
  if (!scan_ids.count(d.scan)) f.fail(childPath(path, "scan"), "unknown scan id " + std::to_string(d.scan));
  const std::string projection_path = childPath(path, "projection");
  const auto m = numbers(f, f.require(j, "projection", path), 16, projection_path, "16 numbers (a 4x4 matrix, row by row)");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d.projection(r, c) = m[static_cast<std::size_t>(4 * r + c)];
  const std::string outline_path = childPath(path, "outline");
  const json& outline = f.require(j, "outline", path);
  f.expectArray(outline, outline_path);
  if (outline.size() < 3) {
    f.fail(outline_path, "needs at least 3 [u, v] vertices, has " + std::to_string(outline.size()));
  }
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const auto uv = numbers(f, outline[i], 2, indexPath(outline_path, i), "a [u, v] pair");
    d.outline.emplace_back(uv[0], uv[1]);
  }
  const std::string depth_path = childPath(path, "depth");
  const auto depth = numbers(f, f.require(j, "depth", path), 2, depth_path, "[min, max]");
  d.depth_min = depth[0];
  d.depth_max = depth[1];
  if (d.depth_min > d.depth_max) f.fail(depth_path, "min is greater than max");
  if (const auto it = j.find("ceiling"); it != j.end()) {  // optional: crops made under a ceiling cut
    const std::string ceiling_path = childPath(path, "ceiling");
    const auto c = numbers(f, *it, 4, ceiling_path, "4 numbers (a plane a x + b y + c z + d)");
    d.ceiling = Eigen::Vector4d(c[0], c[1], c[2], c[3]);
    if (d.ceiling->head<3>().norm() < 1e-9) f.fail(ceiling_path, "the plane has no normal (a, b, c all zero)");
  }
  return d;
}

}  // namespace

json pointDeletionsToJson(const std::vector<PointDeletion>& deletions) {
  json out = json::array();
  for (const PointDeletion& d : deletions) {
    json m = json::array();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m.push_back(d.projection(r, c));
    json outline = json::array();
    for (const auto& v : d.outline) outline.push_back({v.x(), v.y()});
    json record = {{"scan", d.scan}, {"projection", std::move(m)}, {"outline", std::move(outline)},
                   {"depth", {d.depth_min, d.depth_max}}};
    if (d.ceiling) record["ceiling"] = {d.ceiling->x(), d.ceiling->y(), d.ceiling->z(), d.ceiling->w()};
    out.push_back(std::move(record));
  }
  return out;
}

std::vector<PointDeletion> pointDeletionsFromJson(const JsonFields& f, const json& value,
                                                  const std::set<ScanId>& scan_ids) {
  f.expectArray(value, "point_deletions");
  std::vector<PointDeletion> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(deletionFromJson(f, value[i], indexPath("point_deletions", i), scan_ids));
  }
  return out;
}

}  // namespace mapstation::session::detail
