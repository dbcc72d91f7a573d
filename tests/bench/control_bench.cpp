// Speed targets of issue 3: one mechanics-based control step, and the whole study.
#include <benchmark/benchmark.h>

#include "control/control_run.h"
#include "control/registry.h"
#include "io/phantom_file.h"
#include "study/monte_carlo.h"
#include "study/study.h"

namespace needlelab {
namespace {

const Phantom& prostatePhantom() {
  static const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  return p;
}

// One control step of a mechanics-based (+50 %) controller on target 9, model Jacobian plus
// plant move, measured over the whole run and restarted when it ends. `constrained`: the
// law's QP with a minimum stretch of 0.95 and budgets of 10 mm (template) and 25 mm (base),
// the model's stretch sensitivity computed at every step.
void mechanicsStep(benchmark::State& st, const char* controller, Task task = Task::kPathFollowing,
                   bool constrained = false, const char* inputs = nullptr) {
  const NeedleModel plant(prostatePhantom().scene);
  const TargetPlan plan = planTarget(plant, *prostatePhantom().findTarget(9));
  ControllerSettings s = controllerByName(controller);
  if (inputs) s.inputs = inputs;
  if (constrained) {
    s.min_stretch = 0.95;
    s.template_budget_mm = 10.0;
    s.base_budget_mm = 25.0;
  }
  ControlRun run(plant, plan, task, s);
  long qp_steps = 0, steps = 0;
  for (auto _ : st) {
    if (run.finished()) {
      st.PauseTiming();
      run.reset();
      st.ResumeTiming();
    }
    const StepRecord& r = run.step();
    benchmark::DoNotOptimize(r.err_mm);
    qp_steps += r.stretch_active || r.template_budget_active || r.base_budget_active;
    ++steps;
  }
  st.counters["binding"] = steps > 0 ? static_cast<double>(qp_steps) / steps : 0.0;
}
void BM_MechanicsStepCentralDifference(benchmark::State& st) { mechanicsStep(st, "mech+50"); }
void BM_MechanicsStepExactJacobian(benchmark::State& st) { mechanicsStep(st, "mech+50-exact"); }
BENCHMARK(BM_MechanicsStepCentralDifference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MechanicsStepExactJacobian)->Unit(benchmark::kMicrosecond);
// The constrained step against the unconstrained one (goal ≤ 1.5×), on point stabilisation,
// where the stretch limit binds in most steps.
void BM_MechanicsStepExactJacobianPoint(benchmark::State& st) {
  mechanicsStep(st, "mech+50-exact", Task::kPointStabilization);
}
void BM_MechanicsStepExactJacobianPointConstrained(benchmark::State& st) {
  mechanicsStep(st, "mech+50-exact", Task::kPointStabilization, true);
}
BENCHMARK(BM_MechanicsStepExactJacobianPoint)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MechanicsStepExactJacobianPointConstrained)->Unit(benchmark::kMicrosecond);

// One step of the predictive controller (issue 29; goal ≤ 5 ms): the model's rollout over the
// default horizon (10 mm, 10 steps) with its linearisation at every step, the QP of the plan,
// and the plant's move; target 9 (69 mm), both tasks.
void BM_MpcStep(benchmark::State& st) { mechanicsStep(st, "mpc+50"); }
void BM_MpcStepPoint(benchmark::State& st) { mechanicsStep(st, "mpc+50", Task::kPointStabilization); }
BENCHMARK(BM_MpcStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcStepPoint)->Unit(benchmark::kMicrosecond);
// With the bevel among its inputs (hybrid): one more decision per move and the bevel's column,
// two more model solves of the next step.
void BM_MpcStepHybrid(benchmark::State& st) {
  mechanicsStep(st, "mpc+50", Task::kPathFollowing, false, "insert,base,template,bevel");
}
BENCHMARK(BM_MpcStepHybrid)->Unit(benchmark::kMicrosecond);

// The Jacobian alone, at target 9's depth.
void BM_ModelJacobianAt69mm(benchmark::State& st, const char* controller) {
  const NeedleModel plant(prostatePhantom().scene);
  const TargetPlan plan = planTarget(plant, *prostatePhantom().findTarget(9));
  ControlRun run(plant, plan, Task::kPointStabilization, controllerByName(controller));
  while (!run.finished() && run.plantState().inputs[0] + plant.lengthMm() < 65.0) run.step();
  Eigen::Matrix3d j;
  for (auto _ : st) benchmark::DoNotOptimize(run.currentJacobian(j));
}
BENCHMARK_CAPTURE(BM_ModelJacobianAt69mm, central_difference, "mech+50")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ModelJacobianAt69mm, exact, "mech+50-exact")->Unit(benchmark::kMicrosecond);

// The default study: 12 targets × 2 tasks × 4 controllers on 2 threads (wall time).
void BM_DefaultStudy(benchmark::State& st) {
  StudySpec spec;
  spec.jobs = 2;
  for (auto _ : st) benchmark::DoNotOptimize(runStudy(prostatePhantom(), spec).size());
}
BENCHMARK(BM_DefaultStudy)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The robustness lab's workload: 1000 samples × target 9 × point stabilisation × the four
// paper controllers, tissue μ varied by 30 % and an EM tracker of 0.5 mm (wall time, 2 threads).
void BM_MonteCarlo1000SamplesTarget9(benchmark::State& st) {
  MonteCarloSpec spec;
  spec.study.target_ids = {9};
  spec.study.tasks = {Task::kPointStabilization};
  spec.study.jobs = 2;
  spec.samples = 1000;
  spec.vary = "mu:0.3";
  spec.sensor = "gaussian:0.5";
  for (auto _ : st) benchmark::DoNotOptimize(runMonteCarlo(prostatePhantom(), spec).rows.size());
}
BENCHMARK(BM_MonteCarlo1000SamplesTarget9)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace needlelab
