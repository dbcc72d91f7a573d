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

  bool operator==(const Session&) const = default;
};

}  // namespace needlelab
