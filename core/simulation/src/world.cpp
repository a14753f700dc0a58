#include "mapstation/simulation/world.hpp"

#include <cmath>
#include <limits>

#include "json_object.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::simulation {
namespace {

using detail::JsonObject;

constexpr double kDegToRad = M_PI / 180.0;

// R = Rz(yaw) * Ry(pitch) * Rx(roll), angles in degrees: the usual vehicle convention.
Eigen::Matrix3d rotationFromRollPitchYawDeg(const Eigen::Vector3d& rpy_deg) {
  return (Eigen::AngleAxisd(rpy_deg.z() * kDegToRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg.y() * kDegToRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg.x() * kDegToRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The translations an entry is replicated by: one zero offset, a "grid" or a list of "offsets".
std::vector<Eigen::Vector3d> readCopies(JsonObject& entry) {
  const bool has_grid = entry.has("grid"), has_offsets = entry.has("offsets");
  if (has_grid && has_offsets) entry.fail("use either \"grid\" or \"offsets\", not both");
  std::vector<Eigen::Vector3d> copies;
  if (has_offsets) {
    const auto& list = entry.array("offsets");
    if (list.size() > kMaxWorldPrimitives) entry.failKey("offsets", "too many offsets");
    for (std::size_t i = 0; i < list.size(); ++i) {
      copies.push_back(detail::numberArray(list[i], 3, entry.childWhere("offsets", i), entry.file()));
    }
    if (copies.empty()) entry.failKey("offsets", "empty list (leave the entry out instead)");
    return copies;
  }
  if (!has_grid) return {Eigen::Vector3d::Zero()};
  JsonObject grid = entry.object("grid");
  const Eigen::Vector3d count = grid.vector3("count");
  const Eigen::Vector3d step = grid.vector3("step", Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) {
    if (count[i] < 1 || count[i] != std::floor(count[i]) || count[i] > 10000) {
      grid.failKey("count", "each count must be a whole number in [1, 10000]");
    }
  }
  const auto nx = static_cast<long>(count.x()), ny = static_cast<long>(count.y()), nz = static_cast<long>(count.z());
  if (static_cast<double>(nx) * ny * nz > static_cast<double>(kMaxWorldPrimitives)) {
    grid.failKey("count", "grid has more than " + std::to_string(kMaxWorldPrimitives) + " cells");
  }
  std::vector<Eigen::Vector3d> skip;
  if (grid.has("skip")) {
    const auto& list = grid.array("skip");
    for (std::size_t i = 0; i < list.size(); ++i) {
      skip.push_back(detail::numberArray(list[i], 3, grid.childWhere("skip", i), grid.file()));
    }
  }
  grid.rejectUnknownKeys();
  for (long k = 0; k < nz; ++k) {
    for (long j = 0; j < ny; ++j) {
      for (long i = 0; i < nx; ++i) {
        const Eigen::Vector3d cell{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
        bool skipped = false;
        for (const auto& s : skip) skipped = skipped || s == cell;
        if (!skipped) copies.push_back(cell.cwiseProduct(step));
      }
    }
  }
  if (copies.empty()) grid.fail("every cell is skipped");
  return copies;
}

class WorldReader {
 public:
  WorldReader(World& world, std::filesystem::path file) : world_(world), file_(std::move(file)) {}

  // Appends the primitives of one entry (recursing into groups), moved by `offset`.
  void readEntry(const nlohmann::json& value, const std::string& where, const Eigen::Vector3d& offset) {
    JsonObject entry(value, where, file_);
    const std::string type = entry.string("type");
    const std::string label = entry.string("label", where);
    const auto copies = readCopies(entry);
    if (type == "group") {
      const auto& children = entry.array("children");
      entry.rejectUnknownKeys();
      for (const auto& copy : copies) {
        for (std::size_t i = 0; i < children.size(); ++i) {
          readEntry(children[i], entry.childWhere("children", i), offset + copy);
        }
      }
      return;
    }
    const Shape shape = readShape(entry, type);
    const std::string surface_name = entry.string("surface");
    const int surface = world_.surfaceIndex(surface_name);
    if (surface < 0) entry.failKey("surface", "unknown surface \"" + surface_name + "\" (declare it under \"surfaces\")");
    entry.rejectUnknownKeys();
    if (world_.primitives.size() + copies.size() > kMaxWorldPrimitives) {
      entry.fail("the world expands to more than " + std::to_string(kMaxWorldPrimitives) + " primitives");
    }
    for (const auto& copy : copies) world_.primitives.push_back({translated(shape, offset + copy), surface, label});
  }

 private:
  Shape readShape(JsonObject& entry, const std::string& type) {
    if (type == "box") {
      Box box;
      if (entry.has("min") || entry.has("max")) {
        // Axis-aligned form: two opposite corners.
        const Eigen::Vector3d lo = entry.vector3("min"), hi = entry.vector3("max");
        if ((hi - lo).minCoeff() <= 0.0) entry.fail("\"max\" must exceed \"min\" on every axis");
        box.center = 0.5 * (lo + hi);
        box.half_size = 0.5 * (hi - lo);
        return box;
      }
      box.center = entry.vector3("center");
      const Eigen::Vector3d size = entry.vector3("size");
      if (size.minCoeff() <= 0.0) entry.failKey("size", "every size must be positive");
      box.half_size = 0.5 * size;
      if (entry.has("yaw_deg") && entry.has("rotation_deg")) entry.fail("use either \"yaw_deg\" or \"rotation_deg\"");
      if (entry.has("yaw_deg")) {
        box.rotation = rotationFromRollPitchYawDeg({0.0, 0.0, entry.number("yaw_deg")});
      } else if (entry.has("rotation_deg")) {
        box.rotation = rotationFromRollPitchYawDeg(entry.vector3("rotation_deg"));
      }
      return box;
    }
    if (type == "cylinder") {
      Cylinder c;
      c.base = entry.vector3("base");
      const Eigen::Vector3d axis = entry.vector3("axis", Eigen::Vector3d::UnitZ());
      if (axis.norm() < 1e-9) entry.failKey("axis", "must not be zero");
      c.axis = axis.normalized();
      c.length = entry.positive("length");
      c.radius = entry.positive("radius");
      return c;
    }
    if (type == "quad") {
      Quad q;
      q.origin = entry.vector3("origin");
      q.edge_u = entry.vector3("edge_u");
      q.edge_v = entry.vector3("edge_v");
      if (q.edge_u.cross(q.edge_v).norm() < 1e-9) entry.fail("\"edge_u\" and \"edge_v\" must span a parallelogram");
      return q;
    }
    entry.failKey("type", "unknown type \"" + type + "\" (box, cylinder, quad or group)");
  }

  World& world_;
  std::filesystem::path file_;
};

}  // namespace

int World::surfaceIndex(const std::string& surface_name) const {
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    if (surfaces[i].name == surface_name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::AlignedBox3d World::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& p : primitives) box.extend(simulation::bounds(p.shape));
  return box;
}

double World::clearance(const Eigen::Vector3d& point, std::size_t* nearest) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const double d = distance(primitives[i].shape, point);
    if (d < best) {
      best = d;
      if (nearest) *nearest = i;
    }
  }
  return best;
}

World worldFromJson(const nlohmann::json& json, const std::filesystem::path& source) {
  JsonObject root(json, "", source);
  World world;
  world.name = root.string("name");
  world.description = root.string("description", "");
  if (root.has("format")) {
    if (root.string("format") != "mapstation-world") root.failKey("format", "expected \"mapstation-world\"");
  }
  if (root.has("version") && root.integer("version", 1, 1) != 1) root.failKey("version", "unsupported");
  JsonObject surfaces = root.object("surfaces");
  for (const auto& item : json.at("surfaces").items()) {
    const double reflectivity = surfaces.number(item.key());
    if (reflectivity < 0.0 || reflectivity > 255.0) surfaces.failKey(item.key(), "reflectivity must be in [0, 255]");
    world.surfaces.push_back({item.key(), reflectivity});
  }
  if (world.surfaces.empty()) root.failKey("surfaces", "no surface declared");
  const auto& primitives = root.array("primitives");
  root.rejectUnknownKeys();
  WorldReader reader(world, source);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    reader.readEntry(primitives[i], root.childWhere("primitives", i), Eigen::Vector3d::Zero());
  }
  if (world.primitives.empty()) root.failKey("primitives", "the world has no primitive");
  return world;
}

World loadWorld(const std::filesystem::path& file) { return worldFromJson(detail::parseJsonFile(file), file); }

}  // namespace mapstation::simulation
