// Speed targets of issue 3: one mechanics-based control step, and the whole study.
#include <benchmark/benchmark.h>

#include "control/control_run.h"
#include "control/registry.h"
#include "io/phantom_file.h"
#include "study/study.h"

namespace needlelab {
namespace {

const Phantom& prostatePhantom() {
  static const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  return p;
}

// One control step of a mechanics-based (+50 %) controller on target 9's path following,
// model Jacobian plus plant move, measured over the whole run and restarted when it ends.
void mechanicsStep(benchmark::State& st, const char* controller) {
  const NeedleModel plant(prostatePhantom().scene);
  const TargetPlan plan = planTarget(plant, *prostatePhantom().findTarget(9));
  ControlRun run(plant, plan, Task::kPathFollowing, controllerByName(controller));
  for (auto _ : st) {
    if (run.finished()) {
      st.PauseTiming();
      run.reset();
      st.ResumeTiming();
    }
    benchmark::DoNotOptimize(run.step().err_mm);
  }
}
void BM_MechanicsStepCentralDifference(benchmark::State& st) { mechanicsStep(st, "mech+50"); }
void BM_MechanicsStepExactJacobian(benchmark::State& st) { mechanicsStep(st, "mech+50-exact"); }
BENCHMARK(BM_MechanicsStepCentralDifference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MechanicsStepExactJacobian)->Unit(benchmark::kMicrosecond);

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

}  // namespace
}  // namespace needlelab
