#include "mapstation/gui/session_scene.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "mapstation/gui/crop_tool.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"

namespace mapstation::gui {
namespace {

using session::LoopStatus;
using session::Session;

Eigen::Vector3f position(const session::Pose3& pose) { return pose.translation().cast<float>(); }

// Golden-angle hues: neighbouring scans get clearly different colours.
Rgba scanColor(std::size_t index) {
  const float h = std::fmod(static_cast<float>(index) * 0.618034f, 1.0f) * 6.0f;
  const float x = 1.0f - std::abs(std::fmod(h, 2.0f) - 1.0f);
  float r = 0, g = 0, b = 0;
  if (h < 1) { r = 1; g = x; } else if (h < 2) { r = x; g = 1; } else if (h < 3) { g = 1; b = x; }
  else if (h < 4) { g = x; b = 1; } else if (h < 5) { r = x; b = 1; } else { r = 1; b = x; }
  auto c = [](float v) { return static_cast<std::uint8_t>(60 + 195 * v); };
  return {c(r), c(g), c(b), 255};
}

// Pick display (#18): the first pick of "Add loop" magenta, the second (or the selected scan
// beside a pick) cyan; a selected scan alone magenta. Everything else is dimmed.
bool pickDisplayActive(const SceneOptions& o) { return !o.marked_scans.empty() || o.selected_scan.has_value(); }
Rgba pickDisplayColor(const SceneOptions& o, session::ScanId id) {
  const auto it = std::find(o.marked_scans.begin(), o.marked_scans.end(), id);
  if (it != o.marked_scans.end()) return it == o.marked_scans.begin() ? palette::kSelectionFrom : palette::kSelectionTo;
  return o.marked_scans.empty() ? palette::kSelectionFrom : palette::kSelectionTo;
}

}  // namespace

const char* viewName(View view) {
  switch (view) {
    case View::Map: return "map";
    case View::Graph: return "graph";
    case View::Loops: return "loops";
    case View::Grid: return "grid";
    case View::Plan: return "plan";
  }
  return "map";
}

std::optional<View> viewFromName(const std::string& name) {
  for (View v : {View::Map, View::Graph, View::Loops, View::Grid, View::Plan}) {
    if (name == viewName(v)) return v;
  }
  return std::nullopt;
}

Rgba edgeKindColor(const std::string& kind) {
  if (kind == "odometry") return palette::kOdometryEdge;
  if (kind.find("suspect") != std::string::npos) return palette::kSuspectEdge;
  return palette::kAcceptedLoop;
}

Rgba loopStatusColor(LoopStatus status) {
  switch (status) {
    case LoopStatus::Accepted: return palette::kAcceptedLoop;
    case LoopStatus::Proposed: return palette::kProposedLoop;
    case LoopStatus::Rejected: return palette::kRejectedLoop;
  }
  return palette::kProposedLoop;
}

double correctionSize(const session::Scan& scan, const std::map<session::ScanId, Eigen::Vector3d>* before) {
  const auto best = scan.bestPose();
  if (!best) return 0.0;
  if (before) {
    const auto it = before->find(scan.id);
    if (it != before->end()) return (best->translation() - it->second).norm();
  }
  if (!scan.odometry) return 0.0;
  return (best->translation() - scan.odometry->translation()).norm();
}

std::string emptyViewReason(const Session& session, const SessionFiles& files, View view) {
  const bool any_pose = std::any_of(session.scans.begin(), session.scans.end(),
                                    [](const session::Scan& s) { return s.bestPose().has_value(); });
  switch (view) {
    case View::Map:
      if (session.scans.empty()) return "the session has no scans";
      if (!any_pose) return "no scan has a pose yet (run the odometry step)";
      return {};
    case View::Graph:
      if (session.edges.empty() && session.loop_closures.empty()) return "the session has no pose-graph edges yet (run the odometry step)";
      return {};
    case View::Loops:
      if (session.loop_closures.empty()) return "the session has no loop closures yet (run the loops step)";
      return {};
    case View::Grid:
      if (session.grid_map.empty()) return "the session has no grid map yet (run the flatten step)";
      if (!files.grid) return "the grid map cannot be read: " + files.grid_error;
      return {};
    case View::Plan:
      if (session.plan.empty()) return "the session has no plan yet (run the plan step)";
      if (!files.plan_error.empty()) return "the plan cannot be read: " + files.plan_error;
      if (files.plan.size() < 2) return "the plan has fewer than two waypoints";
      return {};
  }
  return {};
}

namespace {

// The grid's cells as RGBA (the costly part of a grid view: rebuilt only when the grid moves).
GridLayer makeGridLayer(const geometry::OccupancyGrid& g, bool map_view) {
  GridLayer layer;
  layer.revision = nextGridLayerRevision();  // also for the Map view's cells (unknown see-through)
  layer.width = g.width;
  layer.height = g.height;
  layer.resolution = g.resolution;
  layer.origin_x = g.origin_x;
  layer.origin_y = g.origin_y;
  layer.origin_yaw = g.origin_yaw;
  layer.pick_id = encodePick(PickKind::Grid, 0);
  layer.cells.resize(g.cells.size());
  for (std::size_t i = 0; i < g.cells.size(); ++i) {
    Rgba c = g.cells[i] == geometry::Occupancy::Occupied ? palette::kOccupied
             : g.cells[i] == geometry::Occupancy::Free   ? palette::kFree
                                                         : palette::kUnknown;
    if (map_view && g.cells[i] == geometry::Occupancy::Unknown) c[3] = 0;  // points show through
    layer.cells[i] = c;
  }
  return layer;
}

// The plan view's subject; an overlay of the map view; never in the grid view (the grid alone).
bool planShown(const SceneOptions& options, const SessionFiles& files) {
  return (options.view == View::Plan || (options.view == View::Map && options.overlays.plan)) && files.plan.size() >= 2;
}

float planHeight(const Scene& scene) { return scene.grid ? static_cast<float>(scene.grid->z) + 0.05f : 0.0f; }

Eigen::Vector3f planVertex(const Eigen::Vector3d& p, float z) {
  return Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), p.z() != 0.0 ? static_cast<float>(p.z()) : z);
}

