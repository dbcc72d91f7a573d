#pragma once

#include <span>
#include <variant>

#include "control/step_record.h"

namespace needlelab {

/// Where a field of StepRecord is in a run's step CSV (runStepsCsv).
enum class StepColumns {
  kNone,       ///< Not in the CSV.
  kAlways,     ///< In every run's CSV.
  kEstimates,  ///< Only in CSVs with estimates (what the sensor and the filter gave).
  kMeasured,   ///< As kEstimates, and blank in a step whose sensor did not see the tip.
  kLaw,        ///< Only for runs of the general law: the paper's runs keep their format.
  kBevel,      ///< Only for runs whose inputs include the bevel (issue 28).
  kFilter,     ///< Only for runs with the Kalman filter (issue 27).
  kTarget,     ///< Only for runs whose target is seen through a sensor (issue 27).
};

/// How a session file keeps a field of StepRecord.
enum class StepInFile {
  kRequired,  ///< Always written; a step without it is refused.
  kOptional,  ///< Always written; absent (an older file): the field's default.
  /// Written only when it differs from its default; absent: the default. A field added later
  /// takes this, so that sessions written before it stay byte for byte as they were.
  kWhenSet,
};

/// One field of StepRecord: its key in session files and Python's step dicts, a label, unit
/// and help for people, and how files keep it.
struct StepField {
  using Member = std::variant<int StepRecord::*, double StepRecord::*, bool StepRecord::*,
                              Eigen::Vector3d StepRecord::*, Eigen::Matrix3d StepRecord::*,
                              std::string StepRecord::*, StopReason StepRecord::*>;
  const char* key;
  const char* label;
  const char* unit;  ///< "" when dimensionless.
  const char* help;
  Member member;
  StepInFile in_file;
  StepColumns columns;
  /// The CSV's column names, comma-separated, one per component (3 for a vector, 9 for a
  /// matrix by rows); "" with kNone.
  const char* csv;
  /// The CSV's row 0 (the start configuration, before any step) has a value in its columns.
  bool at_start;
};

/// Every field of StepRecord, in the order of the step CSV's columns. Adding a field to
/// StepRecord means adding its row here: the session file, the step CSV and Python follow.
[[nodiscard]] std::span<const StepField> stepRecordFields();

/// The fields of StepRecord whose size varies from run to run, which have no row of their own
/// and are written by hand by the session file, the step CSV and Python: `motion` (each moving
/// layer's displacement: one column pair per layer, before the stop column) and `predicted`
/// (a predictive controller's planned tips: session files and Python only).
inline constexpr const char* kStructuredStepFields[] = {"motion", "predicted"};

}  // namespace needlelab
