#include "plan_step.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/planning/plan_output.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/plan_staleness.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::pipeline {
namespace {

// plan.csv, plan-2.csv, ... : the first name not taken on disk (with its .json beside it) nor by
// the session's current plan (which may be in memory only, not saved yet).
std::filesystem::path uniquePlanPath(const session::Session& session) {
  for (int i = 1;; ++i) {
    const std::string stem = i == 1 ? "plan" : "plan-" + std::to_string(i);
    const auto csv = session.folder / (stem + ".csv");
    if (session.plan != session::pathRelativeTo(csv, session.folder) && !std::filesystem::exists(csv) &&
        !std::filesystem::exists(session.folder / (stem + ".json"))) {
      return csv;
    }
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
    // The session's grid as it is now, unsaved edits included (read from the map's files when it
    // is not in memory; gray 205 is unknown either way, see session::readGridFiles).
    progress.report(0.0, "reading " + yaml.string());
    std::vector<std::string> warnings;
    const auto layers = session::gridOf(snapshot, &warnings);
    const geometry::OccupancyGrid& grid = layers->grid;
    const std::vector<std::uint8_t>& nogo = layers->nogo.nogo;
    const std::size_t nogo_cells = layers->nogo.count();
    const bool as_on_disk = !snapshot.grid_data || (snapshot.on_disk.grid_revision == snapshot.revisions.grid &&
                                                     snapshot.on_disk.grid_map == snapshot.grid_map);
    const bool gray205_as_unknown = as_on_disk && io::unknownGrayCountsAsFree(io::readGridMapYaml(yaml));
    throwIfCancelled(progress);
    progress.report(0.1, "planning");
    planning::CoveragePlan plan;
    try {
      plan = planning::planCoverage(grid, nogo, options_);
    } catch (const planning::PlanningError& e) {
      throw std::runtime_error(yaml.string() + ": " + e.what());
    }
    throwIfCancelled(progress);
    const std::filesystem::path csv = uniquePlanPath(snapshot);
    auto json_report = planning::planReport(plan, options_);
    json_report["map"] = snapshot.grid_map;
    // Plan staleness (#18): which grid this plan was made from (survives save and reopen).
    json_report[session::kPlanGridFingerprintKey] = session::gridFingerprint(*layers);
    progress.report(1.0, "plan done");

    // The plan is the Command's: saving the session writes the CSV and its JSON report.
    auto data = std::make_shared<session::PlanData>();
    data->csv = planning::planCsv(plan);
    data->report = json_report;
    session::SessionPatch patch;
    patch.plan = session::pathRelativeTo(csv, snapshot.folder);
    patch.plan_data = std::move(data);
    StepResult out;
    out.command = session::makePatchCommand("plan", std::move(patch));
    out.summary.text = plan.summary() + "; " + plan.uncoveredSummary() + "; wrote " + csv.filename().string() +
                       (gray205_as_unknown ? "; gray 205 planned as unknown (the YAML's thresholds made it free)" : "") +
                       (nogo_cells ? "; " + std::to_string(nogo_cells) + " no-go cells" : "");
    out.summary.figures = json_report;
    out.summary.figures["csv"] = *patch.plan;
    out.summary.figures["nogo_cells"] = nogo_cells;
    out.summary.figures["warnings"] = warnings;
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