// The animated plan: driven part bright, the rest dim, and the robot (disc, heading triangle,
// coverage footprint) at its position. Keys 20-23; `revision` moves with the robot.
void addPlanAnimation(Scene& scene, const SessionFiles& files, const SceneOptions& options, std::uint64_t revision) {
  if (!options.robot || !planShown(options, files)) return;
  const SceneOptions::Robot& r = *options.robot;
  const float z = planHeight(scene);
  const std::int32_t id = encodePick(PickKind::Plan, 0);
  const std::size_t seg = std::min(r.segment, files.plan.size() - 2);
  const Eigen::Vector3f here(static_cast<float>(r.position.x()), static_cast<float>(r.position.y()),
                             files.plan[seg].z() != 0.0 ? static_cast<float>(files.plan[seg].z()) : z);
  auto strip = [&](std::uint64_t key, float width) {
    LineLayer l;
    l.key = key;
    l.revision = revision;
    l.primitive = Primitive::LineStrip;
    l.width = width;
    l.on_top = true;
    return l;
  };
  LineLayer ahead = strip(20, 1.0f);
  ahead.vertices.push_back({here, palette::kPlanAhead, id});
  for (std::size_t i = seg + 1; i < files.plan.size(); ++i) ahead.vertices.push_back({planVertex(files.plan[i], z), palette::kPlanAhead, id});
  LineLayer done = strip(21, 3.0f);
  for (std::size_t i = 0; i <= seg; ++i) done.vertices.push_back({planVertex(files.plan[i], z), palette::kPlan, id});
  done.vertices.push_back({here, palette::kPlan, id});
  // The footprint circle and the heading triangle (nose at the radius, heading up the path).
  LineLayer outline = strip(22, 2.0f);
  outline.primitive = Primitive::Lines;
  const float rad = static_cast<float>(std::max(0.05, r.radius));
  auto at = [&](double angle, float dist) {
    return Eigen::Vector3f(here.x() + dist * static_cast<float>(std::cos(angle)), here.y() + dist * static_cast<float>(std::sin(angle)), here.z());
  };
  const int n = 32;
  for (int k = 0; k < n; ++k) {
    outline.vertices.push_back({at(2 * M_PI * k / n, rad), palette::kRobot, id});
    outline.vertices.push_back({at(2 * M_PI * (k + 1) / n, rad), palette::kRobot, id});
  }
  const Eigen::Vector3f tri[3] = {at(r.heading, rad), at(r.heading + 2.5, 0.6f * rad), at(r.heading - 2.5, 0.6f * rad)};
  for (int k = 0; k < 3; ++k) {
    outline.vertices.push_back({tri[k], palette::kRobot, id});
    outline.vertices.push_back({tri[(k + 1) % 3], palette::kRobot, id});
  }
  LineLayer disc = strip(23, 9.0f);  // visible however far the camera is
  disc.primitive = Primitive::Points;
  disc.vertices.push_back({here, palette::kRobot, id});
  if (ahead.vertices.size() >= 2) scene.lines.push_back(std::move(ahead));
  if (done.vertices.size() >= 2) scene.lines.push_back(std::move(done));
  scene.lines.push_back(std::move(outline));
  scene.lines.push_back(std::move(disc));
}

