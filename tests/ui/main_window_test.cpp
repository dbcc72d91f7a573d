// GUI tests: drive the real window offscreen (QT_QPA_PLATFORM=offscreen, set by ctest).
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QPushButton>
#include <QSvgRenderer>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QUndoStack>
#include <iostream>

#include "io/session.h"
#include "calibrate_dialog.h"
#include "main_window.h"
#include "slice_view.h"

namespace needlelab::ui {
namespace {

const QString kPhantom = NEEDLELAB_PHANTOM_DIR "/prostate.json";

/// Processes events until done() or the timeout.
template <class F>
bool waitFor(F done, int timeout_ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout_ms) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    QThread::msleep(1);
  }
  return true;
}

class MainWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    w_ = std::make_unique<MainWindow>();
    QString err;
    ASSERT_TRUE(w_->loadPhantomFile(kPhantom, &err)) << err.toStdString();
    w_->resize(1400, 900);
    w_->show();
    ASSERT_TRUE(waitFor([&] { return w_->lastSnapshot().has_plan; }));
    w_->sliceView()->fitAll();
    QApplication::processEvents();
  }
  /// Left click on the slice view at a point given in mm.
  void clickAtMm(double x, double y) {
    SliceView* v = w_->sliceView();
    const QPoint p = v->mapFromScene(v->toScene(x, y));
    QTest::mouseClick(v->viewport(), Qt::LeftButton, {}, p);
  }
  std::unique_ptr<MainWindow> w_;
};

TEST_F(MainWindowTest, ClickOnTheSliceAddsATargetAndUndoRemovesIt) {
  const std::size_t before = w_->phantom().targets.size();
  clickAtMm(50.0, 2.0);
  ASSERT_EQ(w_->phantom().targets.size(), before + 1) << w_->lastMessage().toStdString();
  const Target& t = w_->phantom().targets.back();
  EXPECT_NEAR(t.depth_mm, 50.0, 0.5);
  EXPECT_NEAR(t.y_mm, 2.0, 0.3);
  EXPECT_EQ(w_->selectedTarget(), t.id);
  w_->undoStack()->undo();
  EXPECT_EQ(w_->phantom().targets.size(), before);
  w_->undoStack()->redo();
  EXPECT_EQ(w_->phantom().targets.size(), before + 1);
  EXPECT_TRUE(w_->isWindowModified());
}

TEST_F(MainWindowTest, EveryTargetShowsItsEntryOffsetAndHole) {
  const auto& offsets = w_->lastSnapshot().entry_offsets_mm;
  ASSERT_EQ(offsets.size(), 12u);
  // Same insertion, stopped at other depths on the way: equal to the solver tolerance.
  EXPECT_NEAR(offsets.at(9), w_->lastSnapshot().plan.y_entry_mm, 1e-6);  // target 9 is selected
  EXPECT_GT(offsets.at(1), offsets.at(9));  // deeper targets deflect more: enter further up
}

TEST_F(MainWindowTest, ATargetOutsideTheTissueIsRefused) {
  const std::size_t before = w_->phantom().targets.size();
  clickAtMm(-10.0, 0.0);
  EXPECT_EQ(w_->phantom().targets.size(), before);
  EXPECT_TRUE(w_->lastMessage().contains("outside the tissue")) << w_->lastMessage().toStdString();
}

TEST_F(MainWindowTest, DraggingATargetMovesIt) {
  SliceView* v = w_->sliceView();
  const Target t9 = *w_->phantom().findTarget(9);
  const QPoint from = v->mapFromScene(v->toScene(t9.depth_mm, t9.y_mm));
  const QPoint to = v->mapFromScene(v->toScene(60.0, -2.0));
  QTest::mousePress(v->viewport(), Qt::LeftButton, {}, from);
  QMouseEvent move(QEvent::MouseMove, QPointF(to), v->viewport()->mapToGlobal(QPointF(to)), Qt::NoButton,
                   Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(v->viewport(), &move);
  QTest::mouseRelease(v->viewport(), Qt::LeftButton, {}, to);
  EXPECT_NEAR(w_->phantom().findTarget(9)->depth_mm, 60.0, 0.5);
  EXPECT_NEAR(w_->phantom().findTarget(9)->y_mm, -2.0, 0.3);
}

TEST_F(MainWindowTest, EditingMuInTheLayerTableChangesTheNeedle) {
  const double deflection = w_->lastSnapshot().plan.deflection_mm;
  const int gen = w_->lastSnapshot().generation;
  w_->layerTable()->item(4, 3)->setText("1600");  // prostate μ: 3200 → 1600 Pa
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[4].mu_pa, 1600.0);
  ASSERT_TRUE(waitFor([&] { return w_->lastSnapshot().generation > gen; }));
  EXPECT_GT(std::abs(w_->lastSnapshot().plan.deflection_mm - deflection), 0.05);
  w_->undoStack()->undo();
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[4].mu_pa, 3200.0);
  // An invalid edit is refused and the table shows the value in force.
  w_->layerTable()->item(2, 2)->setText("4");  // muscle end before its start
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].x_end_mm, 10.0);
  EXPECT_TRUE(w_->lastMessage().contains("layers[2].x_end_mm")) << w_->lastMessage().toStdString();
  EXPECT_EQ(w_->layerTable()->item(2, 2)->text(), "10");
}

