#include "mapstation/pipeline/pipeline_report.hpp"

#include <algorithm>
#include <sstream>

#include "mapstation/pipeline/format_duration.hpp"

namespace mapstation::pipeline {

nlohmann::json reportJson(const PipelineResult& result) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& step : result.steps) {
    nlohmann::json timings = nlohmann::json::array();
    for (const auto& t : step.summary.timings) timings.push_back({{"phase", t.phase}, {"seconds", t.seconds}});
    steps.push_back({{"name", step.name},
                     {"status", stepStatusName(step.status)},
                     {"seconds", step.seconds},
                     {"message", step.message},
                     {"summary", step.summary.text},
                     {"figures", step.summary.figures},
                     {"timings", timings},
                     {"options", step.options}});
  }
  return {{"ok", result.ok()}, {"total_seconds", result.totalSeconds()}, {"steps", steps}};
}

std::string summaryTable(const PipelineResult& result) {
  struct Row {
    std::string step, status, time, text;
  };
  std::vector<Row> rows = {{"step", "status", "time", "summary"}};
  for (const auto& s : result.steps) {
    const bool ran = s.status == StepStatus::Succeeded || s.status == StepStatus::Failed ||
                     s.status == StepStatus::Cancelled;
    rows.push_back({s.name, stepStatusName(s.status), ran ? formatDuration(s.seconds) : "-",
                    s.status == StepStatus::Succeeded ? s.summary.text : s.message});
  }
  std::size_t w_step = 0, w_status = 0, w_time = 0;
  for (const auto& r : rows) {
    w_step = std::max(w_step, r.step.size());
    w_status = std::max(w_status, r.status.size());
    w_time = std::max(w_time, r.time.size());
  }
  std::ostringstream out;
  const auto pad = [](const std::string& s, std::size_t w) { return s + std::string(w - s.size(), ' '); };
  for (const auto& r : rows) {
    std::string line = pad(r.step, w_step) + "  " + pad(r.status, w_status) + "  " +
                       std::string(w_time - r.time.size(), ' ') + r.time + "  " + r.text;
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << '\n';
  }
  out << "total " << formatDuration(result.totalSeconds()) << ": " << result.count(StepStatus::Succeeded)
      << " ok";
  for (const StepStatus s : {StepStatus::Failed, StepStatus::Cancelled, StepStatus::Skipped}) {
    if (const std::size_t n = result.count(s)) out << ", " << n << " " << stepStatusName(s);
  }
  out << '\n';
  return out.str();
}

}  // namespace mapstation::pipeline
