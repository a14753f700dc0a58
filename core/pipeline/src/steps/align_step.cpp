#include "align_step.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/point_deletions.hpp"

namespace mapstation::pipeline {
namespace {

class AlignStep : public Step {
 public:
  explicit AlignStep(session::LoopId loop) : loop_(loop) {}

  std::string name() const override { return "align"; }
  nlohmann::json options() const override { return {{"loop", loop_}}; }

  StepResult run(const session::Session& snapshot, Progress& progress) override {
    const std::string label = "align loop " + std::to_string(loop_);
    const session::LoopClosure* found = snapshot.findLoop(loop_);
    if (!found) throw std::runtime_error(label + ": the session has no loop " + std::to_string(loop_));
    const session::LoopClosure start = *found;
    progress.report(0.1, "reading the two scans");
    auto read = [&](session::ScanId scan) {
      const session::Scan* s = snapshot.findScan(scan);
      if (!s) throw std::runtime_error("loop " + std::to_string(start.id) + " names unknown scan " + std::to_string(scan));
      return session::readScanCloud(snapshot, *s).points;  // less the crop edits
    };
    const auto target = read(start.from), source = read(start.to);
    throwIfCancelled(progress);
    progress.report(0.4, "point-to-plane ICP");
    const registration::RegistrationResult r =
        registration::registerClouds(source, target, start.measurement, registration::RegistrationOptions{});
    StepResult result;
    result.summary.figures = {{"loop", loop_},           {"usable", r.usable()},  {"fitness", r.fitness},
                              {"inlier_rmse", r.inlier_rmse}, {"iterations", r.iterations}, {"method", r.method}};
    // What the GUI's loop workbench shows beside fitness and RMSE (#18).
    result.summary.figures["inliers"] = r.inliers;
    const geometry::Vector6d information_diagonal = r.information.diagonal();
    result.summary.figures["information_diagonal"] = std::vector<double>(information_diagonal.data(), information_diagonal.data() + 6);
    if (!r.usable()) {
      // Nothing to change: the loop keeps its measurement, and the summary says why.
      result.summary.text = label + " not applied: " + r.summary();
      return result;
    }
    session::LoopClosure aligned = start;
    aligned.measurement = r.T_target_source;
    aligned.fitness = std::clamp(r.fitness, 0.0, 1.0);
    aligned.inlier_rmse = r.inlier_rmse;
    aligned.method = r.method;
    // One patch replacing the loop list: one undo for the whole alignment.
    session::SessionPatch patch;
    patch.loop_closures = snapshot.loop_closures;
    for (auto& l : *patch.loop_closures) {
      if (l.id == aligned.id) l = aligned;
    }
    result.command = session::makePatchCommand(label, std::move(patch));
    result.summary.text = r.summary();
    result.summary.timings = {{"preprocessing", r.preprocessing_ms / 1000.0}, {"registration", r.registration_ms / 1000.0}};
    progress.report(1.0, "done");
    return result;
  }

 private:
  session::LoopId loop_;
};

}  // namespace

std::unique_ptr<Step> makeAlignStep(const nlohmann::json& options) {
  if (!options.is_object()) throw std::invalid_argument("align: options must be a JSON object");
  for (const auto& [key, value] : options.items()) {
    if (key != "loop") throw std::invalid_argument("align: unknown option '" + key + "' (the only option is \"loop\")");
  }
  const auto it = options.find("loop");
  if (it == options.end()) throw std::invalid_argument("align: option 'loop' (the loop closure's id) is required");
  if (!it->is_number_integer()) throw std::invalid_argument("align: option 'loop' must be an integer loop id");
  return std::make_unique<AlignStep>(it->get<session::LoopId>());
}

}  // namespace mapstation::pipeline
