// The soak's session and steps (see gui_soak_actions.hpp): the synthetic session it drives, the
// step registry with the delayed posegraph and refine, and the fingerprint of what the actions
// can change.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "gui_soak_actions.hpp"
#include "gui_test_session.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "test_data.hpp"

namespace mapstation::test::soak {
namespace {

// A 64-bit FNV-1a of bytes: cells compared without keeping them as text.
std::uint64_t hashBytes(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

void appendPose(std::string& text, const std::optional<session::Pose3>& pose) {
  if (!pose) {
    text += "-,";
    return;
  }
  char buf[96];
  const Eigen::Vector3d t = pose->translation();
  std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f,", t.x(), t.y(), t.z(), pose->rotation()(0, 1));
  text += buf;
}

// A real step that first waits `delay_ms` (cancellable, reporting progress): on the soak's small
// session posegraph and refine end in a few milliseconds, before a stroke or a Cancel could reach
// them; the operator's 28 s refine could be cancelled and refused.
std::atomic<int> g_step_delay_ms{2000};

class DelayedStep : public pipeline::Step {
 public:
  DelayedStep(std::unique_ptr<pipeline::Step> step, int delay_ms) : step_(std::move(step)), delay_ms_(delay_ms) {}
  std::string name() const override { return step_->name(); }
  nlohmann::json options() const override { return step_->options(); }
  pipeline::StepResult run(const session::Session& snapshot, pipeline::Progress& progress) override {
    for (int waited = 0; waited < delay_ms_; waited += 10) {
      pipeline::throwIfCancelled(progress);
      progress.report(0.0, "waiting (soak delay)");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return step_->run(snapshot, progress);
  }

 private:
  std::unique_ptr<pipeline::Step> step_;
  int delay_ms_;
};

}  // namespace

pipeline::StepRegistry soakRegistry() {
  pipeline::StepRegistry registry = withSlowOdometry(pipeline::StepRegistry::standard(), SlowOdometry{40, 15, 0.01});
  const pipeline::StepRegistry standard = pipeline::StepRegistry::standard();
  for (const std::string step : {"posegraph", "refine"}) {
    registry.implement(
        step, [standard, step](const nlohmann::json& options) { return std::make_unique<DelayedStep>(standard.create(step, options), g_step_delay_ms.load()); },
        standard.optionSpecs(step));
  }
  return registry;
}

std::filesystem::path makeSoakSession(const std::string& name) {
  const auto dir = freshTempDir(name);
  makeGuiTestSession(dir, 6, 3, [&dir](session::Session& s) {
    // Sideways steps of different sizes: no loop line (from scan 0) runs through another scan.
    const double wander[] = {0.0, 0.6, -0.5, 0.4, -0.7, 0.8};
    for (auto& scan : s.scans) scan.odometry->translation().y() = wander[scan.id % 6];
    geometry::OccupancyGrid grid(160, 120, 0.1, geometry::Occupancy::Free);
    grid.origin_x = -4.0;
    grid.origin_y = -6.0;
    for (int x = 0; x < grid.width; ++x) grid.at(x, 20) = geometry::Occupancy::Occupied;
    std::filesystem::create_directories(dir / "map");
    io::writeGridMap(dir / "map" / "grid.yaml", grid);
    s.grid_map = "map/grid.yaml";
    s.settings["posegraph"] = {{"init", "poses"}};
    s.settings["refine"] = {{"max_iterations", 3}, {"quality", false}};
    s.settings["plan"] = {{"time_limit", 0.5}, {"radius", 0.4}, {"generations", 20}};
  });
  return dir;
}

void setStepDelay(int milliseconds) { g_step_delay_ms.store(milliseconds); }

std::string fingerprint(const session::Session& s) {
  std::string text;
  for (const auto& loop : s.loop_closures) {
    text += std::to_string(loop.id) + ":" + std::to_string(static_cast<int>(loop.status)) + ":";
    appendPose(text, loop.measurement);
  }
  text += "|";
  for (const auto& scan : s.scans) {
    appendPose(text, scan.odometry);
    appendPose(text, scan.optimized);
    appendPose(text, scan.refined);
  }
  text += "|grid " + s.grid_map;
  if (s.grid_data) {
    const auto& g = s.grid_data->grid;
    text += " " + std::to_string(g.width) + "x" + std::to_string(g.height) + " " +
            std::to_string(hashBytes(g.cells.data(), g.cells.size() * sizeof(g.cells[0]))) + " nogo " +
            std::to_string(s.grid_data->nogo.count());
  }
  text += "|plan " + s.plan + " " + (s.plan_data ? std::to_string(hashBytes(s.plan_data->csv.data(), s.plan_data->csv.size())) : "-");
  text += "|" + s.settings.dump();
  // The crop edits (#18): each deletion's scan, outline and depths.
  text += "|deleted";
  for (const auto& d : s.point_deletions) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %lld:%zu:%.6f:%.6f", static_cast<long long>(d.scan), d.outline.size(), d.depth_min, d.depth_max);
    text += buf;
    for (const auto& p : d.outline) text += std::to_string(hashBytes(p.data(), sizeof(double) * 2) % 1000003);
  }
  return text;
}

}  // namespace mapstation::test::soak