// Everything but the animation. `cached_grid`: the grid layer already made for these files
// (null: make it here).
Scene buildStaticScene(const Session& session, const DisplayCloudCache& clouds, const SessionFiles& files,
                       const SceneOptions& options, const GridLayer* cached_grid) {
  Scene scene;
  scene.coloring = options.coloring;
  scene.point_budget = options.point_budget;
  const View view = options.view;
  const session::LoopClosure* selected = options.selected_loop ? session.findLoop(*options.selected_loop) : nullptr;

  // Points: in the map view coloured as asked; dimmed behind graphs and loops; hidden over grids
  // unless a loop is selected.
  double z_min = 1e30, z_max = -1e30, max_correction = 0.0;
  if (options.show_points && view != View::Grid && view != View::Plan) {
    for (std::size_t i = 0; i < session.scans.size(); ++i) {
      const session::Scan& scan = session.scans[i];
      const auto pose = scan.bestPose();
      auto pts = clouds.get(scan.id);
      if (!pose || !pts) continue;
      PointLayer layer;
      layer.key = static_cast<std::uint64_t>(scan.id);
      layer.revision = session.revisions.scans;
      layer.points = withoutDeletedPoints(session, scan.id, std::move(pts), layer.revision);  // crop edits
      layer.model = pose->matrix().cast<float>();
      layer.pick_id = encodePick(PickKind::Scan, scan.id);
      layer.point_size = options.point_size;
      layer.value = static_cast<float>(correctionSize(scan, options.before.get()));
      max_correction = std::max(max_correction, static_cast<double>(layer.value));
      layer.color = options.coloring == PointColoring::Scan ? scanColor(i) : palette::kDimmedPoints;
      if (view != View::Map) layer.override_color = true, layer.color = palette::kDimmedPoints;
      if (selected && (scan.id == selected->from || scan.id == selected->to)) {
        layer.override_color = true;
        layer.color = scan.id == selected->from ? palette::kSelectionFrom : palette::kSelectionTo;
        layer.point_size = options.point_size + 1.0f;
      } else if (std::find(options.marked_scans.begin(), options.marked_scans.end(), scan.id) != options.marked_scans.end() ||
                 (options.selected_scan && *options.selected_scan == scan.id)) {
        layer.override_color = true;
        layer.color = pickDisplayColor(options, scan.id);
      } else if (selected || pickDisplayActive(options)) {
        layer.override_color = true;  // the rest recedes so the pair stands out
        layer.color = palette::kDimmedPoints;
      }
      // Pick display (#18): the selected loop's pair, the picks and the selected scan drawn whole, on top.
      layer.on_top = layer.override_color && layer.color != palette::kDimmedPoints;
      const double z = pose->translation().z();
      z_min = std::min(z_min, z);
      z_max = std::max(z_max, z);
      if (options.hidden_scans.count(scan.id)) continue;  // hidden in the scan list (#18)
      scene.points.push_back(std::move(layer));
    }
  }
  if (z_min <= z_max) {
    // Heights relative to the sensor track: floor below, ceiling above.
    const double top = options.clip_above_track > 0 ? z_max + options.clip_above_track : z_max + 2.0;
    scene.height_range = Eigen::Vector2f(static_cast<float>(z_min - 1.0), static_cast<float>(top));
    if (options.clip_above_track > 0) scene.clip_above = static_cast<float>(top);
  }
  scene.value_range = Eigen::Vector2f(0.f, static_cast<float>(std::max(0.05, max_correction)));

  const std::uint64_t pose_rev = session.revisions.poses;
  // Best poses by scan id, looked up once (edges and loops name their scans by id).
  std::unordered_map<session::ScanId, std::optional<session::Pose3>> best;
  const bool map_loops = view == View::Map && options.overlays.loop_edges;  // overlay (#18)
  if (view == View::Graph || view == View::Loops || selected || map_loops) {
    best.reserve(session.scans.size());
    for (const auto& scan : session.scans) best.emplace(scan.id, scan.bestPose());
  }
  auto poseOf = [&](session::ScanId id) -> std::optional<session::Pose3> {
    const auto it = best.find(id);
    return it == best.end() ? std::nullopt : it->second;
  };

  // The trajectory (map view) as one strip through the best poses.
  if ((view == View::Map || view == View::Plan) && options.overlays.trajectory) {
    LineLayer traj;
    traj.key = 1;
    traj.revision = pose_rev;
    traj.primitive = Primitive::LineStrip;
    for (const auto& scan : session.scans) {
      if (const auto p = scan.bestPose()) traj.vertices.push_back({position(*p), palette::kTrajectory, encodePick(PickKind::Vertex, scan.id)});
    }
    if (view == View::Plan) traj.width = 1.0f;
    if (traj.vertices.size() >= 2) scene.lines.push_back(std::move(traj));
  }

  // The trajectory before the last optimisation, as a ghost over the points.
  if (options.show_before && options.before && !options.before->empty() &&
      (view == View::Map || view == View::Graph || view == View::Loops)) {
    LineLayer ghost;
    ghost.key = 7;
    // A new "before" comes with the pose change that replaced it: the pose revision moves too.
    ghost.revision = pose_rev * 1000003ull + reinterpret_cast<std::uintptr_t>(options.before.get());
    ghost.primitive = Primitive::LineStrip;
    ghost.width = 2.0f;
    ghost.on_top = true;
    for (const auto& scan : session.scans) {
      const auto it = options.before->find(scan.id);
      if (it != options.before->end()) ghost.vertices.push_back({it->second.cast<float>(), palette::kBeforeTrajectory, encodePick(PickKind::Vertex, scan.id)});
    }
    if (ghost.vertices.size() >= 2) scene.lines.push_back(std::move(ghost));
  }

  // Pose-graph edges by kind, vertices as markers.
  if (view == View::Graph) {
    // Vertices first, edges over them: consecutive scans are centimetres apart, so markers drawn
    // last would hide the odometry chain.
    LineLayer vertices;
    vertices.key = 3;
    vertices.revision = pose_rev;
    vertices.primitive = Primitive::Points;
    vertices.width = 3.0f;
    for (const auto& scan : session.scans) {
      if (const auto p = scan.bestPose()) vertices.vertices.push_back({position(*p), palette::kVertex, encodePick(PickKind::Vertex, scan.id)});
    }
    scene.lines.push_back(std::move(vertices));
    LineLayer edges;
    edges.key = 2;
    edges.revision = pose_rev * 1000003ull + session.revisions.edges;
    edges.on_top = true;
    for (std::size_t i = 0; i < session.edges.size(); ++i) {
      const auto& e = session.edges[i];
      const auto a = poseOf(e.from), b = poseOf(e.to);
      if (!a || !b) continue;
      const std::int32_t id = encodePick(PickKind::Edge, static_cast<std::int64_t>(i));
      edges.vertices.push_back({position(*a), edgeKindColor(e.kind), id});
      edges.vertices.push_back({position(*b), edgeKindColor(e.kind), id});
    }
    scene.lines.push_back(std::move(edges));
  }

  // Loop closures by status (graph and loops views; the map view shows the selected one).
  if (view == View::Graph || view == View::Loops || selected || map_loops) {
    LineLayer loops;
    loops.key = 4;
    loops.revision = pose_rev * 1000003ull + session.revisions.loops;
    loops.width = 3.0f;
    loops.on_top = true;
    for (const auto& loop : session.loop_closures) {
      if (view == View::Map && !map_loops && selected && loop.id != selected->id) continue;
      const auto a = poseOf(loop.from), b = poseOf(loop.to);
      if (!a || !b) continue;
      const std::int32_t id = encodePick(PickKind::Loop, loop.id);
      const Rgba c = loopStatusColor(loop.status);
      loops.vertices.push_back({position(*a), c, id});
      loops.vertices.push_back({position(*b), c, id});
    }
    scene.lines.push_back(std::move(loops));
    if (view == View::Loops && options.overlays.trajectory) {
      LineLayer traj;
      traj.key = 5;
      traj.revision = pose_rev;
      traj.primitive = Primitive::LineStrip;
      traj.width = 1.0f;
      for (const auto& scan : session.scans) {
        if (const auto p = scan.bestPose()) traj.vertices.push_back({position(*p), palette::kOdometryEdge, encodePick(PickKind::Vertex, scan.id)});
      }
      if (traj.vertices.size() >= 2) scene.lines.push_back(std::move(traj));
    }
  }

  // The grid as a textured quad under everything, and the plan over it.
  if ((view == View::Grid || view == View::Plan || (view == View::Map && options.overlays.grid)) && files.grid) {
    scene.grid = cached_grid ? *cached_grid : makeGridLayer(*files.grid, view == View::Map);
    scene.grid->z = z_min <= z_max ? z_min - 1.0 : 0.0;
  }
  if (planShown(options, files) && !options.robot) {
    LineLayer plan;
    plan.key = 6;
    plan.revision = session.revisions.plan;
    plan.primitive = Primitive::LineStrip;
    plan.width = 2.0f;
    plan.on_top = true;
    const float z = scene.grid ? static_cast<float>(scene.grid->z) + 0.05f : 0.0f;
    for (const auto& p : files.plan) {
      plan.vertices.push_back({Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                               p.z() != 0.0 ? static_cast<float>(p.z()) : z),
                               palette::kPlan, encodePick(PickKind::Plan, 0)});
    }
    scene.lines.push_back(std::move(plan));
  }
  return scene;
}

}  // namespace

