// Speed targets of issue 2, measured on the bundled prostate phantom (170 elements).
#include <benchmark/benchmark.h>

#include "io/phantom_file.h"
#include "sim/insertion.h"

namespace needlelab {
namespace {

const Scene& prostate() {
  static const Scene scene = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json").scene;
  return scene;
}

// One warm-started equilibrium solve at 69 mm after a small lateral template move
// (alternating ±0.05 mm so each solve has real work to do).
void BM_WarmStartedSolveAt69mm(benchmark::State& st) {
  const NeedleModel model(prostate());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 69.02, 0.0, ws);
  Inputs u = ins.state.inputs;
  double sign = 1.0;
  int iterations = 0;
  for (auto _ : st) {
    u[2] += sign * 0.05;
    sign = -sign;
    const SolveReport r = model.solveAt(u, ins.state, ws);
    iterations += r.newton_iterations;
    if (!r.converged) st.SkipWithError("solve failed");
  }
  st.counters["newton_its"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_WarmStartedSolveAt69mm)->Unit(benchmark::kMicrosecond);

// A full straight insertion from the skin to 69 mm (139 contact points).
void BM_StraightInsertionTo69mm(benchmark::State& st) {
  const NeedleModel model(prostate());
  Workspace ws = model.makeWorkspace();
  for (auto _ : st) {
    Insertion ins = insertStraight(model, 69.02, 0.0, ws);
    benchmark::DoNotOptimize(ins.state.dofs.data());
    if (!ins.report.converged) st.SkipWithError("insertion failed");
  }
}
BENCHMARK(BM_StraightInsertionTo69mm)->Unit(benchmark::kMillisecond);

// The banded factorisation and one solve of the 342-dof beam system.
void BM_BandedFactorizeAndSolve(benchmark::State& st) {
  const NeedleModel model(prostate());
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 69.02, 0.0, ws);
  Eigen::VectorXd r(model.dofCount());
  for (auto _ : st) {
    model.residualAndTangent(ins.state, ws.residual, &ws.tangent);
    ws.tangent.setIdentityRowCol(0);
    ws.tangent.setIdentityRowCol(1);
    if (!ws.tangent.factorize()) st.SkipWithError("not SPD");
    ws.tangent.solveInPlace(ws.residual);
    benchmark::DoNotOptimize(ws.residual.data());
  }
}
BENCHMARK(BM_BandedFactorizeAndSolve)->Unit(benchmark::kMicrosecond);

void BM_AssembleOnly(benchmark::State& st) {
  const NeedleModel model(prostate());
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 69.02, 0.0, ws);
  for (auto _ : st) {
    model.residualAndTangent(ins.state, ws.residual, &ws.tangent);
    benchmark::DoNotOptimize(ws.residual.data());
  }
}
BENCHMARK(BM_AssembleOnly)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace needlelab

BENCHMARK_MAIN();
