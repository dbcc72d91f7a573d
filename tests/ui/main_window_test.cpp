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

#include <QAction>
#include <QLineEdit>
#include <QSettings>
#include <QSpinBox>
#include <QDoubleSpinBox>
#include <deque>

#include "calibrate_dialog.h"
#include "dialogs.h"
#include "document.h"
#include "io/session_file.h"
#include "main_window.h"
#include "panels/controller_panel.h"
#include "panels/robustness_panel.h"
#include "plot/plot.h"
#include "panels/targets_panel.h"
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

/// Answers the window's questions from a script and counts them.
class ScriptedDialogs : public Dialogs {
 public:
  std::deque<QString> open_files;                     // openFile answers, in order
  std::deque<std::pair<QString, QString>> save_files;  // pickSaveFile: file and filter
  std::deque<Answer> save_answers;                     // askToSave
  std::deque<bool> confirmations;                      // confirm
  int asked_to_save = 0, opened = 0, confirmed = 0, warnings = 0;
  QString last_warning;

  QString openFile(QWidget*, const QString&, const QString&) override {
    ++opened;
    if (open_files.empty()) return {};
    const QString f = open_files.front();
    open_files.pop_front();
    return f;
  }
  QString pickSaveFile(QWidget*, const QString&, const QString&, const QString&,
                       QString* selected_filter) override {
    if (save_files.empty()) return {};
    const auto [file, filter] = save_files.front();
    save_files.pop_front();
    *selected_filter = filter;
    return file;
  }
  Answer askToSave(QWidget*, const QString&) override {
    ++asked_to_save;
    if (save_answers.empty()) return Answer::kCancel;
    const Answer a = save_answers.front();
    save_answers.pop_front();
    return a;
  }
  bool confirm(QWidget*, const QString&, const QString&) override {
    ++confirmed;
    if (confirmations.empty()) return false;
    const bool c = confirmations.front();
    confirmations.pop_front();
    return c;
  }
  std::deque<QSize> sizes;  // chooseSize answers; the suggestion when empty
  int informed = 0;
  QString last_information;
  QSize chooseSize(QWidget*, const QString&, QSize suggested) override {
    if (sizes.empty()) return suggested;
    const QSize s = sizes.front();
    sizes.pop_front();
    return s;
  }
  void inform(QWidget*, const QString&, const QString& text) override {
    ++informed;
    last_information = text;
  }
  void warn(QWidget*, const QString&, const QString& text) override {
    ++warnings;
    last_warning = text;
  }
};

class MainWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    w_ = std::make_unique<MainWindow>();
    auto dialogs = std::make_unique<ScriptedDialogs>();
    dialogs_ = dialogs.get();
    w_->setDialogs(std::move(dialogs));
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
  /// Waits until the simulation has taken the document's current plan.
  void waitForPlan() {
    ASSERT_TRUE(waitFor([&] {
      return w_->lastSnapshot().has_plan && w_->lastSnapshot().settings == w_->document().controller() &&
             w_->lastSnapshot().task == w_->document().task();
    }));
  }
  /// Presses Step once and waits until the live run has `n_total` steps.
  void step(std::size_t n_total) {
    QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == n_total; }));
  }
  std::unique_ptr<MainWindow> w_;
  ScriptedDialogs* dialogs_ = nullptr;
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
  // The Jacobians moved out of the compact live values into their own
  // collapsible section.
  EXPECT_FALSE(live.contains("data-driven J (Broyden)"));
  const QString jac = w_->jacobiansText();
  EXPECT_TRUE(jac.contains("data-driven J (Broyden)")) << jac.toStdString();
  EXPECT_TRUE(jac.contains("mechanics J (nominal model)"));
  // Reset: back to the start, and the run is kept for overlaying.
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().empty(); }));
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 1; }));
  w_->renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("tip0"), 4);  // the kept run
  EXPECT_EQ(w_->charts().tip().pointCount("tip1"), 2);  // the live one
}

