#include "study/study.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "control/registry.h"

namespace needlelab {

namespace {

std::vector<Target> selectedTargets(const Phantom& phantom, const StudySpec& spec) {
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

}  // namespace

void validateStudySpec(const Phantom& phantom, const StudySpec& spec) {
  for (int id : spec.target_ids) {
    if (!phantom.findTarget(id)) {
      std::string ids;
      for (const Target& t : phantom.targets) ids += (ids.empty() ? "" : ", ") + std::to_string(t.id);
      throw std::invalid_argument("target " + std::to_string(id) + " is not in phantom '" +
                                  phantom.name + "' (its targets: " + ids + ")");
    }
  }
  for (const std::string& c : spec.controllers) (void)controllerByName(c);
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
  const NeedleModel plant(phantom.scene);
  const std::vector<Target> targets = selectedTargets(phantom, spec);
  const int n_targets = static_cast<int>(targets.size());
  const int n_tasks = static_cast<int>(spec.tasks.size());
  const int n_ctrl = static_cast<int>(spec.controllers.size());
  const int n_runs = n_targets * n_tasks * n_ctrl;
  const int total = n_targets + n_runs;
  const int jobs = spec.jobs > 0 ? spec.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::string first_error;

  // Runs fn(i) for i in [0, n) on the worker threads, each index once; every result goes
  // to its own slot, so the outcome does not depend on the number of jobs.
  auto parallelFor = [&](int n, const std::function<void(int)>& fn) {
    std::atomic<int> next{0};
    auto work = [&] {
      for (int i = next++; i < n; i = next++) {
        if (cancel && cancel->load()) return;
        try {
          fn(i);
        } catch (const std::exception& e) {
          std::lock_guard lock(error_mutex);
          if (first_error.empty()) first_error = e.what();
          return;
        }
        const int d = ++done;
        if (progress) progress(d, total);
      }
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < std::min(jobs, n); ++j) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  };

  // Phase 1: the nominal plan of every target.
  std::vector<TargetPlan> plans(n_targets);
  parallelFor(n_targets, [&](int t) { plans[t] = planTarget(plant, targets[t]); });
  if (!first_error.empty()) throw std::runtime_error(first_error);

  // Phase 2: every target × task × controller.
  std::vector<RunResult> results(n_runs);
  std::vector<char> finished(n_runs, 0);
  parallelFor(n_runs, [&](int k) {
    const int t = k / (n_tasks * n_ctrl);
    const int task = (k / n_ctrl) % n_tasks;
    const int c = k % n_ctrl;
    ControlRun run(plant, plans[t], spec.tasks[task], controllerByName(spec.controllers[c]));
    run.runToEnd();
    RunResult& r = results[k];
    r.plan = run.plan();
    r.task = run.task();
    r.controller = spec.controllers[c];
    r.stop = run.stopReason();
    r.history = run.history();
    r.initial_inputs = run.initialInputs();
    r.steps = static_cast<int>(r.history.size());
    r.message = r.history.empty() ? "" : r.history.back().message;
    r.final_err_mm = r.history.empty() ? 0.0 : r.history.back().err_mm;
    for (const StepRecord& s : r.history) r.min_stretch = std::min(r.min_stretch, s.min_stretch);
    r.effort = run.effort();
    finished[k] = 1;
  });
  if (!first_error.empty()) throw std::runtime_error(first_error);

  std::vector<RunResult> out;
  for (int k = 0; k < n_runs; ++k) {
    if (finished[k]) out.push_back(std::move(results[k]));
  }
  return out;
}

}  // namespace needlelab
