#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/settings.h"
#include "control/step_record.h"
#include "control/task.h"
#include "phantom/phantom.h"

namespace needlelab {

/// A run kept in a session: which target, task and controller (all its settings, as they
/// were when the run was made), how it ended and every step's record.
struct RunTrace {
  std::string label;
  int target_id = 0;
  Task task = Task::kPointStabilization;
  ControllerSettings controller;
  StopReason stop = StopReason::kRunning;
  std::string message;  ///< Why it stopped, for failures.
  Inputs initial_inputs = Inputs::Zero();
  std::vector<StepRecord> steps;
  /// The needle, template and tissue the run was made with when they are not the session's
  /// phantom's (nullopt: the phantom's). Set when the phantom is edited after the run was
  /// kept, cleared when an edit (or its undo) makes them equal again; in the session file
  /// only when set.
  std::optional<Scene> scene;

  bool operator==(const RunTrace&) const = default;
};

/// A row of a study's results as the window's Study tab shows it: one run's target, task,
/// controller, effort P and how it ended (the runs' steps are not kept).
struct StudyResultRow {
  int target_id = 0;
  double depth_mm = 0.0, y_mm = 0.0;
  Task task = Task::kPointStabilization;
  std::string controller;  ///< The study name ("mech+50").
  double p_base = 0.0;     ///< % of the target depth.
  std::optional<double> p_template;  ///< nullopt: the template never held the needle.
  StopReason stop = StopReason::kRunning;

  bool operator==(const StudyResultRow&) const = default;
};

/// A row of a Monte-Carlo campaign's summary as the window's Robustness tab shows it (the
/// samples are not kept). Rates are fractions; NaN where no sample gave a value.
struct CampaignResultRow {
  int target_id = 0;
  Task task = Task::kPointStabilization;
  std::string controller;
  int n = 0;
  double success_rate = 0.0, hit_rate = 0.0;
  double pass_distance_p50_mm = 0.0, pass_distance_p95_mm = 0.0;
  double p_base_p95 = 0.0, p_template_p95 = 0.0, min_stretch_p05 = 1.0;

  bool operator==(const CampaignResultRow&) const = default;
};

/// Everything the application saves: the phantom (with its targets), the chosen target,
/// the task and controller settings, and the runs made so far (io/session_file.h).
struct Session {
  Phantom phantom;
  int selected_target = -1;  ///< Target id, or -1 for none.
  Task task = Task::kPointStabilization;
  ControllerSettings controller;
  std::vector<RunTrace> runs;
  /// What the session is about, shown beside the slice (the bundled examples explain
  /// their lesson here); plain text, paragraphs separated by blank lines.
  std::string notes;
  /// The last study's and campaign's tables, as the window showed them (in the file only
  /// when there are rows).
  std::vector<StudyResultRow> study;
  std::vector<CampaignResultRow> campaign;

  bool operator==(const Session&) const = default;
};

}  // namespace needlelab
