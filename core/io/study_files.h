#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "study/study.h"

namespace needlelab {

/// summary.csv text: one row per run.
[[nodiscard]] std::string studySummaryCsv(const std::vector<RunResult>& results);
/// summary.md text: a table laid out like the paper's results table.
[[nodiscard]] std::string studySummaryMarkdown(const std::vector<RunResult>& results);
/// Every step of one run as CSV: the true tip, desired tip, inputs, error, Δx, cond(J),
/// saturation flags, stretch and stop. `with_estimates` adds the measurement (and whether
/// there was one) and the controller's estimate beside the true tip.
[[nodiscard]] std::string runStepsCsv(const RunResult& run, bool with_estimates = false);
/// "<target>_<task>_<controller>", the run's file stem.
[[nodiscard]] std::string runFileStem(const RunResult& run);

/// Writes summary.csv, summary.md and runs/<stem>.csv into dir (created if needed),
/// each file atomically.
void writeStudy(const std::vector<RunResult>& results, const std::filesystem::path& dir);

}  // namespace needlelab
