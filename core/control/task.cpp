#include "control/task.h"

namespace needlelab {

namespace {
constexpr StopReason kStopReasons[] = {StopReason::kRunning, StopReason::kGoalReached,
                                       StopReason::kStepLimit, StopReason::kSolverFailure,
                                       StopReason::kSafetyAbort, StopReason::kAtDepth,
                                       StopReason::kInfeasible, StopReason::kControllerError};
}  // namespace

const char* taskName(Task t) { return t == Task::kPathFollowing ? "path" : "point"; }

std::optional<Task> taskFromName(std::string_view name) {
  if (name == "path") return Task::kPathFollowing;
  if (name == "point") return Task::kPointStabilization;
  return std::nullopt;
}

const char* stopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kRunning: return "running";
    case StopReason::kGoalReached: return "goal";
    case StopReason::kStepLimit: return "step-limit";
    case StopReason::kSolverFailure: return "solver-failure";
    case StopReason::kSafetyAbort: return "safety-abort";
    case StopReason::kAtDepth: return "at-depth";
    case StopReason::kInfeasible: return "infeasible";
    case StopReason::kControllerError: return "controller-error";
  }
  return "?";
}

const char* stopReasonText(StopReason r) {
  switch (r) {
    case StopReason::kRunning: return "running";
    case StopReason::kGoalReached: return "goal reached";
    case StopReason::kStepLimit: return "step limit reached";
    case StopReason::kSolverFailure: return "solver failed";
    case StopReason::kSafetyAbort: return "safety abort";
    case StopReason::kAtDepth: return "at the target's depth, off the goal";
    case StopReason::kInfeasible: return "no feasible step";
    case StopReason::kControllerError: return "controller error";
  }
  return "?";
}

std::vector<const char*> stopReasonWords() {
  std::vector<const char*> out;
  for (StopReason r : kStopReasons) out.push_back(stopReasonText(r));
  return out;
}

std::optional<StopReason> stopReasonFromName(std::string_view name) {
  for (StopReason r : kStopReasons) {
    if (name == stopReasonName(r)) return r;
  }
  return std::nullopt;
}

}  // namespace needlelab