Scene buildScene(const Session& session, const DisplayCloudCache& clouds, const SessionFiles& files,
                 const SceneOptions& options) {
  Scene scene = buildStaticScene(session, clouds, files, options, nullptr);
  addPlanAnimation(scene, files, options, 0);
  return scene;
}

struct SceneCache::Key {
  std::string folder;
  session::Revisions revisions;
  std::uint64_t clouds = 0, grid_revision = 0, plan_revision = 0;
  std::string grid_file, plan_file;
  bool has_grid = false;
  std::size_t plan_size = 0;
  View view = View::Map;
  PointColoring coloring = PointColoring::Height;
  std::optional<session::LoopId> selected_loop;
  std::vector<session::ScanId> marked_scans;
  std::optional<session::ScanId> selected_scan;
  std::size_t point_budget = 0;
  float point_size = 0, clip_above_track = 0;
  bool show_points = true, show_before = false, animated = false;
  const void* before = nullptr;
  Overlays overlays;  // #18
  std::set<session::ScanId> hidden_scans;  // per-scan show / hide (#18), set after construction

  Key(const Session& s, const DisplayCloudCache& c, const SessionFiles& f, const SceneOptions& o)
      : folder(s.folder.string()), revisions(s.revisions), clouds(c.generation()), grid_revision(f.grid_revision),
        plan_revision(f.plan_revision), grid_file(f.grid_file), plan_file(f.plan_file), has_grid(f.grid.has_value()),
        plan_size(f.plan.size()), view(o.view), coloring(o.coloring), selected_loop(o.selected_loop),
        marked_scans(o.marked_scans), selected_scan(o.selected_scan), point_budget(o.point_budget),
        point_size(o.point_size), clip_above_track(o.clip_above_track), show_points(o.show_points),
        show_before(o.show_before), animated(o.robot.has_value()), before(o.before.get()), overlays(o.overlays) {}

