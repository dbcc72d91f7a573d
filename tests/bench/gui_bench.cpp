// How responsive the window stays while it steers and plots live, and how long big
// documents take to open: the longest event-loop
// stall during a whole mechanics-based point stabilisation of target 9 (a measurement, so a
// benchmark, not a test). Runs offscreen.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSettings>
#include <QTemporaryDir>
#include <QThread>
#include <QTableWidget>
#include <QTest>

#include "io/phantom_file.h"
#include "io/session_file.h"
#include "main_window.h"
#include "wait_for.h"
#include "session_controller.h"
#include "simulation_presenter.h"
#include "panels/targets_panel.h"

namespace needlelab::ui {
namespace {

void BM_GuiStallDuringLiveRun(benchmark::State& st) {
  for (auto _ : st) {
    MainWindow w;
    QString err;
    if (!w.sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) {
      st.SkipWithError(err.toStdString().c_str());
      return;
    }
    w.resize(1400, 900);
    w.show();
    w.controllerCombo()->setCurrentIndex(w.controllerCombo()->findData("mech"));
    waitFor([&] { return w.simulation().lastSnapshot().has_plan && w.simulation().lastSnapshot().settings.kind == "mech"; }, 20000);
    w.startLatencyProbe();
    QTest::mouseClick(w.runButton(), Qt::LeftButton);
    const bool done = waitFor([&] { return w.simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000);
    w.stopLatencyProbe();
    if (!done || w.simulation().lastSnapshot().stop != StopReason::kGoalReached) {
      st.SkipWithError("the run did not reach target 9");
      return;
    }
    st.counters["max_stall_ms"] = w.maxStallMs();
    st.counters["steps"] = static_cast<double>(w.simulation().liveSteps().size());
  }
}
BENCHMARK(BM_GuiStallDuringLiveRun)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// Opening big documents in the window, to the filled target table (issue "Reliability",
// "Scale"; the table used to re-measure every row at every cell: 200 targets took 8 s).
void BM_OpenPhantomWithTargets(benchmark::State& st) {
  QTemporaryDir dir;
  Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  p.targets.clear();
  for (int i = 0; i < st.range(0); ++i) p.targets.push_back(Target{i + 1, "", 30.0 + 1e-3 * i, -1.0, 0.0, false});
  const QString file = dir.filePath("many.json");
  savePhantom(p, file.toStdString());
  for (auto _ : st) {
    MainWindow w;
    QString err;
    if (!w.sessions().loadPhantomFile(file, &err)) {
      st.SkipWithError(err.toStdString().c_str());
      return;
    }
    w.resize(1400, 900);
    w.show();
    QApplication::processEvents();
    if (w.targetsPanel()->table()->rowCount() != st.range(0)) {
      st.SkipWithError("the table is not filled");
      break;
    }
  }
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_OpenPhantomWithTargets)->RangeMultiplier(10)->Range(100, 10000)->Complexity()->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenSessionWithRuns(benchmark::State& st) {
  QTemporaryDir dir;
  Session s = loadSession(NEEDLELAB_PHANTOM_DIR "/../resources/examples/1-path-or-point.nlsession");
  RunTrace run = s.runs.front();
  run.steps.resize(1);
  s.runs.assign(static_cast<std::size_t>(st.range(0)), run);
  const QString file = dir.filePath("runs.nlsession");
  saveSession(s, file.toStdString());
  for (auto _ : st) {
    MainWindow w;
    QString err;
    if (!w.sessions().openSession(file, &err)) {
      st.SkipWithError(err.toStdString().c_str());
      return;
    }
    w.resize(1400, 900);
    w.show();
    QApplication::processEvents();
  }
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_OpenSessionWithRuns)->RangeMultiplier(10)->Range(100, 5000)->Complexity()->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace needlelab::ui

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QTemporaryDir settings;  // not the user's settings
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings.path());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
