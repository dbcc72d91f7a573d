// How responsive the window stays while it steers and plots live: the longest event-loop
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
#include <QTest>

#include "main_window.h"

namespace needlelab::ui {
namespace {

template <class F>
bool waitFor(F done, int timeout_ms) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout_ms) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    QThread::msleep(1);
  }
  return true;
}

void BM_GuiStallDuringLiveRun(benchmark::State& st) {
  for (auto _ : st) {
    MainWindow w;
    QString err;
    if (!w.loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/prostate.json", &err)) {
      st.SkipWithError(err.toStdString().c_str());
      return;
    }
    w.resize(1400, 900);
    w.show();
    w.controllerCombo()->setCurrentIndex(w.controllerCombo()->findData("mech"));
    waitFor([&] { return w.lastSnapshot().has_plan && w.lastSnapshot().settings.kind == "mech"; }, 20000);
    w.startLatencyProbe();
    QTest::mouseClick(w.runButton(), Qt::LeftButton);
    const bool done = waitFor([&] { return w.lastSnapshot().stop != StopReason::kRunning; }, 60000);
    w.stopLatencyProbe();
    if (!done || w.lastSnapshot().stop != StopReason::kGoalReached) {
      st.SkipWithError("the run did not reach target 9");
      return;
    }
    st.counters["max_stall_ms"] = w.maxStallMs();
    st.counters["steps"] = static_cast<double>(w.liveSteps().size());
  }
}
BENCHMARK(BM_GuiStallDuringLiveRun)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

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