  bool operator==(const Key& k) const {
    if (hidden_scans != k.hidden_scans) return false;  // per-scan show / hide (#18)
    const auto& a = revisions;
    const auto& b = k.revisions;
    return folder == k.folder && a.scans == b.scans && a.poses == b.poses && a.edges == b.edges && a.loops == b.loops &&
           a.grid == b.grid && a.plan == b.plan && a.settings == b.settings && a.deletions == b.deletions &&
           clouds == k.clouds &&
           grid_revision == k.grid_revision && plan_revision == k.plan_revision && grid_file == k.grid_file &&
           plan_file == k.plan_file && has_grid == k.has_grid && plan_size == k.plan_size && view == k.view &&
           coloring == k.coloring && selected_loop == k.selected_loop && marked_scans == k.marked_scans &&
           selected_scan == k.selected_scan && point_budget == k.point_budget && point_size == k.point_size &&
           clip_above_track == k.clip_above_track && show_points == k.show_points && show_before == k.show_before &&
           animated == k.animated && before == k.before && overlays == k.overlays;
  }
};

void SceneCache::clear() {
  key_.reset();
  grid_.reset();
  grid_revision_ = ~0ull;
  scene_ = Scene();
  static_lines_ = 0;
}

const Scene& SceneCache::update(const Session& session, const DisplayCloudCache& clouds, const SessionFiles& files,
                                const SceneOptions& options) {
  auto key = std::make_shared<Key>(session, clouds, files, options);
  key->hidden_scans = options.hidden_scans;  // per-scan show / hide (#18)
  if (!key_ || !(*key_ == *key)) {
    const bool map_view = options.view == View::Map;
    if (!files.grid) {
      grid_.reset();
      grid_revision_ = ~0ull;
    } else if (!grid_ || grid_revision_ != files.grid_revision || grid_file_ != files.grid_file || grid_map_view_ != map_view) {
      grid_ = makeGridLayer(*files.grid, map_view);
      grid_revision_ = files.grid_revision;
      grid_file_ = files.grid_file;
      grid_map_view_ = map_view;
      ++grid_builds_;
    }
    scene_ = buildStaticScene(session, clouds, files, options, grid_ ? &*grid_ : nullptr);
    static_lines_ = scene_.lines.size();
    key_ = std::move(key);
    ++builds_;
  }
  // The animation: replaced every frame, re-uploaded only when the robot moved.
  scene_.lines.erase(scene_.lines.begin() + static_cast<std::ptrdiff_t>(static_lines_), scene_.lines.end());
  if (options.robot) {
    const auto& r = *options.robot;
    if (!last_robot_ || last_robot_->position != r.position || last_robot_->heading != r.heading ||
        last_robot_->segment != r.segment || last_robot_->radius != r.radius || builds_ != last_robot_build_) {
      ++overlay_revision_;
      last_robot_ = r;
      last_robot_build_ = builds_;
    }
    addPlanAnimation(scene_, files, options, overlay_revision_);
  }
  return scene_;
}

}  // namespace mapstation::gui
