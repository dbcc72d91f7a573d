#include "study/study.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/registry.h"
#include "sim/insertion.h"
#include "study/parallel.h"

namespace needlelab {

std::vector<Target> studyTargets(const Phantom& phantom, const StudySpec& spec) {
  std::vector<Target> out;
  if (spec.target_ids.empty()) {
    out = phantom.targets;
  } else {
    for (int id : spec.target_ids) out.push_back(*phantom.findTarget(id));
  }
  // Ascending depth, then id, as in the paper's table.
  std::stable_sort(out.begin(), out.end(), [](const Target& a, const Target& b) {
    return a.depth_mm != b.depth_mm ? a.depth_mm < b.depth_mm : a.id < b.id;
  });
  return out;
}

namespace {

/// The numbers of a result that its steps give (runResultOf and resultOf).
void summarise(RunResult& r, const NeedleModel* model) {
  r.steps = static_cast<int>(r.history.size());
  r.final_err_mm = r.history.empty() ? 0.0 : r.history.back().err_mm;
  for (const StepRecord& s : r.history) {
    r.min_stretch = std::min(r.min_stretch, s.min_stretch);
    r.max_abs_slope = std::max(r.max_abs_slope, std::abs(s.y_after[2]));
  }
  r.effort = effort(r.initial_inputs, r.history, r.plan.goal[0], model);
}

}  // namespace

RunResult runResultOf(const ControlRun& run, std::string controller) {
  RunResult r;
  r.plan = run.plan();
  r.task = run.task();
  r.controller = std::move(controller);
  r.settings = run.settings();
  r.stop = run.stopReason();
  r.history = run.history();
  r.initial_inputs = run.initialInputs();
  r.message = run.message();
  // Validity once per run, from what the steps recorded and the final shape.
  r.max_abs_slope =
      steepestSlope(run.plantState(), run.plant().model().elementLengthMm()).abs_slope;
  summarise(r, &run.plant().model());
  return r;
}

RunResult resultOf(const RunTrace& trace, const TargetPlan& plan, std::string controller,
                   const NeedleModel* model) {
  RunResult r;
  r.plan = plan;
  r.task = trace.task;
  r.controller = std::move(controller);
  r.settings = trace.controller;
  r.stop = trace.stop;
  r.message = trace.message;
  r.initial_inputs = trace.initial_inputs;
  r.history = trace.steps;
  summarise(r, model);
  return r;
}

RunTrace traceOf(const RunResult& result, std::string label) {
  RunTrace t;
  t.label = std::move(label);
  t.target_id = result.plan.target.id;
  t.task = result.task;
  t.controller = result.settings;
  t.stop = result.stop;
  t.message = result.message;
  t.initial_inputs = result.initial_inputs;
  t.steps = result.history;
  return t;
}

ControllerSettings studyControllerSettings(const StudySpec& spec, const std::string& name) {
  ControllerSettings s = controllerByName(name);
  for (const auto& [key, text] : spec.settings) {
    std::string why;
    if (!setControllerField(s, key, text, why)) {
      throw std::invalid_argument("controller setting " + key + ": " + why);
    }
  }
  if (const std::optional<SettingsProblem> p = checkControllerSettings(s)) {
    throw std::invalid_argument("controller " + name + ": " + p->key + ": " + p->what);
  }
  return s;
}

void validateStudySpec(const Phantom& phantom, const StudySpec& spec) {
  for (int id : spec.target_ids) {
    if (!phantom.findTarget(id)) {
      std::string ids;
      for (const Target& t : phantom.targets) ids += (ids.empty() ? "" : ", ") + std::to_string(t.id);
      throw std::invalid_argument("target " + std::to_string(id) + " is not in phantom '" +
                                  phantom.name + "' (its targets: " + ids + ")");
    }
  }
  for (const std::string& c : spec.controllers) (void)studyControllerSettings(spec, c);
  if (spec.tasks.empty()) throw std::invalid_argument("no task selected");
  if (spec.controllers.empty()) throw std::invalid_argument("no controller selected");
  if (phantom.targets.empty() && spec.target_ids.empty()) {
    throw std::invalid_argument("phantom '" + phantom.name + "' has no targets");
  }
}

std::vector<RunResult> runStudy(const Phantom& phantom, const StudySpec& spec,
                                const std::function<void(int, int)>& progress,
                                const std::atomic<bool>* cancel) {
  validateStudySpec(phantom, spec);
  std::vector<StudyController> controllers;
  for (const std::string& c : spec.controllers) controllers.push_back({c, studyControllerSettings(spec, c)});
  return runControllers(phantom, studyTargets(phantom, spec), spec.tasks, controllers, spec.jobs, progress,
                        cancel);
}

std::vector<RunResult> runControllers(const Phantom& phantom, const std::vector<Target>& targets,
                                      const std::vector<Task>& tasks,
                                      const std::vector<StudyController>& controllers, int jobs,
                                      const std::function<void(int, int)>& progress,
                                      const std::atomic<bool>* cancel) {
  for (const StudyController& c : controllers) {
    if (const std::string err = validateControllerSettings(c.settings); !err.empty()) {
      throw std::invalid_argument(c.label + ": " + err);
    }
  }
  const NeedleModel plant(phantom.scene);
  const int n_targets = static_cast<int>(targets.size());
  const int n_tasks = static_cast<int>(tasks.size());
  const int n_ctrl = static_cast<int>(controllers.size());
  const int n_runs = n_targets * n_tasks * n_ctrl;
  const int total = n_targets + n_runs;
  std::atomic<int> done{0};
  auto tick = [&] {
    const int d = ++done;
    if (progress) progress(d, total);
  };

  // Phase 1: the nominal plan of every target.
  std::vector<TargetPlan> plans(n_targets);
  std::string error = parallelFor(
      n_targets, jobs,
      [&](int t) { plans[t] = planTarget(plant, targets[t], 1.0, phantom.planning.entry); }, cancel,
      tick);
  if (!error.empty()) throw std::runtime_error(error);

  // Phase 2: every target × task × controller.
  std::vector<RunResult> results(n_runs);
  std::vector<char> finished(n_runs, 0);
  error = parallelFor(n_runs, jobs, [&](int k) {
    const int t = k / (n_tasks * n_ctrl);
    const int task = (k / n_ctrl) % n_tasks;
    const int c = k % n_ctrl;
    ControlRun run(plant, plans[t], tasks[task], controllers[c].settings);
    run.runToEnd();
    results[k] = runResultOf(run, controllers[c].label);
    finished[k] = 1;
  }, cancel, tick);
  if (!error.empty()) throw std::runtime_error(error);

  std::vector<RunResult> out;
  for (int k = 0; k < n_runs; ++k) {
    if (finished[k]) out.push_back(std::move(results[k]));
  }
  return out;
}

}  // namespace needlelab
