#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "control/control_run.h"
#include "phantom/phantom.h"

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
