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
/// The run's metadata, the sidecar of every run CSV (<stem>.meta.json): NeedleLab's
/// version, the target (id, name, depth, y), the task, the controller (study name, name for
/// people, every setting), how the run ended and the columns' meaning.
[[nodiscard]] std::string runMetadataJson(const RunResult& run);
/// Writes a run's CSV and its metadata sidecar (csv with ".meta.json" for ".csv"),
/// each atomically.
void writeRunFiles(const RunResult& run, const std::filesystem::path& csv, bool with_estimates = false);
/// The sidecar's path for a run CSV.
[[nodiscard]] std::filesystem::path runMetadataPath(const std::filesystem::path& csv);

/// "<target>_<task>_<controller>", the run's file stem.
[[nodiscard]] std::string runFileStem(const RunResult& run);

/// Writes summary.csv, summary.md and runs/<stem>.csv with runs/<stem>.meta.json into dir
/// (created if needed), each file atomically.
void writeStudy(const std::vector<RunResult>& results, const std::filesystem::path& dir);

}  // namespace needlelab