TEST_F(MainWindowTest, MechanicsBasedRunReachesTarget9) {
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  waitForPlan();
  EXPECT_EQ(w_->lastSnapshot().settings.kind, "mech");
  QTest::mouseClick(w_->runButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->lastSnapshot().stop != StopReason::kRunning; }, 60000));
  EXPECT_EQ(w_->lastSnapshot().stop, StopReason::kGoalReached);
  EXPECT_LE(w_->liveSteps().back().err_mm, 0.25);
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
  EXPECT_EQ(other.session(), w_->session());
  EXPECT_EQ(other.session().runs.size(), 1u);
  // A run in progress is saved too.
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->liveSteps().size() == 1; }));
  EXPECT_EQ(w_->session().runs.size(), 2u);
  EXPECT_EQ(other.selectedTarget(), w_->selectedTarget());
}

TEST_F(MainWindowTest, ACorruptSessionIsRefusedAndTheWorkIsKept) {
  clickAtMm(45.0, 1.0);
  const Session before = w_->session();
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
  EXPECT_EQ(w_->session(), before);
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
  EXPECT_FALSE(w_->exportCharts(dir.path(), "d", {"bmp"}, &err));
  EXPECT_TRUE(err.contains("unknown format")) << err.toStdString();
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

// Bug: a run kept when the controller or task changed was saved under the new ones.
TEST_F(MainWindowTest, AKeptRunIsSavedUnderItsOwnControllerAndTask) {
  ASSERT_EQ(w_->document().controller().kind, "data");
  ASSERT_EQ(w_->document().task(), Task::kPointStabilization);
  step(1);
  step(2);
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  w_->taskCombo()->setCurrentIndex(w_->taskCombo()->findData("path"));
  waitForPlan();
  ASSERT_EQ(w_->document().keptRuns().size(), 1u);
  const RunTrace& kept = w_->document().keptRuns().front();
  EXPECT_EQ(kept.controller.kind, "data");
  EXPECT_EQ(kept.task, Task::kPointStabilization);
  EXPECT_EQ(kept.steps.size(), 2u);
  EXPECT_EQ(w_->session().runs.front().controller.kind, "data");
}

// Bug: changing the task, controller or a setting did not mark the session modified; the
// model modulus scale was lost on save and reopen.
TEST_F(MainWindowTest, ControllerChangesMarkTheSessionModifiedAndSurviveSaving) {
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->saveSessionTo(dir.filePath("a.nlsession"), &err)) << err.toStdString();
  EXPECT_FALSE(w_->isWindowModified());
  w_->taskCombo()->setCurrentIndex(w_->taskCombo()->findData("path"));
  EXPECT_TRUE(w_->isWindowModified());
  w_->undoStack()->undo();
  EXPECT_FALSE(w_->isWindowModified());
  EXPECT_EQ(w_->document().task(), Task::kPointStabilization);
  // A mechanics-based controller with a +25 % model and a tighter goal.
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  auto* scale = qobject_cast<QDoubleSpinBox*>(w_->controllerPanel()->fieldEditor("model_modulus_scale"));
  ASSERT_NE(scale, nullptr);
  scale->setValue(1.25);
  auto* goal = qobject_cast<QDoubleSpinBox*>(w_->controllerPanel()->fieldEditor("goal_tolerance_mm"));
  ASSERT_NE(goal, nullptr);
  goal->setValue(0.2);
  EXPECT_TRUE(w_->isWindowModified());
  EXPECT_DOUBLE_EQ(w_->document().controller().model_modulus_scale, 1.25);
  EXPECT_EQ(w_->document().controller().name, "mech*1.25");
  ASSERT_TRUE(w_->saveSessionTo(dir.filePath("b.nlsession"), &err)) << err.toStdString();
  MainWindow other;
  ASSERT_TRUE(other.openSession(dir.filePath("b.nlsession"), &err)) << err.toStdString();
  EXPECT_EQ(other.document().controller(), w_->document().controller());
  EXPECT_DOUBLE_EQ(other.document().controller().model_modulus_scale, 1.25);
  EXPECT_DOUBLE_EQ(qobject_cast<QDoubleSpinBox*>(other.controllerPanel()->fieldEditor("model_modulus_scale"))->value(), 1.25);
}

