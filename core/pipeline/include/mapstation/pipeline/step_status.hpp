#pragma once
// How a step of a pipeline run ended; shared by the Pipeline, its Progress hooks and its reports.
namespace mapstation::pipeline {

enum class StepStatus {
  Succeeded,  // ran, and its Command was applied (and saved)
  Failed,     // could not be built, threw, or its result could not be applied or saved
  Cancelled,  // stopped through Progress::cancelled()
  Skipped,    // not run because an earlier step failed or was cancelled
};

// "ok", "failed", "cancelled", "skipped": the words of the summary table and the JSON report.
inline const char* stepStatusName(StepStatus status) {
  switch (status) {
    case StepStatus::Succeeded: return "ok";
    case StepStatus::Failed: return "failed";
    case StepStatus::Cancelled: return "cancelled";
    case StepStatus::Skipped: return "skipped";
  }
  return "unknown";
}

}  // namespace mapstation::pipeline