TEST_F(MainWindowTest, StepUpdatesChartsAndLiveValues) {
  for (int i = 0; i < 3; ++i) QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 3; }));
  w_->renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("tip0"), 4);  // start + 3 steps
  EXPECT_EQ(w_->charts().inputs().pointCount("base0"), 4);
  EXPECT_EQ(w_->charts().error().pointCount("error0"), 3);
  const QString live = w_->liveValuesText();
  EXPECT_TRUE(live.contains("step 3")) << live.toStdString();
  EXPECT_TRUE(live.contains("data-driven J (Broyden)"));
  EXPECT_TRUE(live.contains("mechanics J (nominal model)"));
  // Reset: back to the start, and the run is kept for overlaying.
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().empty(); }));
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 1; }));
  w_->renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("tip0"), 4);  // the kept run
  EXPECT_EQ(w_->charts().tip().pointCount("tip1"), 2);  // the live one
}

TEST_F(MainWindowTest, MechanicsBasedRunReachesTarget9AndTheGuiStaysResponsive) {
  w_->controllerCombo()->setCurrentIndex(2);  // mechanics-based
  ASSERT_TRUE(waitFor([&] { return w_->lastSnapshot().has_plan && w_->liveSteps().empty(); }));
  w_->startLatencyProbe();
  QTest::mouseClick(w_->runButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->lastSnapshot().stop != StopReason::kRunning; }, 60000));
  w_->stopLatencyProbe();
  EXPECT_EQ(w_->lastSnapshot().stop, StopReason::kGoalReached);
  EXPECT_LE(w_->liveSteps().back().err_mm, 0.25);
  // Reported, not asserted (speed is measured, not a unit-test verdict).
  std::cout << "[ measure ] point stabilisation of target 9 (mechanics-based, "
            << w_->liveSteps().size() << " steps, live plotting): longest event-loop stall "
            << w_->maxStallMs() << " ms\n";
  ::testing::Test::RecordProperty("max_stall_ms", std::to_string(w_->maxStallMs()));
}

TEST_F(MainWindowTest, SaveAndReopenGiveTheSameSession) {
  clickAtMm(45.0, 1.0);
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 1; }));
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);  // keeps the run in the session
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().empty(); }));
  QTemporaryDir dir;
  const QString file = dir.filePath("s.nlsession");
  QString err;
  ASSERT_TRUE(w_->saveSessionTo(file, &err)) << err.toStdString();
  EXPECT_FALSE(w_->isWindowModified());
  MainWindow other;
  ASSERT_TRUE(other.openSession(file, &err)) << err.toStdString();
  EXPECT_EQ(sessionToJson(other.session()), sessionToJson(w_->session()));
  EXPECT_EQ(other.session().runs.size(), 1u);
  // A run in progress is saved too.
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 1; }));
  EXPECT_EQ(w_->session().runs.size(), 2u);
  EXPECT_EQ(other.selectedTarget(), w_->selectedTarget());
}

TEST_F(MainWindowTest, ACorruptSessionIsRefusedAndTheWorkIsKept) {
  clickAtMm(45.0, 1.0);
  const std::string before = sessionToJson(w_->session());
  QTemporaryDir dir;
  const QString file = dir.filePath("bad.nlsession");
  QFile f(file);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("{\"format\": \"needlelab-session\", \"version\": 1, \"phantom\": {\"needle\": ");
  f.close();
  QString err;
  EXPECT_FALSE(w_->openSession(file, &err));
  EXPECT_TRUE(err.contains(file)) << err.toStdString();
  EXPECT_TRUE(err.contains("syntax error")) << err.toStdString();
  EXPECT_EQ(sessionToJson(w_->session()), before);
  EXPECT_TRUE(w_->isWindowModified());
}

