#pragma once

// The plan report (`needlelab report`, File → Export plan report…): per target, where it is,
// the template hole and entry, what a straight insertion does, what the chosen controller
// costs on both tasks, and the warnings near organs at risk. Simulated figures only.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "control/plan.h"
#include "study/study.h"

namespace needlelab {

struct PlanReportRow {
  Target target;
  /// Entry offset, template hole, straight-insertion error from the entry, warnings.
  TargetCheck check;
  double deflection_mm = 0.0;   ///< δ(x_goal) of a straight insertion (the plan compensates it).
  /// The planned straight insertion without steering (controller "none", path task): how
  /// far its tip ends from the target in the model.
  double unsteered_error_mm = 0.0;
  RunResult path, point;        ///< The chosen controller on each task.
};

struct PlanReport {
  ControllerSettings controller;  ///< Exactly those the runs used (a session's, every setting).
  std::string controller_name;    ///< controllerName(controller): "mech", "data", ...
  double margin_mm = kDefaultOrganMarginMm;
  EntryMode entry = EntryMode::kFree;  ///< The phantom's planning.entry, which the plans used.
  std::vector<PlanReportRow> rows;  ///< Targets ascending in depth, then id (as the study).
};

/// Plans and simulates every target of the phantom (the study's runner: `none` and the
/// controller on both tasks), the controller with exactly these settings (a session's: its
/// constraints, sensor, filter and seed), so that a row equals the window's run of that
/// target and task. Throws std::invalid_argument for invalid settings or a phantom without
/// targets, std::runtime_error if a plan fails or `cancel` was set.
/// `progress(done, total)` as runStudy's (from worker threads).
[[nodiscard]] PlanReport makePlanReport(const Phantom& phantom, const ControllerSettings& controller,
                                        double margin_mm = kDefaultOrganMarginMm, int jobs = 0,
                                        const std::function<void(int, int)>& progress = {},
                                        const std::atomic<bool>* cancel = nullptr);

}  // namespace needlelab
