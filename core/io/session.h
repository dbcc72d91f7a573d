#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/controller.h"
#include "io/phantom.h"

namespace needlelab {

/// A run kept in a session: which target, task and controller, and every step's record
/// (the fields a user plots: tip, desired tip, inputs, error, cond(J), stretch).
struct RunTrace {
  std::string label;
  int target_id = 0;
  Task task = Task::kPointStabilization;
  std::string controller;
  StopReason stop = StopReason::kRunning;
  Inputs initial_inputs = Inputs::Zero();
  std::vector<StepRecord> steps;
};

/// Everything the application saves: the phantom (with its targets), the chosen target,
/// the controller settings and the runs made so far.
struct Session {
  Phantom phantom;
  int selected_target = -1;  ///< Target id, or -1 for none.
  Task task = Task::kPointStabilization;
  ControllerSettings controller;
  std::vector<RunTrace> runs;
};

/// A damaged session file; what() names the file and the field.
class SessionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[nodiscard]] std::string sessionToJson(const Session& session);
/// Throws SessionError (the phantom part's errors are reported as "phantom.<field>").
[[nodiscard]] Session parseSession(const std::string& text, const std::string& source);
[[nodiscard]] Session loadSession(const std::filesystem::path& file);
/// Atomic: a failed save leaves the previous file as it was.
void saveSession(const Session& session, const std::filesystem::path& file);

}  // namespace needlelab