// Bug: opening a session or phantom over unsaved changes did not ask first; quitting asks.
TEST_F(MainWindowTest, OpeningOrQuittingOverUnsavedChangesAsksFirst) {
  clickAtMm(45.0, 1.0);
  ASSERT_TRUE(w_->isWindowModified());
  const Session before = w_->session();
  // Cancel: nothing is opened, the work stays.
  dialogs_->save_answers = {Dialogs::Answer::kCancel};
  w_->action("open_session")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 1);
  EXPECT_EQ(dialogs_->opened, 0);
  EXPECT_EQ(w_->session(), before);
  dialogs_->save_answers = {Dialogs::Answer::kCancel};
  w_->action("open_phantom")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 2);
  EXPECT_EQ(dialogs_->opened, 0);
  // Quit: cancelled, the window stays open.
  dialogs_->save_answers = {Dialogs::Answer::kCancel};
  EXPECT_FALSE(w_->close());
  EXPECT_TRUE(w_->isVisible());
  EXPECT_EQ(dialogs_->asked_to_save, 3);
  // Save first: the save dialog, then the open dialog.
  QTemporaryDir dir;
  dialogs_->save_answers = {Dialogs::Answer::kSave};
  dialogs_->save_files = {{dir.filePath("kept.nlsession"), "NeedleLab session (*.nlsession)"}};
  dialogs_->open_files = {kPhantom};
  w_->action("open_phantom")->trigger();
  EXPECT_TRUE(QFileInfo::exists(dir.filePath("kept.nlsession")));
  EXPECT_EQ(loadSession(dir.filePath("kept.nlsession").toStdString()).phantom, before.phantom);
  EXPECT_EQ(w_->phantom().targets.size(), 12u);  // the bundled phantom, opened
  EXPECT_FALSE(w_->isWindowModified());
  // Nothing unsaved: no question.
  dialogs_->open_files = {kPhantom};
  w_->action("open_phantom")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 4);
}

// Bug: save and export dialogs did not add the chosen filter's extension.
TEST_F(MainWindowTest, SaveAndExportAddTheChosenFiltersExtension) {
  QTemporaryDir dir;
  dialogs_->save_files = {{dir.filePath("plan1"), "NeedleLab session (*.nlsession)"},
                          {dir.filePath("slice"), "PNG (*.png)"},
                          {dir.filePath("picture"), "SVG (*.svg)"},
                          {dir.filePath("run"), "CSV (*.csv)"}};
  w_->action("save_session_as")->trigger();
  EXPECT_TRUE(QFileInfo::exists(dir.filePath("plan1.nlsession")));
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("plan1")));
  w_->action("export_slice")->trigger();
  EXPECT_FALSE(QImage(dir.filePath("slice.png")).isNull()) << w_->lastMessage().toStdString();
  w_->action("export_slice")->trigger();
  EXPECT_TRUE(QSvgRenderer(dir.filePath("picture.svg")).isValid());
  step(1);
  w_->action("export_run")->trigger();
  EXPECT_TRUE(QFileInfo::exists(dir.filePath("run.csv")));
  EXPECT_EQ(dialogs_->warnings, 0) << dialogs_->last_warning.toStdString();
  EXPECT_EQ(withFilterSuffix("a.NLSESSION", "NeedleLab session (*.nlsession)"), "a.NLSESSION");
  EXPECT_EQ(withFilterSuffix("a.tar", "PNG (*.png)"), "a.tar.png");
}

