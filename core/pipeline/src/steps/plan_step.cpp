#include "plan_step.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/nogo_mask.hpp"
#include "mapstation/planning/plan_output.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::pipeline {
namespace {

// plan.csv, plan-2.csv, ... : the first name not taken (with its .json beside it).
std::filesystem::path uniquePlanPath(const std::filesystem::path& folder) {
  for (int i = 1;; ++i) {
    const std::string stem = i == 1 ? "plan" : "plan-" + std::to_string(i);
    const auto csv = folder / (stem + ".csv");
    if (!std::filesystem::exists(csv) && !std::filesystem::exists(folder / (stem + ".json"))) return csv;
  }
}

class PlanStep : public Step {
 public:
  explicit PlanStep(planning::CoveragePlanOptions options) : options_(std::move(options)) {}
  std::string name() const override { return "plan"; }
  nlohmann::json options() const override { return planOptionsToJson(options_); }

  StepResult run(const session::Session& snapshot, Progress& progress) override {
    if (snapshot.grid_map.empty()) {
      throw std::runtime_error("the session has no grid map to plan on (run flatten or import one first)");
    }
    if (snapshot.folder.empty()) throw std::runtime_error("the session has no folder to write the plan into");
    const std::filesystem::path yaml = snapshot.resolve(snapshot.grid_map);
    progress.report(0.0, "reading " + yaml.string());
    io::GridLoadOptions load;
    // Gray 205 read as free would send the robot into unmapped space: plan it as unknown.
    load.gray205_as_unknown = io::unknownGrayCountsAsFree(io::readGridMapYaml(yaml));
    io::ReadReport report;
    const geometry::OccupancyGrid grid = io::readGridMap(yaml, &report, load);
    std::vector<std::uint8_t> nogo;
    std::size_t nogo_cells = 0;
    if (const auto mask = mapping::readNoGoMaskFor(yaml, grid.width, grid.height)) {
      nogo = mask->nogo;
      nogo_cells = mask->count();
    }
    throwIfCancelled(progress);
    progress.report(0.1, "planning");
    planning::CoveragePlan plan;
    try {
      plan = planning::planCoverage(grid, nogo, options_);
    } catch (const planning::PlanningError& e) {
      throw std::runtime_error(yaml.string() + ": " + e.what());
    }
    throwIfCancelled(progress);
    const std::filesystem::path csv = uniquePlanPath(snapshot.folder);
    io::writeFileAtomically(csv, planning::planCsv(plan));
    auto json_report = planning::planReport(plan, options_);
    json_report["map"] = snapshot.grid_map;
    io::writeFileAtomically(std::filesystem::path(csv).replace_extension(".json"), json_report.dump(2) + "\n");
    progress.report(1.0, "plan written");

    session::SessionPatch patch;
    patch.plan = session::pathRelativeTo(csv, snapshot.folder);
    StepResult out;
    out.command = session::makePatchCommand("plan", std::move(patch));
    out.summary.text = plan.summary() + "; " + plan.uncoveredSummary() + "; wrote " + csv.filename().string() +
                       (load.gray205_as_unknown ? "; gray 205 planned as unknown (the YAML's thresholds made it free)" : "") +
                       (nogo_cells ? "; " + std::to_string(nogo_cells) + " no-go cells" : "");
    out.summary.figures = json_report;
    out.summary.figures["csv"] = *patch.plan;
    out.summary.figures["nogo_cells"] = nogo_cells;
    out.summary.figures["warnings"] = report.warnings;
    for (const auto& [phase, seconds] : plan.timings) out.summary.timings.push_back({phase, seconds});
    return out;
  }

 private:
  planning::CoveragePlanOptions options_;
};

}  // namespace

std::unique_ptr<Step> makePlanStep(const nlohmann::json& options) {
  return std::make_unique<PlanStep>(planOptionsFromJson(options));
}

}  // namespace mapstation::pipeline
