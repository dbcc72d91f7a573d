#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "control/control_run.h"
#include "phantom/phantom.h"
#include "session/session.h"

namespace needlelab {

/// What to run: every combination of targets × tasks × controllers (MODEL.md §8).
struct StudySpec {
  std::vector<int> target_ids;            ///< Empty: every target of the phantom.
  std::vector<Task> tasks = {Task::kPathFollowing, Task::kPointStabilization};
  std::vector<std::string> controllers = {"data", "data-raw", "mech+50", "mech-50"};
  int jobs = 0;                           ///< Worker threads; 0: the number of cores.
  /// Controller settings applied to every controller after its name's, in order, as
  /// (key, text) for setControllerField: {"inputs", "insert,template"}, {"min_stretch", "0.95"}.
  std::vector<std::pair<std::string, std::string>> settings;

  bool operator==(const StudySpec&) const = default;
};

/// The settings of controller `name` in this study: controllerByName(name) with the spec's
/// settings applied. Throws std::invalid_argument naming the bad name, key or value.
[[nodiscard]] ControllerSettings studyControllerSettings(const StudySpec& spec, const std::string& name);

/// The outcome of one run.
struct RunResult {
  TargetPlan plan;
  Task task = Task::kPathFollowing;
  std::string controller;
  ControllerSettings settings;  ///< Those the run used.
  StopReason stop = StopReason::kRunning;
  std::string message;
  int steps = 0;
  double final_err_mm = 0.0;
  double min_stretch = 1.0;  ///< Smallest stretch seen over the run.
  /// Steepest needle slope |dv/dx| of the run (every step's tip, the final shaft): beyond
  /// kSmallDeflectionMaxSlope the run left the small-deflection model (the summary says so).
  double max_abs_slope = 0.0;
  Effort effort;
  Inputs initial_inputs = Inputs::Zero();
  std::vector<StepRecord> history;
  [[nodiscard]] bool success() const { return stop == StopReason::kGoalReached; }
};

/// The spec's targets (all of the phantom's if none are named), ascending in depth, then id.
[[nodiscard]] std::vector<Target> studyTargets(const Phantom& phantom, const StudySpec& spec);

/// The outcome of a finished run, under the given controller label.
[[nodiscard]] RunResult runResultOf(const ControlRun& run, std::string controller);

/// A run as a session keeps it (RunTrace) and as a study reports it (RunResult) are one run:
/// these two convert, and every place that needs the other form calls them (the session
/// command, the window's kept and live runs, the exports). resultOf takes the plan the run
/// steered toward (a trace names only its target) and the controller label to report (a
/// study's controller name, or the trace's label for people); its numbers (steps, final error, least stretch, steepest tip slope, effort) come from the
/// steps as runResultOf's do, with the plant's model when given (the template's effort then
/// counts only where it held the needle). The final shaft's slope, which runResultOf also
/// takes, is not in a trace.
[[nodiscard]] RunResult resultOf(const RunTrace& trace, const TargetPlan& plan,
                                 std::string controller, const NeedleModel* model = nullptr);
/// The session's record of a result, under the label people see.
[[nodiscard]] RunTrace traceOf(const RunResult& result, std::string label);

/// Checks a spec against the phantom (target ids exist, controller names parse); throws
/// std::invalid_argument with a message naming the bad item.
void validateStudySpec(const Phantom& phantom, const StudySpec& spec);

/// Runs the study on `jobs` threads. Results are in a fixed order (targets ascending in
/// depth, then task, then controller) and identical whatever the number of jobs.
/// `progress(done, total)` is called from worker threads; `cancel` stops it early
/// (the unfinished runs are then missing from the result).
[[nodiscard]] std::vector<RunResult> runStudy(
    const Phantom& phantom, const StudySpec& spec,
    const std::function<void(int, int)>& progress = {}, const std::atomic<bool>* cancel = nullptr);

/// A controller of a study with exactly these settings, under this label (RunResult::controller).
struct StudyController {
  std::string label;
  ControllerSettings settings;
};

/// What runStudy does once the names are resolved: plans `targets` (in the order given) and
/// runs every target × task × controller with the controllers' settings as they are, so
/// that a run equals the window's run of the same target, task and settings. Throws
/// std::invalid_argument if a controller's settings are not valid.
[[nodiscard]] std::vector<RunResult> runControllers(
    const Phantom& phantom, const std::vector<Target>& targets, const std::vector<Task>& tasks,
    const std::vector<StudyController>& controllers, int jobs,
    const std::function<void(int, int)>& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace needlelab