TEST_F(MainWindowTest, ExportsChartsAndSliceThatReadBack) {
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 1; }));
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->exportCharts(dir.path(), "c", {"png", "svg", "pdf"}, &err)) << err.toStdString();
  const QImage png(dir.filePath("c_tip.png"));
  ASSERT_FALSE(png.isNull());
  EXPECT_EQ(png.size(), QSize(900, 600));
  bool varied = false;
  for (int y = 0; y < png.height() && !varied; y += 7) {
    for (int x = 0; x < png.width() && !varied; x += 7) varied = png.pixel(x, y) != png.pixel(0, 0);
  }
  EXPECT_TRUE(varied);  // not a blank image
  QSvgRenderer svg(dir.filePath("c_inputs.svg"));
  EXPECT_TRUE(svg.isValid());
  EXPECT_GT(QFileInfo(dir.filePath("c_error.pdf")).size(), 1000);
  ASSERT_TRUE(w_->exportSlice(dir.filePath("slice.svg"), &err)) << err.toStdString();
  EXPECT_TRUE(QSvgRenderer(dir.filePath("slice.svg")).isValid());
  ASSERT_TRUE(w_->exportSlice(dir.filePath("slice.png"), &err));
  EXPECT_FALSE(QImage(dir.filePath("slice.png")).isNull());
  ASSERT_TRUE(w_->exportRunCsv(dir.filePath("run.csv"), &err));
  QFile csv(dir.filePath("run.csv"));
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  EXPECT_EQ(csv.readAll().count('\n'), 3);  // header, start, one step
  EXPECT_FALSE(w_->exportCharts(dir.path(), "c", {"bmp"}, &err));
  EXPECT_TRUE(err.contains("unknown format"));
}

TEST_F(MainWindowTest, CalibrateDialogFitsAndAppliesWithUndo) {
  CalibrateDialog* d = w_->calibrateDialog();
  d->setDataFile(NEEDLELAB_PHANTOM_DIR "/measurements/paper_deflection.csv");
  d->setFitList("bevel,mu-scale");
  ASSERT_TRUE(d->start()) << d->message().toStdString();
  ASSERT_TRUE(waitFor([&] { return !d->running(); }, 60000));
  ASSERT_TRUE(d->report().has_value()) << d->message().toStdString();
  EXPECT_LT(d->report()->rms_after_mm, d->report()->rms_before_mm);
  EXPECT_EQ(d->plot().seriesCount(), 3);  // measured, before, after
  EXPECT_EQ(d->plot().pointCount("measured"), 10);
  QTest::mouseClick(d->applyButton(), Qt::LeftButton);
  EXPECT_NEAR(w_->phantom().scene.bevel.offset_mm, d->report()->parameters[0].value, 1e-12);
  EXPECT_EQ(w_->phantom().targets.size(), 12u);
  w_->undoStack()->undo();
  EXPECT_DOUBLE_EQ(w_->phantom().scene.bevel.offset_mm, -0.3);
  // A bad data file is refused with its message.
  d->setDataFile("/nonexistent.csv");
  EXPECT_FALSE(d->start());
  EXPECT_TRUE(d->message().contains("/nonexistent.csv")) << d->message().toStdString();
}

TEST_F(MainWindowTest, TheStudyRunsInTheBackgroundAndFillsTheTable) {
  w_->startStudy();
  EXPECT_TRUE(w_->studyRunning());
  ASSERT_TRUE(waitFor([&] { return !w_->studyRunning() && !w_->studyResults().empty(); }, 120000));
  EXPECT_EQ(w_->studyResults().size(), 96u);
  EXPECT_EQ(w_->studyTable()->rowCount(), 12);
  w_->studyTable()->cellClicked(11, 0);  // the deepest target's runs
  EXPECT_EQ(w_->charts().tip().seriesCount(), 4 + 1);  // four controllers + desired path
  EXPECT_TRUE(w_->lastMessage().contains("target 9")) << w_->lastMessage().toStdString();
}

}  // namespace
}  // namespace needlelab::ui

int main(int argc, char** argv) {
  // Offscreen whatever the environment (test discovery runs without ctest's ENVIRONMENT).
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  qputenv("NEEDLELAB_NO_PROMPT", "1");
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