// Bug: chart export wrote fixed names into the folder and silently replaced earlier files.
TEST_F(MainWindowTest, ChartExportAsksBeforeReplacingFiles) {
  step(1);
  QTemporaryDir dir;
  auto readAll = [&](const QString& name) {
    QFile f(dir.filePath(name));
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
  };
  dialogs_->save_files = {{dir.filePath("first"), "SVG (*.svg)"}};
  w_->action("export_charts")->trigger();
  for (const char* name : {"first_tip.svg", "first_inputs.svg", "first_error.svg"}) {
    EXPECT_TRUE(QFileInfo::exists(dir.filePath(name))) << name;
  }
  EXPECT_EQ(dialogs_->confirmed, 0);
  const QByteArray old = readAll("first_tip.svg");
  step(2);  // the charts change
  // The same name again: asked, refused, nothing replaced.
  dialogs_->save_files = {{dir.filePath("first_tip.svg"), "SVG (*.svg)"}};
  dialogs_->confirmations = {false};
  w_->action("export_charts")->trigger();
  EXPECT_EQ(dialogs_->confirmed, 1);
  EXPECT_EQ(readAll("first_tip.svg"), old);
  EXPECT_TRUE(w_->lastMessage().contains("not exported")) << w_->lastMessage().toStdString();
  // Asked again and accepted: replaced.
  dialogs_->save_files = {{dir.filePath("first.svg"), "SVG (*.svg)"}};
  dialogs_->confirmations = {true};
  w_->action("export_charts")->trigger();
  EXPECT_EQ(dialogs_->confirmed, 2);
  EXPECT_NE(readAll("first_tip.svg"), old);
}

// Bug: renaming a target kept only the words between "Target N" and the colon.
TEST_F(MainWindowTest, RenamingATargetKeepsTheWholeName) {
  QTableWidget* table = w_->targetsPanel()->table();
  int row = -1;
  for (int r = 0; r < table->rowCount(); ++r) {
    if (table->item(r, 0)->data(Qt::UserRole).toInt() == 9) row = r;
  }
  ASSERT_GE(row, 0);
  table->item(row, 1)->setText("Target 3 left apex: lateral, 2nd core");
  EXPECT_EQ(w_->phantom().findTarget(9)->name, "Target 3 left apex: lateral, 2nd core");
  w_->undoStack()->undo();
  EXPECT_EQ(w_->phantom().findTarget(9)->name, "");
}

// Bug: the tests wrote into the user's real settings.
TEST_F(MainWindowTest, TheTestsKeepToTheirOwnSettings) {
  const QString own = qEnvironmentVariable("NEEDLELAB_TEST_SETTINGS_DIR");
  ASSERT_FALSE(own.isEmpty());
  EXPECT_TRUE(QSettings().fileName().startsWith(own)) << QSettings().fileName().toStdString();
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->saveSessionTo(dir.filePath("recent.nlsession"), &err));
  QSettings in_own(own + "/NeedleLab/NeedleLab.ini", QSettings::IniFormat);
  EXPECT_TRUE(in_own.value("recentFiles").toStringList().contains(QFileInfo(dir.filePath("recent.nlsession")).absoluteFilePath()));
}

TEST_F(MainWindowTest, ANoisySensorShowsMeasurementsAndTheEstimate) {
  auto* sensor = qobject_cast<QComboBox*>(w_->controllerPanel()->fieldEditor("sensor"));
  auto* filter = qobject_cast<QComboBox*>(w_->controllerPanel()->fieldEditor("filter"));
  ASSERT_NE(sensor, nullptr);
  ASSERT_NE(filter, nullptr);
  sensor->setCurrentText("gaussian:0.5");
  emit sensor->activated(sensor->currentIndex());
  filter->setCurrentIndex(filter->findText("kalman"));
  waitForPlan();
  EXPECT_EQ(w_->lastSnapshot().settings.sensor, "gaussian:0.5");
  EXPECT_EQ(w_->lastSnapshot().settings.filter, "kalman");
  step(1);
  step(2);
  step(3);
  w_->renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("measured0"), 3);
  EXPECT_EQ(w_->charts().tip().pointCount("estimate0"), 4);
  const StepRecord& last = w_->liveSteps().back();
  EXPECT_NE(last.y_meas, last.y_after);
  EXPECT_GT(last.filter_covariance(1, 1), 0.0);
  // The ideal sensor shows no such series.
  sensor->setCurrentText("ideal");
  emit sensor->activated(sensor->currentIndex());
  waitForPlan();
  step(1);
  w_->renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("measured1"), -1);
}

