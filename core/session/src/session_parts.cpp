// Reading and writing the grid and plan parts of a session (see session_parts.hpp).
#include "mapstation/session/session_parts.hpp"

#include <system_error>

#include "json_fields.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/nogo_mask_io.hpp"

namespace mapstation::session {
namespace {

bool fileExists(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec);
}

std::filesystem::path reportPathFor(const std::filesystem::path& csv) {
  return std::filesystem::path(csv).replace_extension(".json");
}

std::filesystem::path under(const std::filesystem::path& folder, const std::string& relative) {
  const std::filesystem::path p(relative);
  return p.is_absolute() ? p : folder / p;
}

}  // namespace

std::shared_ptr<const mapping::GridLayers> readGridFiles(const std::filesystem::path& yaml,
                                                         std::vector<std::string>* warnings) {
  io::GridLoadOptions load;
  load.gray205_as_unknown = io::unknownGrayCountsAsFree(io::readGridMapYaml(yaml));
  io::ReadReport report;
  auto layers = std::make_shared<mapping::GridLayers>();
  layers->grid = io::readGridMap(yaml, &report, load);
  if (auto mask = io::readNoGoMaskFor(yaml, layers->grid.width, layers->grid.height)) layers->nogo = std::move(*mask);
  if (warnings) *warnings = report.warnings;
  return layers;
}

std::shared_ptr<const PlanData> readPlanFiles(const std::filesystem::path& csv) {
  auto plan = std::make_shared<PlanData>();
  if (!fileExists(csv)) io::fail(csv, "the plan file does not exist");
  plan->csv = io::readWholeFile(csv);
  plan->report = nullptr;
  const auto report = reportPathFor(csv);
  if (fileExists(report)) plan->report = detail::parseJsonFile(report, kMaxJsonDepth);
  return plan;
}

std::shared_ptr<const mapping::GridLayers> gridOf(const Session& session, std::vector<std::string>* warnings) {
  if (warnings) warnings->clear();
  if (session.grid_data || session.grid_map.empty()) return session.grid_data;
  return readGridFiles(session.resolve(session.grid_map), warnings);
}

std::shared_ptr<const PlanData> planOf(const Session& session) {
  if (session.plan_data || session.plan.empty()) return session.plan_data;
  return readPlanFiles(session.resolve(session.plan));
}

const mapping::GridLayers* loadGrid(Session& session) {
  if (!session.grid_data && !session.grid_map.empty()) {
    session.grid_data = readGridFiles(session.resolve(session.grid_map));
    session.on_disk.grid_revision = session.revisions.grid;
    session.on_disk.grid_map = session.grid_map;
  }
  return session.grid_data.get();
}

const PlanData* loadPlan(Session& session) {
  if (!session.plan_data && !session.plan.empty()) {
    session.plan_data = readPlanFiles(session.resolve(session.plan));
    session.on_disk.plan_revision = session.revisions.plan;
    session.on_disk.plan = session.plan;
  }
  return session.plan_data.get();
}

std::vector<io::GridMapFile> gridFiles(const mapping::GridLayers& layers, const std::filesystem::path& yaml,
                                       bool rewrite_mask) {
  std::vector<io::GridMapFile> files = io::gridMapFiles(yaml, layers.grid);
  if (layers.nogo.count() > 0 || rewrite_mask) {
    const auto mask_file = io::noGoMaskPathFor(yaml);
    const io::NoGoMask& mask = layers.nogo.nogo.empty() ? io::NoGoMask(layers.grid.width, layers.grid.height) : layers.nogo;
    files.push_back({mask_file, io::encodeNoGoMask(mask, mask_file)});
  }
  return files;
}

void writeGridFiles(const mapping::GridLayers& layers, const std::filesystem::path& yaml) {
  for (const auto& f : gridFiles(layers, yaml, fileExists(io::noGoMaskPathFor(yaml)))) io::writeFileAtomically(f.path, f.bytes);
}

std::vector<io::GridMapFile> planFiles(const PlanData& plan, const std::filesystem::path& csv) {
  std::vector<io::GridMapFile> files{{csv, plan.csv}};
  if (!plan.report.is_null()) files.push_back({reportPathFor(csv), plan.report.dump(2) + "\n"});
  return files;
}

std::vector<io::GridMapFile> unsavedPartFiles(const Session& session, const std::filesystem::path& folder) {
  const bool moving = session.folder.empty() || std::filesystem::absolute(session.folder).lexically_normal() !=
                                                    std::filesystem::absolute(folder).lexically_normal();
  std::vector<io::GridMapFile> files;
  const PartsOnDisk& d = session.on_disk;
  if (session.grid_data && !session.grid_map.empty() &&
      (moving || d.grid_revision != session.revisions.grid || d.grid_map != session.grid_map)) {
    const auto yaml = under(folder, session.grid_map);
    auto more = gridFiles(*session.grid_data, yaml, fileExists(io::noGoMaskPathFor(yaml)));
    files.insert(files.end(), more.begin(), more.end());
  }
  if (session.plan_data && !session.plan.empty() &&
      (moving || d.plan_revision != session.revisions.plan || d.plan != session.plan)) {
    auto more = planFiles(*session.plan_data, under(folder, session.plan));
    files.insert(files.end(), more.begin(), more.end());
  }
  return files;
}

}  // namespace mapstation::session
