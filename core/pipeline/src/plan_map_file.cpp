#include "mapstation/pipeline/plan_map_file.hpp"

#include <stdexcept>

#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/mapping/nogo_mask.hpp"

namespace mapstation::pipeline {

PlannedMap planOnMapFile(const std::filesystem::path& yaml, const planning::CoveragePlanOptions& options,
                         bool keep_thresholds) {
  PlannedMap out;
  io::GridLoadOptions load;
  // Gray 205 read as free would send the robot into unmapped space: plan it as unknown.
  load.gray205_as_unknown = !keep_thresholds && io::unknownGrayCountsAsFree(io::readGridMapYaml(yaml));
  out.gray205_as_unknown = load.gray205_as_unknown;
  io::ReadReport report;
  out.grid = io::readGridMap(yaml, &report, load);
  out.warnings = report.warnings;
  if (const auto mask = mapping::readNoGoMaskFor(yaml, out.grid.width, out.grid.height)) {
    out.nogo = mask->nogo;
    out.nogo_cells = mask->count();
    out.nogo_file = mapping::noGoMaskPathFor(yaml);
  }
  try {
    out.plan = planning::planCoverage(out.grid, out.nogo, options);
  } catch (const planning::PlanningError& e) {
    throw std::runtime_error(yaml.string() + ": " + e.what());
  }
  return out;
}

}  // namespace mapstation::pipeline
