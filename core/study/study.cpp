#include "study/study.h"

#include <algorithm>
#include <iomanip>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/atomic_file.h"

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

std::string num(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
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

std::string runFileStem(const RunResult& r) {
  return std::to_string(r.plan.target.id) + "_" + taskName(r.task) + "_" + r.controller;
}

std::string studySummaryCsv(const std::vector<RunResult>& results) {
  std::ostringstream s;
  s << "target,depth_mm,deflection_mm,slope,task,controller,success,steps,final_err_mm,p_base,"
       "p_template,min_stretch,stop_reason,y_entry_mm,message\n";
  s << std::setprecision(8);
  for (const RunResult& r : results) {
    std::string msg = r.message;
    std::replace(msg.begin(), msg.end(), '"', '\'');
    s << r.plan.target.id << ',' << r.plan.target.depth_mm << ',' << r.plan.target.y_mm << ','
      << r.plan.target.slope << ',' << taskName(r.task) << ',' << r.controller << ','
      << (r.success() ? 1 : 0) << ',' << r.steps << ',' << r.final_err_mm << ','
      << r.effort.p_base << ',' << r.effort.p_template << ',' << r.min_stretch << ','
      << stopReasonName(r.stop) << ',' << r.plan.y_entry_mm << ",\"" << msg << "\"\n";
  }
  return s.str();
}

std::string studySummaryMarkdown(const std::vector<RunResult>& results) {
  // Columns: tasks in order of appearance, controllers in order of appearance.
  std::vector<Task> tasks;
  std::vector<std::string> controllers;
  std::vector<int> target_order;
  std::map<int, const Target*> targets;
  std::map<std::tuple<int, int, std::string>, const RunResult*> cell;
  for (const RunResult& r : results) {
    if (std::find(tasks.begin(), tasks.end(), r.task) == tasks.end()) tasks.push_back(r.task);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
      controllers.push_back(r.controller);
    if (!targets.count(r.plan.target.id)) {
      targets[r.plan.target.id] = &r.plan.target;
      target_order.push_back(r.plan.target.id);
    }
    cell[{r.plan.target.id, static_cast<int>(r.task), r.controller}] = &r;
  }
  std::ostringstream s;
  s << "P = max |Δy| / x_target × 100 for the needle base (B) and template (T), per task and "
       "controller. Targets in ascending depth. ✗ marks a run that did not reach the goal "
       "(its P is still shown, with the stop reason below).\n\n";
  s << "| Target | Depth [mm] | Deflection [mm] | Slope [%] |";
  for (Task t : tasks) {
    for (const std::string& c : controllers) s << ' ' << taskName(t) << ' ' << c << " B / T |";
  }
  s << "\n|---|---|---|---|";
  for (std::size_t i = 0; i < tasks.size() * controllers.size(); ++i) s << "---|";
  s << '\n';
  std::vector<std::string> failures;
  for (int id : target_order) {
    const Target& t = *targets[id];
    s << "| " << id << " | " << num(t.depth_mm, 2) << " | " << num(t.y_mm, 2) << " | "
      << num(100.0 * t.slope, 2) << " |";
    for (Task task : tasks) {
      for (const std::string& c : controllers) {
        const auto it = cell.find({id, static_cast<int>(task), c});
        if (it == cell.end()) {
          s << " – |";
          continue;
        }
        const RunResult& r = *it->second;
        s << ' ' << num(r.effort.p_base, 2) << " / " << num(r.effort.p_template, 2)
          << (r.success() ? "" : " ✗") << " |";
        if (!r.success()) {
          failures.push_back("target " + std::to_string(id) + ", " + taskName(task) + ", " + c +
                             ": " + stopReasonName(r.stop) + " after " +
                             std::to_string(r.steps) + " steps, error " + num(r.final_err_mm, 2) +
                             " mm" + (r.message.empty() ? "" : " (" + r.message + ")"));
        }
      }
    }
    s << '\n';
  }
  // Success counts per task and controller.
  s << "\nReached targets:\n\n";
  for (Task task : tasks) {
    for (const std::string& c : controllers) {
      int ok = 0, n = 0;
      for (const RunResult& r : results) {
        if (r.task == task && r.controller == c) {
          ++n;
          ok += r.success();
        }
      }
      s << "- " << taskName(task) << ", " << c << ": " << ok << "/" << n << '\n';
    }
  }
  // The plans: simulated forward deflection against the phantom file's (the paper's) values.
  s << "\nNominal forward insertion (default parameters) against the targets' tabulated "
       "deflection and slope:\n\n"
       "| Target | Depth [mm] | Tabulated deflection [mm] | Simulated deflection [mm] | "
       "Tabulated slope [%] | Simulated slope [%] | Entry offset y_entry [mm] |\n"
       "|---|---|---|---|---|---|---|\n";
  for (int id : target_order) {
    const Target& t = *targets[id];
    const RunResult* any = nullptr;
    for (const RunResult& r : results) {
      if (r.plan.target.id == id) {
        any = &r;
        break;
      }
    }
    s << "| " << id << " | " << num(t.depth_mm, 2) << " | " << num(t.y_mm, 2) << " | "
      << num(any->plan.deflection_mm, 2) << " | " << num(100.0 * t.slope, 2) << " | "
      << num(100.0 * any->plan.goal[2], 2) << " | " << num(any->plan.y_entry_mm, 2) << " |\n";
  }
  if (!failures.empty()) {
    s << "\nFailures:\n\n";
    for (const std::string& f : failures) s << "- " << f << '\n';
  }
  return s.str();
}

std::string runStepsCsv(const RunResult& r) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "step,x_tip_mm,y_tip_mm,k_tip,x_d_mm,y_d_mm,k_d,x_base_mm,y_base_mm,y_template_mm,"
       "err_mm,dx_base_mm,dy_base_mm,dy_template_mm,jacobian_condition,damped,regulated,"
       "insertion_clipped,lateral_limited,min_stretch,stop\n";
  // Row 0 is the start configuration; row n + 1 is the state after step n.
  const TipState y0 = r.history.empty() ? TipState::Zero() : r.history.front().y;
  s << 0 << ',' << y0[0] << ',' << y0[1] << ',' << y0[2] << ",,,," << r.initial_inputs[0] << ','
    << r.initial_inputs[1] << ',' << r.initial_inputs[2] << ','
    << std::hypot(y0[0] - r.plan.goal[0], y0[1] - r.plan.goal[1]) << ",,,,,,,,,1,running\n";
  for (const StepRecord& st : r.history) {
    s << st.step + 1 << ',' << st.y_after[0] << ',' << st.y_after[1] << ',' << st.y_after[2] << ','
      << st.y_desired[0] << ',' << st.y_desired[1] << ',' << st.y_desired[2] << ','
      << st.inputs[0] << ',' << st.inputs[1] << ',' << st.inputs[2] << ',' << st.err_mm << ','
      << st.dx_applied[0] << ',' << st.dx_applied[1] << ',' << st.dx_applied[2] << ','
      << st.condition << ',' << st.damped << ',' << st.regulated << ',' << st.insertion_clipped
      << ',' << st.lateral_limited << ',' << st.min_stretch << ',' << stopReasonName(st.stop)
      << '\n';
  }
  return s.str();
}

void writeStudy(const std::vector<RunResult>& results, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "runs");
  writeFileAtomically(dir / "summary.csv", studySummaryCsv(results));
  writeFileAtomically(dir / "summary.md", studySummaryMarkdown(results));
  for (const RunResult& r : results) {
    writeFileAtomically(dir / "runs" / (runFileStem(r) + ".csv"), runStepsCsv(r));
  }
}

}  // namespace needlelab
