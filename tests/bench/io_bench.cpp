// Reading documents at scale (issue "Reliability", "Scale"): parsing is linear in the number
// of targets, outline points and saved runs. Complexity() fits the exponent from the sizes.
#include <benchmark/benchmark.h>

#include <string>

#include "io/phantom_file.h"
#include "io/session_file.h"

namespace needlelab {
namespace {

const Phantom& prostate() {
  static const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  return p;
}

void BM_ParsePhantomWithTargets(benchmark::State& st) {
  Phantom p = prostate();
  p.targets.clear();
  for (int i = 0; i < st.range(0); ++i) p.targets.push_back(Target{i + 1, "", 30.0 + 1e-3 * i, -1.0, 0.0, false});
  const std::string text = phantomToJson(p);
  for (auto _ : st) benchmark::DoNotOptimize(parsePhantom(text, "many.json"));
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_ParsePhantomWithTargets)->RangeMultiplier(10)->Range(100, 10000)->Complexity()->Unit(benchmark::kMillisecond);

void BM_ParsePhantomWithOutlinePoints(benchmark::State& st) {
  Phantom p = prostate();
  p.organs.resize(1);
  p.organs[0].outline_mm.assign(static_cast<std::size_t>(st.range(0)), {50.0, 1.0});
  const std::string text = phantomToJson(p);
  for (auto _ : st) benchmark::DoNotOptimize(parsePhantom(text, "outline.json"));
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_ParsePhantomWithOutlinePoints)->RangeMultiplier(10)->Range(1000, 100000)->Complexity()->Unit(benchmark::kMillisecond);

void BM_ParseSessionWithRuns(benchmark::State& st) {
  Session s = loadSession(NEEDLELAB_PHANTOM_DIR "/../resources/examples/1-path-or-point.nlsession");
  RunTrace run = s.runs.front();
  run.steps.resize(1);
  s.runs.assign(static_cast<std::size_t>(st.range(0)), run);
  const std::string text = sessionToJson(s);
  for (auto _ : st) benchmark::DoNotOptimize(parseSession(text, "runs.nlsession"));
  st.SetComplexityN(st.range(0));
  st.counters["MiB"] = static_cast<double>(text.size()) / (1 << 20);
}
BENCHMARK(BM_ParseSessionWithRuns)->RangeMultiplier(10)->Range(100, 10000)->Complexity()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace needlelab
