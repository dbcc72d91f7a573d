#pragma once

#include <filesystem>
#include <string>

#include "session/session.h"

namespace needlelab {

/// A run read back from its step CSV (io/study_files.h, runStepsCsv: a study's runs/*.csv, the
/// window's File → Export run) and, when it is beside the CSV, its metadata sidecar
/// (<stem>.meta.json). What the CSV has of each step: the true tip, the desired tip, the inputs,
/// the error, the applied move, cond(J), the limit flags, λ, the stop, and where the file has
/// them the measurement, the estimate, the bevel, the filter's NIS, the aimed-at target and the
/// tissue's motion. What it does not have (the Jacobian, the raw move, the filter's gain) is
/// left at its default.
struct RunFile {
  RunTrace run;         ///< label "target 9 · point · data-driven, regulated" (sidecar), else the stem
  bool has_metadata = false;
};

/// Reads `csv` (and its sidecar when there is one). Throws std::runtime_error naming the file,
/// the line and the column of what it cannot read: a missing column the charts need, a cell
/// that is not a number, a row of the wrong length, a stop reason it does not know.
[[nodiscard]] RunFile readRunFile(const std::filesystem::path& csv);

}  // namespace needlelab
