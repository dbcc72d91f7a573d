// Speed target of issue 5: a two-parameter fit to the shipped 10-point data set.
#include <benchmark/benchmark.h>

#include "calibrate/calibrate.h"
#include "io/measurements_csv.h"
#include "io/phantom_file.h"

namespace needlelab {
namespace {

void BM_TwoParameterFitToPaperDeflection(benchmark::State& st) {
  const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  const MeasurementSet data =
      loadMeasurements(NEEDLELAB_PHANTOM_DIR "/measurements/paper_deflection.csv", p.scene);
  const auto fit = parseFitList("bevel,mu-scale", p.scene);
  int evaluations = 0;
  for (auto _ : st) {
    const CalibrationReport r = calibrate(p, data, fit);
    if (!r.converged) st.SkipWithError("fit did not converge");
    evaluations = r.evaluations;
  }
  st.counters["simulated_sets"] = evaluations;
}
BENCHMARK(BM_TwoParameterFitToPaperDeflection)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace needlelab