TEST_F(MainWindowTest, TheRobustnessTabRunsACampaignInTheBackground) {
  RobustnessPanel* lab = w_->robustnessPanel();
  lab->samplesField()->setValue(3);
  lab->targetsField()->setText("9");
  lab->controllersField()->setText("none,mech-50");
  lab->variationField()->setText("mu:prostate:0.3");
  lab->sensorField()->setCurrentText("ultrasound:1.2:0.1");
  ASSERT_TRUE(lab->start());
  EXPECT_TRUE(lab->running());
  ASSERT_TRUE(waitFor([&] { return !lab->running() && !lab->result().rows.empty(); }, 120000));
  EXPECT_EQ(lab->result().rows.size(), 2u * 2u * 3u);  // tasks × controllers × samples
  EXPECT_EQ(lab->table()->rowCount(), 4);
  EXPECT_EQ(lab->plot().seriesCount(), 2 * 4);  // a box, a median and two whiskers each
  EXPECT_TRUE(w_->lastMessage().contains("12 sample runs")) << w_->lastMessage().toStdString();
  // A bad field is named, and nothing runs.
  lab->variationField()->setText("mu:liver:0.3");
  EXPECT_FALSE(lab->start());
  EXPECT_TRUE(w_->lastMessage().contains("no layer named 'liver'")) << w_->lastMessage().toStdString();
}

}  // namespace
}  // namespace needlelab::ui

int main(int argc, char** argv) {
  // Offscreen whatever the environment (test discovery runs without ctest's ENVIRONMENT).
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QApplication::setOrganizationName("NeedleLab");
  QApplication::setApplicationName("NeedleLab");
  // The tests' own settings, never the user's (recent files, window geometry).
  QTemporaryDir settings_dir;
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings_dir.path());
  qputenv("NEEDLELAB_TEST_SETTINGS_DIR", settings_dir.path().toUtf8());
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

namespace needlelab::ui {
namespace {

// Issue 12 in the window: the law's options are panel fields; their effect shows live.
TEST_F(MainWindowTest, TheLawsInputsAndBudgetsAreSetInThePanelAndShownLive) {
  auto* inputs = qobject_cast<QComboBox*>(w_->controllerPanel()->fieldEditor("inputs"));
  auto* budget = qobject_cast<QLineEdit*>(w_->controllerPanel()->fieldEditor("template_budget_mm"));
  ASSERT_NE(inputs, nullptr);
  ASSERT_NE(budget, nullptr);
  EXPECT_TRUE(inputs->isEditable());
  inputs->setCurrentText("insert,template");
  emit inputs->activated(inputs->currentIndex());
  budget->setText("0.5");
  emit budget->editingFinished();
  waitForPlan();
  EXPECT_EQ(w_->document().controller().inputs, "insert,template");
  EXPECT_DOUBLE_EQ(w_->document().controller().template_budget_mm, 0.5);
  bool shown = false;
  for (std::size_t n = 1; n <= 12; ++n) {
    step(n);
    const StepRecord& r = w_->liveSteps().back();
    EXPECT_EQ(r.inputs[1], w_->liveSteps().front().inputs[1] - w_->liveSteps().front().dx_applied[1]);
    EXPECT_LE(std::abs(r.inputs[2] - (w_->liveSteps().front().inputs[2] - w_->liveSteps().front().dx_applied[2])),
              0.5 + 1e-9);
    shown = shown || (w_->liveValuesText().contains("active: ") && w_->liveValuesText().contains("template budget"));
    if (w_->lastSnapshot().stop != StopReason::kRunning) break;
  }
  EXPECT_TRUE(shown) << w_->liveValuesText().toStdString();
  // A bad subset typed into the combo is refused with the field named, the settings kept.
  inputs->setCurrentText("insert,elbow");
  emit inputs->activated(inputs->currentIndex());
  EXPECT_EQ(w_->document().controller().inputs, "insert,template");
}

}  // namespace
}  // namespace needlelab::ui
