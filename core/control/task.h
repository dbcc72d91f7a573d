#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace needlelab {

/// What the controller is asked to do (MODEL.md §8).
enum class Task { kPathFollowing, kPointStabilization };

/// Why a run stopped (kRunning while it has not). kAtDepth: an open-loop insertion reached
/// the target's depth without the tip within the goal tolerance. kInfeasible: the law's
/// constraints (budgets, minimum stretch) admit no step toward the target. kControllerError:
/// a law decided outside NeedleLab (ExternalLaw: a controller written in Python) failed.
enum class StopReason {
  kRunning,
  kGoalReached,
  kStepLimit,
  kSolverFailure,
  kSafetyAbort,
  kAtDepth,
  kInfeasible,
  kControllerError
};

[[nodiscard]] const char* taskName(Task t);              ///< "path" or "point"
[[nodiscard]] std::optional<Task> taskFromName(std::string_view name);
[[nodiscard]] const char* stopReasonName(StopReason r);  ///< "goal", "step-limit", ...
/// The reason for people, in English ("goal reached", "step limit reached"): the window
/// shows it through Words::say; stopReasonWords() lists every one for translators.
[[nodiscard]] const char* stopReasonText(StopReason r);
[[nodiscard]] std::vector<const char*> stopReasonWords();
/// The reason named by stopReasonName, or nullopt for any other text.
[[nodiscard]] std::optional<StopReason> stopReasonFromName(std::string_view name);

}  // namespace needlelab
