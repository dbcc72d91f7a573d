// GUI tests: drive the real window offscreen (QT_QPA_PLATFORM=offscreen, set by ctest).
#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <gtest/gtest.h>

#include <QApplication>
#include <QFocusEvent>
#include <QChartView>
#include <QFormLayout>
#include <QScrollArea>
#include <QLineSeries>
#include <QCheckBox>
#include <QComboBox>
#include <QCursor>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QScrollBar>
#include <QWheelEvent>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QGraphicsPathItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsScene>
#include <QRegularExpression>
#include <QHeaderView>
#include <QImage>
#include <QPainterPath>
#include <QProcess>
#include <QPlainTextEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QSvgRenderer>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QUndoStack>
#include <iostream>

#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <QToolButton>
#include <QScreen>
#include <QTextBrowser>
#include <QTabBar>
#include <QTabWidget>
#include <nlohmann/json.hpp>
#include <QGraphicsPixmapItem>
#include <QLabel>
#include <QLabel>
#include <QLineEdit>
#include <QSlider>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QDoubleSpinBox>
#include <deque>

#include "background_job.h"
#include "calibrate_dialog.h"
#include "igtl/igtl_link.h"
#include "igtl_server_dialog.h"
#include <QSpinBox>
#include "control/registry.h"
#include "dialogs.h"
#include "document.h"
#include "io/phantom_file.h"
#include "io/session_file.h"
#include "export_service.h"
#include "field_words.h"
#include "io/numbers.h"
#include "help.h"
#include "main_window.h"
#include "session_controller.h"
#include "simulation_presenter.h"
#include "panels/charts_panel.h"
#include "panels/controller_panel.h"
#include "panels/phantom_editor.h"
#include "panels/pick_list.h"
#include "panels/robustness_panel.h"
#include "panels/study_panel.h"
#include "plot/legend.h"
#include "plot/plot.h"
#include "run_charts.h"
#include "panels/targets_panel.h"
#include "sim_worker.h"
#include "slice_view.h"
#include "support/nudge.h"
#include "wait_for.h"

namespace needlelab::ui {
namespace {

const QString kPhantom = NEEDLELAB_PHANTOM_DIR "/prostate.json";

/// Writes a file with these bytes (someone's file that an export must keep or replace).
void writeBytes(const QString& path, const QByteArray& bytes) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly)) << path.toStdString();
  ASSERT_EQ(f.write(bytes), bytes.size()) << path.toStdString();
}

/// The file's bytes; empty when it cannot be read.
/// Some pixel on a 7-px grid differs from the top-left one: not a blank image.
bool notBlank(const QImage& image) {
  for (int y = 0; y < image.height(); y += 7) {
    for (int x = 0; x < image.width(); x += 7) {
      if (image.pixel(x, y) != image.pixel(0, 0)) return true;
    }
  }
  return false;
}

QByteArray readBytes(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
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
  std::deque<double> numbers;  // askNumber answers; cancelled when empty
  bool askNumber(QWidget*, const QString&, const QString&, double, double, double, double* value) override {
    if (numbers.empty()) return false;
    *value = numbers.front();
    numbers.pop_front();
    return true;
  }
  std::deque<FigureOptions> figures;  // chooseFigure answers; the suggestion when empty
  int figures_asked = 0;
  bool chooseFigure(QWidget*, const QString&, FigureOptions* options) override {
    ++figures_asked;
    if (figures.empty()) return true;
    *options = figures.front();
    figures.pop_front();
    return true;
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
    ASSERT_TRUE(w_->sessions().loadPhantomFile(kPhantom, &err)) << err.toStdString();
    w_->resize(1400, 900);
    w_->show();
    shown_.start();
    ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().has_plan; }));
    w_->sliceView()->fitAll();
    QApplication::processEvents();
  }
  /// Left click on the slice view at a point given in mm, as a user's: not in the moment
  /// after the window was activated, when a click only activates it.
  void clickAtMm(double x, double y) {
    while (shown_.elapsed() < 320) QTest::qWait(10);
    SliceView* v = w_->sliceView();
    const QPoint p = v->mapFromScene(v->toScene(x, y));
    QTest::mouseClick(v->viewport(), Qt::LeftButton, {}, p);
  }
  /// Waits until the simulation has taken the document's current plan.
  void waitForPlan() {
    ASSERT_TRUE(waitFor([&] {
      return w_->simulation().lastSnapshot().has_plan && w_->simulation().lastSnapshot().settings == w_->document().controller() &&
             w_->simulation().lastSnapshot().task == w_->document().task();
    }));
  }
  /// Presses Step once and waits until the live run has `n_total` steps.
  void step(std::size_t n_total) {
    QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == n_total; }));
  }
  std::unique_ptr<MainWindow> w_;
  ScriptedDialogs* dialogs_ = nullptr;
  QElapsedTimer shown_;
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
  const auto& checks = w_->simulation().targetChecks();
  ASSERT_EQ(checks.size(), 12u);
  // Same insertion, stopped at other depths on the way: equal to the solver tolerance.
  EXPECT_NEAR(checks.at(9).y_entry_mm, w_->simulation().lastSnapshot().plan.y_entry_mm, 1e-6);  // target 9 is selected
  EXPECT_GT(checks.at(1).y_entry_mm, checks.at(9).y_entry_mm);  // deeper targets deflect more
  // The hole as on the device, in the table; no warnings for the paper's targets.
  QTableWidget* t = w_->targetsPanel()->table();
  int row9 = -1;
  for (int r = 0; r < t->rowCount(); ++r) {
    if (t->item(r, 0)->text() == "9") row9 = r;
  }
  ASSERT_GE(row9, 0);
  EXPECT_EQ(t->item(row9, 5)->text(), "row 0 \u22121.02 mm");
  EXPECT_EQ(t->item(row9, 6)->text(), "0.00");  // a free entry: no straight-insertion error
  EXPECT_EQ(t->item(row9, 7)->text(), "\u2013");
  EXPECT_TRUE(checks.at(9).warnings.empty());
}

TEST_F(MainWindowTest, TheEntryThroughTheNearestHoleIsChosenInTheTargetsDockAndUndone) {
  QComboBox* entry = w_->targetsPanel()->entryBox();
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->currentText(), "free");
  QTableWidget* t = w_->targetsPanel()->table();
  int row9 = -1;
  for (int r = 0; r < t->rowCount(); ++r) {
    if (t->item(r, 0)->text() == "9") row9 = r;
  }
  ASSERT_GE(row9, 0);
  ASSERT_TRUE(waitFor([&] { return t->item(row9, 4)->text() == "-1.02"; }));
  const double free_entry = w_->simulation().lastSnapshot().plan.y_entry_mm;  // target 9 is selected
  // Through the nearest hole: target 9's entry moves to row 0's centre, y = 0; the straight
  // insertion from there misses by the free entry's offset.
  entry->setCurrentIndex(entry->findText("through the nearest hole"));
  EXPECT_EQ(w_->phantom().planning.entry, EntryMode::kHole);
  ASSERT_TRUE(waitFor([&] {
    return w_->simulation().lastSnapshot().has_plan && w_->simulation().lastSnapshot().plan.entry == EntryMode::kHole &&
           w_->simulation().targetChecks().at(9).y_entry_mm == 0.0;
  }));
  EXPECT_EQ(w_->simulation().lastSnapshot().plan.y_entry_mm, 0.0);
  EXPECT_EQ(w_->simulation().lastSnapshot().initial_inputs[1], 0.0);
  EXPECT_NEAR(w_->simulation().lastSnapshot().plan.straight_error_mm, free_entry, 1e-12);
  EXPECT_EQ(t->item(row9, 4)->text(), "0.00");
  EXPECT_EQ(t->item(row9, 5)->text(), "row 0");
  EXPECT_EQ(t->item(row9, 6)->text(), "-1.02");
  // Undo restores the free entry, in the model, the table and the box.
  w_->undoStack()->undo();
  EXPECT_EQ(w_->phantom().planning.entry, EntryMode::kFree);
  EXPECT_EQ(entry->currentText(), "free");
  ASSERT_TRUE(waitFor([&] {
    return w_->simulation().lastSnapshot().has_plan && w_->simulation().lastSnapshot().plan.entry == EntryMode::kFree &&
           w_->simulation().targetChecks().at(9).y_entry_mm != 0.0;
  }));
  EXPECT_EQ(w_->simulation().lastSnapshot().plan.y_entry_mm, free_entry);
  EXPECT_EQ(t->item(row9, 4)->text(), "-1.02");
  EXPECT_EQ(t->item(row9, 6)->text(), "0.00");
}

TEST_F(MainWindowTest, TheTemplatesHolePitchAndReferenceRowAreEditedInThePhantomEditor) {
  auto* editor = w_->findChild<PhantomEditor*>();
  ASSERT_NE(editor, nullptr);
  QTableWidget* params = editor->parameterTable();
  auto rowOf = [&](const QString& label) {
    for (int r = 0; r < params->rowCount(); ++r) {
      if (params->verticalHeaderItem(r)->text().startsWith(label)) return r;
    }
    return -1;
  };
  const int pitch = rowOf("template hole pitch"), reference = rowOf("template row 0 y");
  ASSERT_GE(pitch, 0);
  ASSERT_GE(reference, 0);
  QTableWidget* t = w_->targetsPanel()->table();
  int row9 = -1;
  for (int r = 0; r < t->rowCount(); ++r) {
    if (t->item(r, 0)->text() == "9") row9 = r;
  }
  ASSERT_GE(row9, 0);
  ASSERT_TRUE(waitFor([&] { return t->item(row9, 5)->text() == "row 0 \u22121.02 mm"; }));
  params->item(pitch, 0)->setText("4");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.needle_template.hole_pitch_mm, 4.0);
  // Row 0 moved to y = 1: target 9's entry (y −1.02) is now nearest the row at −3 (one pitch below).
  params->item(reference, 0)->setText("1");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.needle_template.reference_row_y_mm, 1.0);
  EXPECT_TRUE(waitFor([&] { return t->item(row9, 5)->text().startsWith("row \u22121 "); }))
      << t->item(row9, 5)->text().toStdString();
  // Out of range: refused by name, the value in force shown again.
  params->item(pitch, 0)->setText("0.5");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.needle_template.hole_pitch_mm, 4.0);
  EXPECT_TRUE(w_->lastMessage().contains("template hole pitch must be ≥ 1 mm")) << w_->lastMessage().toStdString();
  EXPECT_EQ(params->item(pitch, 0)->text(), "4");
}

TEST_F(MainWindowTest, APlanNearAnOrganAtRiskIsWarnedInTheListOnTheSliceAndWhileSteering) {
  // A target in the urethra's way (the urethra is marked at_risk in the bundled phantom).
  Phantom p = w_->phantom();
  p.targets.push_back({40, "", 40.0, 9.0, 0.0, false});
  QString error;
  ASSERT_TRUE(w_->document().editPhantom(p, "add target 40", Document::kKeepSelection, &error))
      << error.toStdString();
  w_->document().selectTarget(40);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().has_plan && w_->simulation().lastSnapshot().plan.target.id == 40; }, 20000));
  ASSERT_TRUE(w_->simulation().targetChecks().contains(40));
  const TargetCheck c = w_->simulation().targetChecks().at(40);
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(warningText(c.warnings.front()).find("urethra"), std::string::npos) << warningText(c.warnings.front());
  QTableWidget* t = w_->targetsPanel()->table();
  bool listed = false;
  for (int r = 0; r < t->rowCount(); ++r) {
    if (t->item(r, 0)->text() == "40") listed = t->item(r, 7)->text().contains("urethra");
  }
  EXPECT_TRUE(listed);
  // The planned path's stretch near the urethra is highlighted on the slice.
  w_->simulation().renderFrame();
  const SimulationPresenter::NearOrgans near = w_->simulation().nearOrgans();
  ASSERT_FALSE(near.planned.empty());
  EXPECT_EQ(near.planned.front().first.organ, "urethra");
  // Steering there: the needle itself comes near it, and the live values say so.
  QTest::mouseClick(w_->runButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000));
  w_->simulation().renderFrame();
  EXPECT_FALSE(w_->simulation().nearOrgans().needle.empty());
  EXPECT_TRUE(w_->simulation().liveValuesText().contains("needle passes") || w_->simulation().liveValuesText().contains("needle enters"))
      << w_->simulation().liveValuesText().toStdString();
  // The margin is a setting: at 20 mm target 9's path (8.5 mm below the urethra) is warned
  // too, at 2 mm again not; the finished run stays as it is.
  const std::size_t steps = w_->simulation().liveSteps().size();
  ASSERT_TRUE(w_->simulation().targetChecks().contains(9));
  EXPECT_TRUE(w_->simulation().targetChecks().at(9).warnings.empty());
  w_->targetsPanel()->organMarginBox()->setValue(20.0);
  EXPECT_DOUBLE_EQ(w_->simulation().organMarginMm(), 20.0);
  EXPECT_TRUE(waitFor([&] { return !w_->simulation().targetChecks().at(9).warnings.empty(); }, 20000));
  w_->targetsPanel()->organMarginBox()->setValue(2.0);
  EXPECT_TRUE(waitFor([&] { return w_->simulation().targetChecks().at(9).warnings.empty(); }, 20000));
  EXPECT_EQ(w_->simulation().liveSteps().size(), steps);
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
  while (shown_.elapsed() < 320) QTest::qWait(10);
  QTest::mousePress(v->viewport(), Qt::LeftButton, {}, from);
  QMouseEvent move(QEvent::MouseMove, QPointF(to), v->viewport()->mapToGlobal(QPointF(to)), Qt::NoButton,
                   Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(v->viewport(), &move);
  QTest::mouseRelease(v->viewport(), Qt::LeftButton, {}, to);
  EXPECT_NEAR(w_->phantom().findTarget(9)->depth_mm, 60.0, 0.5);
  EXPECT_NEAR(w_->phantom().findTarget(9)->y_mm, -2.0, 0.3);
}

TEST_F(MainWindowTest, EditingMuInTheLayerTableChangesTheNeedle) {
  const double deflection = w_->simulation().lastSnapshot().plan.deflection_mm;
  const int gen = w_->simulation().lastSnapshot().generation;
  w_->layerTable()->item(4, 3)->setText("1600");  // prostate μ: 3200 → 1600 Pa
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[4].mu_pa, 1600.0);
  // The re-plan arrives after the snapshots already on their way (a slow build, ASan, shows
  // those first): wait for a newer generation whose plan has the softer prostate.
  EXPECT_TRUE(waitFor([&] {
    return w_->simulation().lastSnapshot().generation > gen &&
           std::abs(w_->simulation().lastSnapshot().plan.deflection_mm - deflection) > 0.05;
  })) << "deflection " << w_->simulation().lastSnapshot().plan.deflection_mm << " against " << deflection;
  w_->undoStack()->undo();
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[4].mu_pa, 3200.0);
  // An invalid edit is refused and the table shows the value in force.
  w_->layerTable()->item(2, 2)->setText("4");  // muscle end before its start
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].x_end_mm, 10.0);
  EXPECT_TRUE(w_->lastMessage().contains("muscle: end must be greater than start")) << w_->lastMessage().toStdString();
  EXPECT_EQ(w_->layerTable()->item(2, 2)->text(), "10");
}

/// The layer table's column of a field of layerFields().
int layerColumn(const char* key) {
  for (int c = 0; c < static_cast<int>(layerFields().size()); ++c) {
    if (std::string(layerFields()[c].key) == key) return c;
  }
  return -1;
}

// Issue 23: a refused value was said only in the status bar (cut, painted over by the
// coordinates, as a file path "layers[4].mu_pa") and stayed after a later valid edit.
TEST_F(MainWindowTest, ARefusedLayerValueIsSaidInWordsUnderTheTableUntilItsCellIsFixed) {
  w_->resize(1280, 800);
  auto* dock = w_->findChild<QDockWidget*>("phantom");
  ASSERT_NE(dock, nullptr);
  dock->raise();
  QApplication::processEvents();
  PhantomEditor* editor = w_->phantomEditor();
  QTableWidget* layers = w_->layerTable();
  auto* said = w_->findChild<QLabel*>("layer_refusals");
  ASSERT_NE(said, nullptr);
  const int mu = layerColumn("mu_pa"), alpha = layerColumn("alpha");
  ASSERT_GE(mu, 0);
  ASSERT_GE(alpha, 0);
  ASSERT_EQ(layers->item(4, 0)->text(), "prostate");
  ASSERT_EQ(layers->item(2, 0)->text(), "muscle");
  EXPECT_FALSE(said->isVisibleTo(w_.get()));
  const QBrush plain = layers->item(4, mu)->background();

  // Out of range: refused, the value in force shown, why said in words under the table.
  layers->item(4, mu)->setText("2e7");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[4].mu_pa, 3200.0);
  EXPECT_EQ(layers->item(4, mu)->text(), "3200");
  const QString text = editor->layerRefusalText();
  EXPECT_TRUE(text.contains("prostate: μ must be ≤ 1e7 Pa (got 2e7 Pa")) << text.toStdString();
  EXPECT_FALSE(text.contains("layers[") || text.contains("mu_pa")) << text.toStdString();
  EXPECT_EQ(said->text(), text);
  // Whole and in the window at 1280×800, beside the table; the cell marked with the reason.
  QApplication::processEvents();
  EXPECT_TRUE(said->isVisibleTo(w_.get()));
  EXPECT_TRUE(w_->rect().contains(QRect(said->mapTo(w_.get(), QPoint(0, 0)), said->size())))
      << said->mapTo(w_.get(), QPoint(0, 0)).y() << " + " << said->height();
  EXPECT_GE(said->height(), said->heightForWidth(said->width()));
  EXPECT_NE(layers->item(4, mu)->background(), plain);
  EXPECT_TRUE(layers->item(4, mu)->toolTip().contains("prostate: μ must be ≤ 1e7 Pa"));
  // The status bar says it in the same words.
  EXPECT_TRUE(w_->lastMessage().contains("prostate: μ must be ≤ 1e7 Pa")) << w_->lastMessage().toStdString();
  EXPECT_FALSE(w_->lastMessage().contains("layers[")) << w_->lastMessage().toStdString();

  // Not a number in another cell: a message of its own; the first stays.
  layers->item(2, alpha)->setText("abc");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].alpha, -1.0);
  EXPECT_TRUE(editor->layerRefusalText().contains("muscle: α must be a number (got 'abc')"))
      << editor->layerRefusalText().toStdString();
  EXPECT_TRUE(editor->layerRefusalText().contains("prostate: μ must be ≤ 1e7 Pa"));
  EXPECT_NE(layers->item(2, alpha)->background(), plain);

  // A valid edit of a third cell: taken, unmarked, and both refusals still stand.
  layers->item(1, mu)->setText("20");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[1].mu_pa, 20.0);
  EXPECT_EQ(layers->item(1, mu)->background(), plain);
  EXPECT_TRUE(editor->layerRefusalText().contains("prostate: μ must be ≤ 1e7 Pa"));
  EXPECT_TRUE(editor->layerRefusalText().contains("muscle: α must be a number"));
  EXPECT_NE(layers->item(4, mu)->background(), plain);
  EXPECT_TRUE(w_->lastMessage().isEmpty()) << w_->lastMessage().toStdString();  // no stale refusal there

  // The prostate's μ fixed: its message and mark go, the muscle's stay.
  layers->item(4, mu)->setText("4000");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[4].mu_pa, 4000.0);
  EXPECT_FALSE(editor->layerRefusalText().contains("prostate")) << editor->layerRefusalText().toStdString();
  EXPECT_TRUE(editor->layerRefusalText().contains("muscle: α must be a number"));
  EXPECT_EQ(layers->item(4, mu)->background(), plain);
  EXPECT_TRUE(layers->item(4, mu)->toolTip().isEmpty());
  EXPECT_NE(layers->item(2, alpha)->background(), plain);
  layers->item(2, alpha)->setText("2");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].alpha, 2.0);
  EXPECT_TRUE(editor->layerRefusalText().isEmpty()) << editor->layerRefusalText().toStdString();
  EXPECT_FALSE(said->isVisibleTo(w_.get()));
  EXPECT_EQ(layers->item(2, alpha)->background(), plain);
}

TEST_F(MainWindowTest, ARefusalGoesWhenOtherEditsMakeItUntrueOnUndoAndWithAnotherDocument) {
  PhantomEditor* editor = w_->phantomEditor();
  QTableWidget* layers = w_->layerTable();
  const int start = layerColumn("x_start_mm"), end = layerColumn("x_end_mm"), mu = layerColumn("mu_pa");
  // The muscle (5 to 10 mm) ending at 4 mm: refused, said by its names.
  layers->item(2, end)->setText("4");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].x_end_mm, 10.0);
  EXPECT_TRUE(editor->layerRefusalText().contains("muscle: end must be greater than start"))
      << editor->layerRefusalText().toStdString();
  // The fat ends at 3 mm: taken, and 4 mm is still no end for the muscle.
  layers->item(1, end)->setText("3");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[1].x_end_mm, 3.0);
  EXPECT_TRUE(editor->layerRefusalText().contains("muscle: end must be greater than start"));
  // The muscle starts at 3 mm: now 4 mm would be taken, the message no longer holds.
  layers->item(2, start)->setText("3");
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].x_start_mm, 3.0);
  EXPECT_TRUE(editor->layerRefusalText().isEmpty()) << editor->layerRefusalText().toStdString();

  // The parameter table likewise, under it.
  QTableWidget* params = editor->parameterTable();
  int pitch = -1;
  for (int r = 0; r < params->rowCount(); ++r) {
    if (params->verticalHeaderItem(r)->text().startsWith("template hole pitch")) pitch = r;
  }
  ASSERT_GE(pitch, 0);
  const QBrush plain = params->item(pitch, 0)->background();
  params->item(pitch, 0)->setText("0.5");
  EXPECT_TRUE(editor->parameterRefusalText().contains("template hole pitch must be ≥ 1 mm (got 0.5 mm"))
      << editor->parameterRefusalText().toStdString();
  EXPECT_FALSE(editor->parameterRefusalText().contains("hole_pitch_mm"));
  EXPECT_TRUE(editor->layerRefusalText().isEmpty());
  EXPECT_NE(params->item(pitch, 0)->background(), plain);
  EXPECT_TRUE(w_->findChild<QLabel*>("parameter_refusals")->isVisibleTo(w_.get()));

  // Undo (of the muscle's start): what was refused before is history.
  layers->item(4, mu)->setText("-1");
  EXPECT_TRUE(editor->layerRefusalText().contains("prostate: μ must be ≥ 0")) << editor->layerRefusalText().toStdString();
  w_->undoStack()->undo();
  EXPECT_DOUBLE_EQ(w_->phantom().scene.tissue.layers[2].x_start_mm, 5.0);
  EXPECT_TRUE(editor->layerRefusalText().isEmpty()) << editor->layerRefusalText().toStdString();
  EXPECT_TRUE(editor->parameterRefusalText().isEmpty());
  EXPECT_EQ(params->item(pitch, 0)->background(), plain);
  // Another document likewise.
  layers->item(4, mu)->setText("x");
  EXPECT_FALSE(editor->layerRefusalText().isEmpty());
  QString err;
  ASSERT_TRUE(w_->sessions().loadPhantomFile(kPhantom, &err)) << err.toStdString();
  EXPECT_TRUE(editor->layerRefusalText().isEmpty()) << editor->layerRefusalText().toStdString();
}

// Every ranged field of the scene's tables and every numeric controller setting: a value
// above its range is refused in the words of its editor, never by its path in files.
TEST(FieldWords, EveryRangedFieldIsRefusedByItsLabelAndUnit) {
  const Phantom prostate = loadPhantom(kPhantom.toStdString());
  int checked = 0;
  const auto check = [&](const std::string& path, const std::string& refusal, const QString& head,
                         const char* unit, const Phantom* phantom) {
    ASSERT_EQ(refusal.rfind(path + ": ", 0), 0u) << refusal;
    const QString words = refusalInWords(refusal, phantom);
    EXPECT_TRUE(words.startsWith(head + " must be ≤ ")) << path << ": " << words.toStdString();
    if (*unit) {
      EXPECT_TRUE(words.contains(QString(" %1 (got ").arg(unit))) << path << ": " << words.toStdString();
    }
    EXPECT_FALSE(words.contains(QString::fromStdString(path))) << words.toStdString();
    ++checked;
  };
  // Each field with a range, `record_of` the record it is a field of.
  const auto ranged = [&](const char* record, const auto& fields, auto record_of, const QString& subject) {
    for (const auto& f : fields) {
      if (!f.range) continue;
      Phantom p = prostate;
      auto& r = record_of(p);
      std::visit(
          [&](auto m) {
            using V = std::remove_cvref_t<decltype(r.*m)>;
            if constexpr (!std::is_same_v<V, std::string> && !std::is_same_v<V, bool>) {
              r.*m = static_cast<V>(f.range->max * 2 + 1);
            }
          },
          f.member);
      check(record + std::string(f.key), validateScene(p.scene), subject + f.label, f.unit, &p);
    }
  };
  ranged("layers[4].", layerFields(), [](Phantom& p) -> Layer& { return p.scene.tissue.layers[4]; }, "prostate: ");
  ranged("needle.", needleFields(), [](Phantom& p) -> NeedleParams& { return p.scene.needle; }, "");
  ranged("template.", templateFields(), [](Phantom& p) -> TemplateParams& { return p.scene.needle_template; }, "");
  ranged("bevel.", bevelFields(), [](Phantom& p) -> BevelParams& { return p.scene.bevel; }, "");
  ranged("solver.", solverFields(), [](Phantom& p) -> SolverParams& { return p.scene.solver; }, "");
  for (const SettingField& f : controllerSettingFields()) {
    if (f.min >= f.max) continue;  // no range (text, switches, the seed)
    ControllerSettings s;
    s.kind = "mech";  // a model: the minimum stretch is checked against its range
    std::string why;
    const std::string text = std::holds_alternative<Eigen::Vector3d ControllerSettings::*>(f.member)
                                 ? "0,0," + shortestDecimal(f.max * 2 + 1)
                                 : shortestDecimal(std::floor(f.max * 2 + 1));
    ASSERT_TRUE(setControllerField(s, f.key, text, why)) << f.key << ": " << why;
    check(std::string("controller.") + f.key, validateControllerSettings(s), f.label, f.unit, nullptr);
  }
  EXPECT_GE(checked, 30);
}

TEST_F(MainWindowTest, ARefusedSettingIsSaidInWordsUnderTheSettingsUntilItIsFixed) {
  w_->resize(1280, 800);
  QApplication::processEvents();
  ControllerPanel* panel = w_->controllerPanel();
  QLabel* said = panel->refusalLabel("regulation_bound_mm");
  ASSERT_NE(said, nullptr);
  auto* bound = qobject_cast<QLineEdit*>(panel->fieldEditor("regulation_bound_mm"));
  auto* overshoot = qobject_cast<QLineEdit*>(panel->fieldEditor("max_overshoot_mm"));
  auto* goal = qobject_cast<QDoubleSpinBox*>(panel->fieldEditor("goal_tolerance_mm"));
  auto* min_stretch = qobject_cast<QLineEdit*>(panel->fieldEditor("min_stretch"));
  ASSERT_TRUE(bound && overshoot && goal && min_stretch);
  const QString bound_tip = bound->toolTip();
  EXPECT_FALSE(said->isVisibleTo(w_.get()));

  // Out of range: refused, the value in force shown, said in words, the field marked.
  bound->setText("200");
  emit bound->editingFinished();
  EXPECT_DOUBLE_EQ(w_->document().controller().regulation_bound_mm, 0.5);
  EXPECT_EQ(bound->text(), "0.5");
  EXPECT_TRUE(panel->refusalText().contains("Lateral step bound must be ≤ 100 mm (got 200 mm)"))
      << panel->refusalText().toStdString();
  EXPECT_FALSE(panel->refusalText().contains("controller.") || panel->refusalText().contains("regulation_bound"));
  // Right under the field, whole, where the field is seen (the dock scrolls).
  EXPECT_TRUE(said->isVisibleTo(w_.get()));
  EXPECT_TRUE(said->text().contains("Lateral step bound must be ≤ 100 mm")) << said->text().toStdString();
  QApplication::processEvents();
  const int below = said->mapTo(panel, QPoint(0, 0)).y() - bound->mapTo(panel, QPoint(0, bound->height())).y();
  EXPECT_GE(below, 0);
  EXPECT_LT(below, 12);
  EXPECT_GE(said->height(), said->heightForWidth(said->width()));
  EXPECT_LE(said->mapTo(panel, QPoint(said->width(), 0)).x(), panel->width());
  EXPECT_FALSE(bound->styleSheet().isEmpty());
  EXPECT_TRUE(bound->toolTip().contains("Lateral step bound must be ≤ 100 mm"));
  EXPECT_TRUE(w_->lastMessage().contains("Lateral step bound must be ≤ 100 mm")) << w_->lastMessage().toStdString();

  // Not a number in another: its own message; the first stays.
  overshoot->setText("ten");
  emit overshoot->editingFinished();
  EXPECT_TRUE(panel->refusalText().contains("Overshoot limit must be a number (got 'ten')"))
      << panel->refusalText().toStdString();
  EXPECT_TRUE(panel->refusalLabel("max_overshoot_mm")->text().contains("Overshoot limit must be a number"));
  EXPECT_TRUE(panel->refusalText().contains("Lateral step bound"));

  // A valid edit of a third setting: taken; both refusals still stand.
  goal->setValue(0.3);
  EXPECT_DOUBLE_EQ(w_->document().controller().goal_tolerance_mm, 0.3);
  EXPECT_TRUE(goal->styleSheet().isEmpty());
  EXPECT_TRUE(panel->refusalText().contains("Lateral step bound"));
  EXPECT_TRUE(panel->refusalText().contains("Overshoot limit"));
  EXPECT_TRUE(w_->lastMessage().isEmpty()) << w_->lastMessage().toStdString();

  // The bound fixed: its message and mark go, the other stays.
  bound->setText("0.8");
  emit bound->editingFinished();
  EXPECT_DOUBLE_EQ(w_->document().controller().regulation_bound_mm, 0.8);
  EXPECT_FALSE(panel->refusalText().contains("Lateral step bound")) << panel->refusalText().toStdString();
  EXPECT_TRUE(panel->refusalText().contains("Overshoot limit"));
  EXPECT_TRUE(bound->styleSheet().isEmpty());
  EXPECT_EQ(bound->toolTip(), bound_tip);
  EXPECT_FALSE(overshoot->styleSheet().isEmpty());
  EXPECT_FALSE(said->isVisibleTo(w_.get()));
  overshoot->setText("12");
  emit overshoot->editingFinished();
  EXPECT_TRUE(panel->refusalText().isEmpty()) << panel->refusalText().toStdString();
  EXPECT_FALSE(panel->refusalLabel("max_overshoot_mm")->isVisibleTo(w_.get()));

  // A minimum stretch needs a model: refused for the data-driven controller, said by label ...
  ASSERT_EQ(w_->document().controller().kind, "data");
  min_stretch->setText("0.9");
  emit min_stretch->editingFinished();
  EXPECT_DOUBLE_EQ(w_->document().controller().min_stretch, 0.0);
  EXPECT_TRUE(panel->refusalText().contains("Minimum stretch needs a mechanics-based controller"))
      << panel->refusalText().toStdString();
  // ... and no longer so once the controller is mechanics-based: the message goes.
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  EXPECT_EQ(w_->document().controller().kind, "mech");
  EXPECT_TRUE(panel->refusalText().isEmpty()) << panel->refusalText().toStdString();
  // Undo clears what was refused before.
  bound->setText("-1");
  emit bound->editingFinished();
  EXPECT_TRUE(panel->refusalText().contains("Lateral step bound must be ≥ 1e-6 mm")) << panel->refusalText().toStdString();
  w_->undoStack()->undo();
  EXPECT_TRUE(panel->refusalText().isEmpty()) << panel->refusalText().toStdString();
}

TEST_F(MainWindowTest, BevelSteeringShowsTheBevelInTheLiveValuesAndNeverMovesTheBase) {
  // The drifting gland through the grid's holes: target 9 is carried toward +y, against the
  // bevel, so bevel steering must turn it (3 flips by the CLI's study) to reach it.
  QString err;
  ASSERT_TRUE(w_->sessions().loadPhantomFile(NEEDLELAB_PHANTOM_DIR "/scenarios/grid-drift.json", &err))
      << err.toStdString();
  w_->document().selectTarget(9);
  auto* inputs = qobject_cast<QComboBox*>(w_->controllerPanel()->fieldEditor("inputs"));
  ASSERT_NE(inputs, nullptr);
  ASSERT_GE(inputs->findText("insert,bevel"), 0);  // offered by the dock
  inputs->setCurrentText("insert,bevel");
  emit inputs->activated(inputs->currentIndex());
  waitForPlan();
  ASSERT_EQ(w_->document().controller().inputs, "insert,bevel");
  ASSERT_EQ(w_->simulation().lastSnapshot().plan.target.id, 9);
  QTest::mouseClick(w_->runButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000));
  w_->simulation().renderFrame();
  const std::vector<StepRecord>& steps = w_->simulation().liveSteps();
  ASSERT_FALSE(steps.empty());
  for (const StepRecord& r : steps) {
    EXPECT_EQ(r.inputs[1], w_->simulation().lastSnapshot().initial_inputs[1]);
    EXPECT_EQ(r.inputs[2], w_->simulation().lastSnapshot().initial_inputs[2]);
  }
  const StepRecord& last = steps.back();
  EXPECT_EQ(w_->simulation().lastSnapshot().stop, StopReason::kGoalReached);
  EXPECT_GT(last.bevel_flips, 0);
  const QString want = QString("bevel %1 · F %2 · %3 flips")
                           .arg(last.bevel_orientation > 0 ? "as the phantom" : "turned 180°")
                           .arg(last.bevel_fraction, 0, 'f', 2)
                           .arg(last.bevel_flips);
  EXPECT_TRUE(w_->simulation().liveValuesText().contains(want)) << w_->simulation().liveValuesText().toStdString();
  // Without the bevel input there is no bevel line (a new run: Step is enabled again once
  // the window has drawn it).
  inputs->setCurrentText("insert,base,template");
  emit inputs->activated(inputs->currentIndex());
  waitForPlan();
  ASSERT_TRUE(waitFor([&] { return w_->stepButton()->isEnabled(); }));
  step(1);
  EXPECT_FALSE(w_->simulation().liveValuesText().contains(" flips")) << w_->simulation().liveValuesText().toStdString();
}

TEST_F(MainWindowTest, APredictiveControllersPlannedTipsAreDottedAheadOfTheTip) {
  const int mpc = w_->controllerCombo()->findData("mpc");
  ASSERT_GE(mpc, 0) << "the dock offers the predictive controller";
  w_->controllerCombo()->setCurrentIndex(mpc);
  waitForPlan();
  ASSERT_EQ(w_->document().controller().kind, "mpc");
  step(1);
  step(2);
  w_->simulation().renderFrame();
  const StepRecord& r = w_->simulation().liveSteps().back();
  ASSERT_GT(r.predicted.count, 1);
  // The slice's dotted red path: from the tip the controller sees through each planned tip.
  const auto isPrediction = [](const QGraphicsPathItem* p) {
    return p && p->pen().style() == Qt::DotLine && p->pen().color() == QColor(214, 39, 40);
  };
  const QGraphicsPathItem* dotted = nullptr;
  for (QGraphicsItem* item : w_->sliceView()->scene()->items()) {
    auto* p = dynamic_cast<QGraphicsPathItem*>(item);
    if (isPrediction(p) && !p->path().isEmpty()) dotted = p;
  }
  ASSERT_NE(dotted, nullptr);
  const QPainterPath& path = dotted->path();
  ASSERT_EQ(path.elementCount(), 1 + r.predicted.count);
  const auto near = [](QPointF a, QPointF b) { return QLineF(a, b).length() < 1e-6; };
  EXPECT_TRUE(near(path.elementAt(0), w_->sliceView()->toScene(r.y[0], r.y[1])));
  const int last = r.predicted.count - 1;
  EXPECT_TRUE(near(path.elementAt(1 + last), w_->sliceView()->toScene(r.predicted.tips[last][0], r.predicted.tips[last][1])));
  // The planned tips go deeper, step by step.
  for (int k = 1; k < r.predicted.count; ++k) EXPECT_GT(r.predicted.tips[k][0], r.predicted.tips[k - 1][0]);
  // A resolved-rate controller plans nothing: no dotted path.
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  waitForPlan();
  step(1);
  w_->simulation().renderFrame();
  for (QGraphicsItem* item : w_->sliceView()->scene()->items()) {
    auto* p = dynamic_cast<QGraphicsPathItem*>(item);
    if (isPrediction(p)) {
      EXPECT_TRUE(p->path().isEmpty());
    }
  }
}

TEST_F(MainWindowTest, StepUpdatesChartsAndLiveValues) {
  for (int i = 0; i < 3; ++i) QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == 3; }));
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("tip0"), 4);  // start + 3 steps
  EXPECT_EQ(w_->charts().inputs().pointCount("base0"), 4);
  EXPECT_EQ(w_->charts().error().pointCount("error0"), 3);
  const QString live = w_->simulation().liveValuesText();
  EXPECT_TRUE(live.contains("step 3")) << live.toStdString();
  // The Jacobians moved out of the compact live values into their own
  // collapsible section.
  EXPECT_FALSE(live.contains("data-driven J (Broyden)"));
  const QString jac = w_->simulation().jacobiansText();
  EXPECT_TRUE(jac.contains("data-driven J (Broyden)")) << jac.toStdString();
  EXPECT_TRUE(jac.contains("mechanics J (nominal model)"));
  // Reset: back to the start, and the run is kept for overlaying.
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == 1; }));
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("tip0"), 4);  // the kept run
  EXPECT_EQ(w_->charts().tip().pointCount("tip1"), 2);  // the live one
}

// The controller panel's two collapsed sections: each button opens its own section (more
// widgets visible, the arrow down) and closes it again.
TEST_F(MainWindowTest, TheControllerPanelsCollapsedSectionsOpenAndClose) {
  QWidget* panel = w_->controllerPanel();
  auto visible = [&] {
    int n = 0;
    for (QWidget* c : panel->findChildren<QWidget*>()) n += c->isVisibleTo(panel) ? 1 : 0;
    return n;
  };
  for (const char* text : {"More settings", "Inputs, outputs and constraints"}) {
    QToolButton* button = nullptr;
    for (QToolButton* b : panel->findChildren<QToolButton*>()) {
      if (b->text() == text) button = b;
    }
    ASSERT_NE(button, nullptr) << text;
    const int closed = visible();
    EXPECT_EQ(button->arrowType(), Qt::RightArrow);
    button->setChecked(true);
    EXPECT_GT(visible(), closed) << text;
    EXPECT_EQ(button->arrowType(), Qt::DownArrow);
    button->setChecked(false);
    EXPECT_EQ(visible(), closed) << text;
    EXPECT_EQ(button->arrowType(), Qt::RightArrow);
  }
}

TEST_F(MainWindowTest, MechanicsBasedRunReachesTarget9) {
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  waitForPlan();
  EXPECT_EQ(w_->simulation().lastSnapshot().settings.kind, "mech");
  QTest::mouseClick(w_->runButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000));
  EXPECT_EQ(w_->simulation().lastSnapshot().stop, StopReason::kGoalReached);
  EXPECT_LE(w_->simulation().liveSteps().back().err_mm, 0.25);
}

TEST_F(MainWindowTest, SaveAndReopenGiveTheSameSession) {
  clickAtMm(45.0, 8.0);
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == 1; }));
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);  // keeps the run in the session
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  QTemporaryDir dir;
  const QString file = dir.filePath("s.nlsession");
  QString err;
  ASSERT_TRUE(w_->sessions().saveSessionTo(file, &err)) << err.toStdString();
  EXPECT_FALSE(w_->isWindowModified());
  MainWindow other;
  ASSERT_TRUE(other.sessions().openSession(file, &err)) << err.toStdString();
  EXPECT_EQ(other.sessions().session(), w_->sessions().session());
  EXPECT_EQ(other.sessions().session().runs.size(), 1u);
  // A run in progress is saved too.
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == 1; }));
  EXPECT_EQ(w_->sessions().session().runs.size(), 2u);
  EXPECT_EQ(other.selectedTarget(), w_->selectedTarget());
}

TEST_F(MainWindowTest, ACorruptSessionIsRefusedAndTheWorkIsKept) {
  clickAtMm(45.0, 8.0);
  const Session before = w_->sessions().session();
  QTemporaryDir dir;
  const QString file = dir.filePath("bad.nlsession");
  ASSERT_NO_FATAL_FAILURE(writeBytes(
      file, "{\"format\": \"needlelab-session\", \"version\": 1, \"phantom\": {\"needle\": "));
  QString err;
  EXPECT_FALSE(w_->sessions().openSession(file, &err));
  EXPECT_TRUE(err.contains(file)) << err.toStdString();
  EXPECT_TRUE(err.contains("syntax error")) << err.toStdString();
  EXPECT_EQ(w_->sessions().session(), before);
  EXPECT_TRUE(w_->isWindowModified());
}

TEST_F(MainWindowTest, ExportsChartsAndSliceThatReadBack) {
  QTest::mouseClick(w_->stepButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == 1; }));
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->exports().exportCharts(dir.path(), "c", {"png", "svg", "pdf"}, &err)) << err.toStdString();
  const QImage png(dir.filePath("c_tip.png"));
  ASSERT_FALSE(png.isNull());
  EXPECT_EQ(png.size(), QSize(900, 600));
  EXPECT_TRUE(notBlank(png));
  QSvgRenderer svg(dir.filePath("c_inputs.svg"));
  EXPECT_TRUE(svg.isValid());
  EXPECT_GT(QFileInfo(dir.filePath("c_error.pdf")).size(), 1000);
  ASSERT_TRUE(w_->exports().exportSlice(dir.filePath("slice.svg"), &err)) << err.toStdString();
  EXPECT_TRUE(QSvgRenderer(dir.filePath("slice.svg")).isValid());
  ASSERT_TRUE(w_->exports().exportSlice(dir.filePath("slice.png"), &err));
  EXPECT_FALSE(QImage(dir.filePath("slice.png")).isNull());
  ASSERT_TRUE(w_->exports().exportRunCsv(dir.filePath("run.csv"), &err));
  QFile csv(dir.filePath("run.csv"));
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  EXPECT_EQ(csv.readAll().count('\n'), 3);  // header, start, one step
  EXPECT_FALSE(w_->exports().exportCharts(dir.path(), "d", {"bmp"}, &err));
  EXPECT_TRUE(err.contains("unknown format")) << err.toStdString();
}

TEST_F(MainWindowTest, TheOpenIgtlinkServerStreamsTheLiveRunWithoutBlockingTheWindow) {
  using namespace std::chrono_literals;
  IgtlServerDialog* d = w_->igtlServerDialog();
  d->portBox()->setValue(0);
  ASSERT_TRUE(d->startServer()) << d->stateText().toStdString();
  EXPECT_TRUE(d->stateText().startsWith("listening on 127.0.0.1:")) << d->stateText().toStdString();
  std::string why;
  std::optional<igtlink::Connection> c = igtlink::connectLoopback(d->listeningPort(), 2s, why);
  ASSERT_TRUE(c) << why;
  ASSERT_TRUE(waitFor([&] { return d->stateText().startsWith("streaming to 127.0.0.1:"); }))
      << d->stateText().toStdString();
  step(1);
  // The client reads while the window runs its event loop (the stream is on another thread).
  bool targets = false, tip_after_step = false;
  const TipState after = w_->simulation().liveSteps().back().y_after;
  ASSERT_TRUE(waitFor([&] {
    while (c->readable(0ms)) {
      igtlink::Message m;
      if (c->receive(m, 1s, {1 << 20, {}}, why) != igtlink::Received::kOk) return false;
      targets = targets || m.device == "Targets";
      igtlink::Matrix4 t;
      if (m.device == "NeedleTip" && igtlink::unpackTransform(m, t, why)) {
        tip_after_step = std::abs(t[0][3] - after[0]) < 1e-3 && std::abs(t[1][3] - after[1]) < 1e-3;
      }
    }
    return targets && tip_after_step;
  })) << "targets " << targets << ", tip " << tip_after_step;
  // A client that reads nothing does not hold the window: it still steps.
  step(2);
  d->stopServer();
  EXPECT_EQ(d->stateText(), "stopped");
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
  // The axes span the data (a bug: attaching the first series was taken for a zoom, and the
  // plot stayed on 0–1 with every point outside it).
  EXPECT_FALSE(d->plot().isZoomed());
  EXPECT_LE(d->plot().xRange().x(), 30.62);
  EXPECT_GE(d->plot().xRange().y(), 69.02);
  EXPECT_LE(d->plot().yRange().x(), -4.55);
  EXPECT_GE(d->plot().yRange().y(), -1.0);
  EXPECT_LT(d->plot().yRange().y(), 1.0);
  QTest::mouseClick(d->applyButton(), Qt::LeftButton);
  EXPECT_NEAR(w_->phantom().scene.bevel.offset_mm, d->report()->parameters[0].value, 1e-12);
  EXPECT_EQ(w_->phantom().targets.size(), 12u);
  w_->undoStack()->undo();
  EXPECT_DOUBLE_EQ(w_->phantom().scene.bevel.offset_mm, -0.3);
  // A bad data file is refused with its message.
  d->setDataFile("/nonexistent.csv");
  EXPECT_FALSE(d->start());
  EXPECT_TRUE(d->message().contains("/nonexistent.csv")) << d->message().toStdString();
  // The loss, typed in its field as on the command line: a bad one is refused by name, a
  // robust one is the fit's.
  d->setDataFile(NEEDLELAB_PHANTOM_DIR "/measurements/paper_deflection.csv");
  auto* loss = d->findChild<QLineEdit*>("calibrate_loss");
  ASSERT_NE(loss, nullptr);
  loss->setText("huber:-1");
  EXPECT_FALSE(d->start());
  EXPECT_TRUE(d->message().contains("huber:-1")) << d->message().toStdString();
  loss->setText("cauchy:0.5");
  ASSERT_TRUE(d->start()) << d->message().toStdString();
  ASSERT_TRUE(waitFor([&] { return !d->running(); }, 60000));
  ASSERT_TRUE(d->report().has_value()) << d->message().toStdString();
  EXPECT_EQ(d->report()->loss, "cauchy:0.5");
}

TEST_F(MainWindowTest, TheStudyRunsInTheBackgroundAndFillsTheTable) {
  w_->studyPanel()->start();
  EXPECT_TRUE(w_->studyPanel()->running());
  ASSERT_TRUE(waitFor([&] { return !w_->studyPanel()->running() && !w_->studyPanel()->results().empty(); }, 120000));
  EXPECT_EQ(w_->studyPanel()->results().size(), 96u);
  EXPECT_EQ(w_->studyTable()->rowCount(), 12);
  // Columns named for what they hold: the third is the target's y (it said "Deflection").
  EXPECT_EQ(w_->studyTable()->horizontalHeaderItem(2)->text(), "Target y [mm]");
  EXPECT_EQ(w_->studyTable()->item(11, 2)->text(),
            QString::number(w_->phantom().findTarget(9)->y_mm, 'f', 2));
  w_->studyTable()->cellClicked(11, 0);  // the deepest target's runs
  EXPECT_EQ(w_->charts().tip().seriesCount(), 4 + 1);  // four controllers + desired path
  EXPECT_TRUE(w_->lastMessage().contains("target 9")) << w_->lastMessage().toStdString();
}

// Issue 23: a click on a study row's controller cell raises the Charts dock over the Study
// dock, charts that target's runs, selects the target (slice and targets table) and sets the
// controller dock to the row's task and that cell's controller.
TEST_F(MainWindowTest, AStudyRowClickShowsThatTargetsChartsTargetAndController) {
  StudyPanel* study = w_->studyPanel();
  study->setChoice("9", false, true, "data,mech-50");
  study->start();
  ASSERT_TRUE(waitFor([&] { return !study->running() && !study->results().empty(); }, 60000));
  ASSERT_EQ(study->results().size(), 2u);
  w_->document().selectTarget(8);
  ASSERT_EQ(w_->selectedTarget(), 8);
  ASSERT_EQ(w_->document().controller().kind, "data");
  auto* study_dock = w_->findChild<QDockWidget*>("study");
  auto* charts_dock = w_->findChild<QDockWidget*>("charts");
  ASSERT_NE(study_dock, nullptr);
  ASSERT_NE(charts_dock, nullptr);
  study_dock->show();
  study_dock->raise();
  QApplication::processEvents();
  // The tab bar of the docks tabified at the bottom: which one is in front.
  auto frontDock = [&]() -> QString {
    for (QTabBar* bar : w_->findChildren<QTabBar*>()) {
      if (bar->parent() != w_.get()) continue;  // the main window's dock tabs, not a panel's
      for (int i = 0; i < bar->count(); ++i) {
        if (bar->tabText(i) == "Charts") return bar->tabText(bar->currentIndex());
      }
    }
    return {};
  };
  ASSERT_EQ(frontDock(), "Study");
  QTableWidget* table = w_->studyTable();
  ASSERT_EQ(table->rowCount(), 1);
  int column = -1;  // mech-50's
  for (int c = 0; c < table->columnCount(); ++c) {
    if (table->horizontalHeaderItem(c)->text().startsWith("mech-50")) column = c;
  }
  ASSERT_GE(column, 3);
  const QRect cell = table->visualRect(table->model()->index(0, column));
  QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, cell.center());
  QApplication::processEvents();
  EXPECT_EQ(frontDock(), "Charts");
  EXPECT_EQ(w_->selectedTarget(), 9);
  EXPECT_EQ(w_->sliceView()->selectedTarget(), 9);
  QTableWidget* targets = w_->targetsPanel()->findChild<QTableWidget*>();
  ASSERT_NE(targets, nullptr);
  ASSERT_EQ(targets->selectionModel()->selectedRows().size(), 1);
  EXPECT_EQ(targets->item(targets->selectionModel()->selectedRows().front().row(), 0)->text(), "9");
  EXPECT_EQ(w_->document().task(), Task::kPointStabilization);
  EXPECT_EQ(w_->document().controller(), study->results()[1].settings);
  EXPECT_EQ(w_->controllerCombo()->currentData().toString(), "mech");
  // The charts: both runs of target 9 (and the plan once), whole, and they stay shown while
  // the new live run waits for its first step.
  for (int frame = 0; frame < 5; ++frame) {
    QTest::qWait(40);
    w_->simulation().renderFrame();
  }
  EXPECT_EQ(w_->charts().tip().seriesCount(), 2 + 1);
  EXPECT_EQ(w_->charts().tip().pointCount("tip1"), static_cast<int>(study->results()[1].history.size()) + 1);
  EXPECT_TRUE(w_->charts().tip().seriesLabel("tip1").contains(QString::fromUtf8("−50"))) << w_->charts().tip().seriesLabel("tip1").toStdString();
  EXPECT_TRUE(w_->charts().tip().title().contains("target 9")) << w_->charts().tip().title().toStdString();
  // Selecting the row from the keyboard (or selectRow) shows it too: the target's own column
  // keeps the controller.
  study_dock->raise();
  QApplication::processEvents();
  table->clearSelection();
  table->setCurrentCell(-1, -1);
  w_->document().selectTarget(8);
  // The table taking the focus makes its first cell current, selecting nothing: no row shown.
  const int edits = w_->document().undoStack()->count();
  QFocusEvent focus_in(QEvent::FocusIn, Qt::TabFocusReason);
  QApplication::sendEvent(table, &focus_in);
  QApplication::processEvents();
  EXPECT_EQ(frontDock(), "Study");
  EXPECT_EQ(w_->selectedTarget(), 8);
  EXPECT_EQ(w_->document().undoStack()->count(), edits);
  table->selectRow(0);
  QApplication::processEvents();
  EXPECT_EQ(frontDock(), "Charts");
  EXPECT_EQ(w_->selectedTarget(), 9);
  EXPECT_EQ(w_->document().controller(), study->results()[1].settings);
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
  EXPECT_EQ(w_->sessions().session().runs.front().controller.kind, "data");
}

// Issue 23, item 3: a prostate of μ = 0 was accepted silently and the runs made before it
// stayed overlaid with nothing to say they used another phantom. Now the layer's warning
// stands under the layers (and its cell is marked) until fixed; the kept run is marked in
// the legend and beside the charts, with how the phantom differed; undo clears both.
TEST_F(MainWindowTest, ALayerWithoutLoadIsWarnedAndRunsOfAnotherPhantomAreMarked) {
  step(1);
  step(2);
  w_->controllerCombo()->setCurrentIndex(w_->controllerCombo()->findData("mech"));
  waitForPlan();
  ASSERT_EQ(w_->document().keptRuns().size(), 1u);
  EXPECT_FALSE(w_->document().keptRuns().front().scene.has_value());
  auto* charts = w_->findChild<ChartsPanel*>();
  ASSERT_NE(charts, nullptr);
  EXPECT_TRUE(charts->note().isEmpty());
  EXPECT_TRUE(w_->phantomEditor()->warningText().isEmpty());
  ASSERT_EQ(w_->layerTable()->item(4, 0)->text(), "prostate");
  const QString mu_before = w_->layerTable()->item(4, 3)->text();
  w_->layerTable()->item(4, 3)->setText("0");  // prostate μ → 0 Pa
  waitForPlan();
  EXPECT_TRUE(w_->phantomEditor()->warningText().contains("prostate: μ = 0 Pa, the layer carries no load"))
      << w_->phantomEditor()->warningText().toStdString();
  EXPECT_TRUE(w_->findChild<QLabel*>("phantom_warnings")->isVisibleTo(w_.get()));
  ASSERT_TRUE(w_->document().keptRuns().front().scene.has_value());
  ASSERT_TRUE(waitFor([&] { return !charts->note().isEmpty(); }));
  EXPECT_TRUE(charts->note().contains("other phantom")) << charts->note().toStdString();
  EXPECT_TRUE(charts->noteDetails().contains("prostate: μ " + mu_before + " Pa (now 0 Pa)"))
      << charts->noteDetails().toStdString();
  // The kept run is the first series, the live one the second.
  EXPECT_TRUE(w_->charts().tip().seriesLabel("tip0").contains("other phantom"))
      << w_->charts().tip().seriesLabel("tip0").toStdString();
  EXPECT_FALSE(w_->charts().tip().seriesLabel("tip1").contains("other phantom"));
  // Saved and reopened, the run still knows its phantom.
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->sessions().saveSessionTo(dir.filePath("a.nlsession"), &err)) << err.toStdString();
  ASSERT_TRUE(w_->sessions().openSession(dir.filePath("a.nlsession"), &err)) << err.toStdString();
  ASSERT_EQ(w_->document().keptRuns().size(), 1u);
  ASSERT_TRUE(w_->document().keptRuns().front().scene.has_value());
  EXPECT_FALSE(w_->document().keptRuns().front().scene == w_->document().phantom().scene);
  // Fixed, both go.
  w_->layerTable()->item(4, 3)->setText(mu_before);
  waitForPlan();
  EXPECT_TRUE(w_->phantomEditor()->warningText().isEmpty());
  EXPECT_FALSE(w_->document().keptRuns().front().scene.has_value());
  EXPECT_TRUE(waitFor([&] { return charts->note().isEmpty(); }));
}

// Bug: changing the task, controller or a setting did not mark the session modified; the
// model modulus scale was lost on save and reopen.
TEST_F(MainWindowTest, ControllerChangesMarkTheSessionModifiedAndSurviveSaving) {
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->sessions().saveSessionTo(dir.filePath("a.nlsession"), &err)) << err.toStdString();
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
  ASSERT_TRUE(w_->sessions().saveSessionTo(dir.filePath("b.nlsession"), &err)) << err.toStdString();
  MainWindow other;
  ASSERT_TRUE(other.sessions().openSession(dir.filePath("b.nlsession"), &err)) << err.toStdString();
  EXPECT_EQ(other.document().controller(), w_->document().controller());
  EXPECT_DOUBLE_EQ(other.document().controller().model_modulus_scale, 1.25);
  EXPECT_DOUBLE_EQ(qobject_cast<QDoubleSpinBox*>(other.controllerPanel()->fieldEditor("model_modulus_scale"))->value(), 1.25);
}

// Bug: opening a session or phantom over unsaved changes did not ask first; quitting asks.
TEST_F(MainWindowTest, OpeningOrQuittingOverUnsavedChangesAsksFirst) {
  clickAtMm(45.0, 8.0);
  ASSERT_TRUE(w_->isWindowModified());
  const Session before = w_->sessions().session();
  // Cancel: nothing is opened, the work stays.
  dialogs_->save_answers = {Dialogs::Answer::kCancel};
  w_->action("open_session")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 1);
  EXPECT_EQ(dialogs_->opened, 0);
  EXPECT_EQ(w_->sessions().session(), before);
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

// The file dialog asks before replacing the name typed; the suffix added after it names
// another file, which must be asked about too.
TEST_F(MainWindowTest, AnExportAsksBeforeReplacingTheFileItsSuffixNames) {
  QTemporaryDir dir;
  ASSERT_NO_FATAL_FAILURE(writeBytes(dir.filePath("slice.png"), "not a picture"));
  dialogs_->save_files = {{dir.filePath("slice"), "PNG (*.png)"}};
  dialogs_->confirmations = {false};
  w_->action("export_slice")->trigger();
  EXPECT_EQ(dialogs_->confirmed, 1);
  EXPECT_EQ(readBytes(dir.filePath("slice.png")), QByteArray("not a picture"));
  dialogs_->save_files = {{dir.filePath("slice"), "PNG (*.png)"}};
  dialogs_->confirmations = {true};
  w_->action("export_slice")->trigger();
  EXPECT_EQ(dialogs_->confirmed, 2);
  EXPECT_FALSE(QImage(dir.filePath("slice.png")).isNull()) << w_->lastMessage().toStdString();
}

// Bug: chart export wrote fixed names into the folder and silently replaced earlier files.
TEST_F(MainWindowTest, ChartExportAsksBeforeReplacingFiles) {
  step(1);
  QTemporaryDir dir;
  auto readAll = [&](const QString& name) { return readBytes(dir.filePath(name)); };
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

// Bug (issue 23): Qt's legend put every entry on one row and elided the names to fit
// ("mechanics, true mo…" eight times, even from a 1600-px window), so two runs could read the
// same. Our legend flows the entries into rows, every name whole, in the window and in figures.
TEST(Legend, EveryNameIsWholeOnRowsThatFitTheWidth) {
  QVector<LegendEntry> entries;
  for (int i = 0; i < 8; ++i) {
    entries.append({QString::number(i), QString("mechanics, true model %1 %: template (kept run %2)").arg(10 * i).arg(i),
                    RunCharts::color(i), i % 2 ? SeriesStyle::kDashed : SeriesStyle::kSolid, false});
  }
  entries.append({"long", QString("a name longer than any row: ").repeated(8), Qt::black, SeriesStyle::kMarkers, false});
  QFont font;
  font.setPixelSize(16);
  const QFontMetricsF fm(font);
  for (const double width : {300.0, 700.0, 1400.0}) {
    const LegendLayout layout = layoutLegend(entries, font, width);
    ASSERT_EQ(layout.boxes.size(), entries.size());
    double bottom = 0.0;
    for (int i = 0; i < layout.boxes.size(); ++i) {
      const QRectF& box = layout.boxes[i];
      EXPECT_GE(box.left(), -1e-9) << i << " at " << width;
      EXPECT_LE(box.right(), width + 1e-9) << i << " at " << width;
      for (int j = 0; j < i; ++j) EXPECT_FALSE(box.intersects(layout.boxes[j])) << i << " and " << j << " at " << width;
      // The whole name fits its box: on one line, or wrapped at spaces within it.
      const QRectF text_room(0, 0, box.width() - 2.15 * fm.height() + 1.0, 1e6);
      const QRectF text = fm.boundingRect(text_room, Qt::TextWordWrap, entries[i].label);
      EXPECT_LE(text.height(), box.height() + 1e-6) << i << " at " << width;
      bottom = std::max(bottom, box.bottom());
    }
    EXPECT_NEAR(layout.height, bottom, 1e-9);
    // Rows in a wide legend: the eight run entries (about 390 px each) never share a row
    // with more than what fits.
    if (width == 1400.0) {
      EXPECT_GE(layout.boxes[3].top(), layout.boxes[0].bottom());
    }
  }
}

TEST_F(MainWindowTest, TheLiveLegendShowsEveryNameWholeAt1280x800) {
  w_->resize(1280, 800);
  step(1);
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  step(1);
  w_->simulation().renderFrame();
  QApplication::processEvents();
  Plot& inputs = w_->charts().inputs();
  const QStringList labels = inputs.legendLabels();
  ASSERT_EQ(labels.size(), 4);  // base and template of the kept run and the live one
  EXPECT_EQ(labels.size(), QSet<QString>(labels.begin(), labels.end()).size()) << labels.join(" | ").toStdString();
  EXPECT_EQ(labels[0], inputs.seriesLabel("base0"));
  auto* legend = inputs.widget()->findChild<LegendWidget*>();
  ASSERT_NE(legend, nullptr);
  EXPECT_TRUE(legend->isVisibleTo(inputs.widget()));
  for (const QString& l : labels) EXPECT_FALSE(l.contains(QChar(0x2026))) << l.toStdString();  // no "…"
  const LegendLayout layout = layoutLegend(legend->entries(), legend->font(), legend->width() - 4.0);
  for (const QRectF& box : layout.boxes) EXPECT_LE(box.right(), legend->width()) << box.right();
  // The planned path: one entry, in the slice view's colour, whatever the run's colour.
  Plot& tip = w_->charts().tip();
  const QStringList tip_labels = tip.legendLabels();
  EXPECT_EQ(tip_labels.count("planned path"), 1) << tip_labels.join(" | ").toStdString();
  EXPECT_EQ(tip.seriesColor("desired1"), RunCharts::kPlannedPathColor);
  // A click on an entry hides its series, as Qt's legend did.
  const QPointF first = layout.boxes[0].center() + QPointF(2, 2);
  QTest::mouseClick(legend, Qt::LeftButton, {}, first.toPoint());
  EXPECT_FALSE(inputs.seriesVisible("base0"));
  QTest::mouseClick(legend, Qt::LeftButton, {}, first.toPoint());
  EXPECT_TRUE(inputs.seriesVisible("base0"));
}

// Bug (issue 23): exported charts were always 900 × 600 pixels with the window's fonts, and a
// typed extension lost to the filter ("chartsP.pdf" made four PNGs named chartsP.pdf_*.png).
TEST_F(MainWindowTest, ChartsExportAsAFigureOfTheSizeDpiAndTypeAskedFor) {
  step(1);
  step(2);
  QTemporaryDir dir;
  FigureOptions figure;
  figure.unit = FigureOptions::Unit::kMillimetres;
  figure.size = {180.0, 120.0};
  figure.dpi = 300.0;
  figure.font_pt = 8.0;
  dialogs_->figures = {figure};
  // The window's chart as it was before the export, to compare after it.
  w_->simulation().renderFrame();
  const QImage window_before = w_->charts().tip().widget()->grab().toImage();
  dialogs_->save_files = {{dir.filePath("paper.png"), "PNG (*.png)"}};
  w_->action("export_charts")->trigger();
  EXPECT_EQ(dialogs_->figures_asked, 1);
  const QImage png(dir.filePath("paper_tip.png"));
  ASSERT_FALSE(png.isNull()) << w_->lastMessage().toStdString();
  EXPECT_NEAR(png.width(), 180 / 25.4 * 300, 2.0);
  EXPECT_NEAR(png.height(), 120 / 25.4 * 300, 2.0);
  EXPECT_NEAR(png.dotsPerMeterX(), 300 / 0.0254, 1.0);
  // The chart fills the figure (it was once drawn in the window's size in the top left):
  // ink in the right and lower parts too, and the legend's row at the bottom.
  const auto inked = [](const QImage& image, QRectF share) {
    const QRect r(int(share.left() * image.width()), int(share.top() * image.height()),
                  int(share.width() * image.width()), int(share.height() * image.height()));
    int dark = 0;
    for (int y = r.top(); y < r.bottom(); y += 2) {
      for (int x = r.left(); x < r.right(); x += 2) dark += qGray(image.pixel(x, y)) < 160;
    }
    return dark;
  };
  EXPECT_GT(inked(png, QRectF(0.6, 0.3, 0.4, 0.4)), 20);   // the plot area's right part
  EXPECT_GT(inked(png, QRectF(0.1, 0.93, 0.8, 0.07)), 20);  // the legend under it
  // A figure of fewer pixels than units (96 DPI): drawn scaled down, not cut.
  FigureOptions screen;
  screen.dpi = 96.0;
  QString export_error;
  ASSERT_TRUE(w_->charts().inputs().exportFigure(dir.filePath("screen.png"), screen, &export_error))
      << export_error.toStdString();
  const QImage small(dir.filePath("screen.png"));
  EXPECT_EQ(small.size(), QSize(900, 600));
  EXPECT_GT(inked(small, QRectF(0.6, 0.3, 0.4, 0.4)), 5);
  EXPECT_GT(inked(small, QRectF(0.1, 0.93, 0.8, 0.07)), 5);
  // Its title is centred over the figure (drawn at full scale, the centre was at 3/4).
  const auto titleCentre = [](const QImage& image) {
    int lo = image.width(), hi = -1;
    for (int y = 0; y < image.height() / 25; ++y) {  // the title's row, right of the top tick label
      for (int x = image.width() / 10; x < image.width(); ++x) {
        if (qGray(image.pixel(x, y)) < 160) lo = std::min(lo, x), hi = std::max(hi, x);
      }
    }
    return hi < 0 ? -1.0 : 0.5 * (lo + hi) / image.width();
  };
  EXPECT_NEAR(titleCentre(small), 0.5, 0.08);
  EXPECT_NEAR(titleCentre(png), 0.5, 0.08);
  // The window's chart is as it was (fonts, margins, geometry, background put back), and a
  // hidden series is left out of a figure's legend.
  const QImage window_after = w_->charts().tip().widget()->grab().toImage();
  EXPECT_EQ(window_after, window_before);
  Plot& inputs = w_->charts().inputs();
  inputs.clickLegend("template0");
  ASSERT_TRUE(inputs.exportFigure(dir.filePath("hidden.svg"), figure, &export_error)) << export_error.toStdString();
  EXPECT_FALSE(readBytes(dir.filePath("hidden.svg")).contains(inputs.seriesLabel("template0").toUtf8()));
  EXPECT_TRUE(readBytes(dir.filePath("hidden.svg")).contains(inputs.seriesLabel("base0").toUtf8()));
  inputs.clickLegend("template0");
  // The next export suggests the figure chosen last.
  FigureOptions other = figure;
  other.dpi = 600.0;
  dialogs_->figures = {other};
  dialogs_->save_files = {{dir.filePath("again.svg"), "SVG (*.svg)"}};
  w_->action("export_charts")->trigger();
  EXPECT_EQ(w_->exports().chartFigure().dpi, 600.0);
  // A typed .pdf with the PNG filter chosen: PDFs, and no PNG named paperP.pdf_*.png.
  dialogs_->save_files = {{dir.filePath("paperP.pdf"), "PNG (*.png)"}};
  w_->action("export_charts")->trigger();
  EXPECT_TRUE(QFileInfo::exists(dir.filePath("paperP_tip.pdf"))) << w_->lastMessage().toStdString();
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("paperP.pdf_tip.png")));
  EXPECT_EQ(withFilterSuffix("c.pdf", "PNG (*.png)", "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)"), "c.pdf");
  EXPECT_EQ(withFilterSuffix("c.tar", "PNG (*.png)", "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)"), "c.tar.png");
  // A legend that would leave the chart no room is refused with what to change.
  FigureOptions tiny = figure;
  tiny.size = {40.0, 25.0};
  tiny.font_pt = 14.0;
  QString err;
  EXPECT_FALSE(w_->charts().tip().exportFigure(dir.filePath("tiny.png"), tiny, &err));
  EXPECT_TRUE(err.contains("make the figure taller")) << err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("tiny.png")));
  // Sizes as typed.
  FigureOptions parsed;
  ASSERT_TRUE(parseFigureSize("7x5in", &parsed, &err));
  EXPECT_EQ(parsed.unit, FigureOptions::Unit::kMillimetres);
  EXPECT_NEAR(parsed.size.width(), 177.8, 1e-9);
  ASSERT_TRUE(parseFigureSize("900 x 600", &parsed, &err));
  EXPECT_EQ(parsed.unit, FigureOptions::Unit::kPixels);
  EXPECT_FALSE(parseFigureSize("900", &parsed, &err));
  parsed.dpi = 96;
  EXPECT_EQ(parsed.pngPixels(), QSize(900, 600));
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

// A refill of the target table fits the columns once (to every row), and is not taken for an
// edit (no rename from the refill's own cell changes); edits still work.
TEST_F(MainWindowTest, AFullTargetTableStillFitsItsColumnsAndEditsStillWork) {
  Phantom p = w_->phantom();
  p.targets.clear();
  // 900 rows: Qt fits columns to at most resizeContentsPrecision() (1000) rows, all of these.
  for (int i = 0; i < 900; ++i) p.targets.push_back(Target{i + 1, "", 30.0 + 0.01 * i, -1.0, 0.0, false});
  p.targets[450].name = "a long name that must fit its column";  // neither selected nor shown
  QTemporaryDir dir;
  savePhantom(p, dir.filePath("many.json").toStdString());
  QString err;
  ASSERT_TRUE(w_->sessions().loadPhantomFile(dir.filePath("many.json"), &err)) << err.toStdString();
  QTableWidget* table = w_->targetsPanel()->table();
  ASSERT_EQ(table->rowCount(), 900);
  EXPECT_EQ(table->horizontalHeader()->sectionResizeMode(0), QHeaderView::ResizeToContents);
  EXPECT_GE(table->columnWidth(1), table->fontMetrics().horizontalAdvance("a long name that must fit its column"));
  EXPECT_EQ(w_->undoStack()->count(), 0);  // the refill was no edit
  table->item(0, 1)->setText("first");
  EXPECT_EQ(w_->phantom().findTarget(1)->name, "first");
}

// Bug: the tests wrote into the user's real settings.
TEST_F(MainWindowTest, TheTestsKeepToTheirOwnSettings) {
  const QString own = qEnvironmentVariable("NEEDLELAB_TEST_SETTINGS_DIR");
  ASSERT_FALSE(own.isEmpty());
  EXPECT_TRUE(QSettings().fileName().startsWith(own)) << QSettings().fileName().toStdString();
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->sessions().saveSessionTo(dir.filePath("recent.nlsession"), &err));
  QSettings in_own(own + "/NeedleLab/NeedleLab.ini", QSettings::IniFormat);
  EXPECT_TRUE(in_own.value("recentFiles").toStringList().contains(QFileInfo(dir.filePath("recent.nlsession")).absoluteFilePath()));
}

// Bug: Return in an editable list (the sensor) fires activated and then editingFinished; the
// first commit was refused and put the value in force back, the second committed that and
// erased the refusal, so the window said nothing.
TEST_F(MainWindowTest, AListsRefusalStaysWhenReturnCommitsItTwice) {
  auto* sensor = qobject_cast<QComboBox*>(w_->controllerPanel()->fieldEditor("sensor"));
  ASSERT_NE(sensor, nullptr);
  ASSERT_EQ(w_->document().controller().sensor, "ideal");
  sensor->setCurrentText("gaussian:abc");
  emit sensor->activated(sensor->currentIndex());
  EXPECT_EQ(sensor->currentText(), "ideal");  // the value in force, back in the editor
  emit sensor->lineEdit()->editingFinished();
  EXPECT_EQ(w_->document().controller().sensor, "ideal");
  QStringList notes;
  for (const QLabel* l : w_->controllerPanel()->findChildren<QLabel*>()) {
    if (l->isVisibleTo(w_->controllerPanel()) && l->text().startsWith("✖")) notes << l->text();
  }
  ASSERT_EQ(notes.size(), 1) << notes.join(" | ").toStdString();
  EXPECT_TRUE(notes[0].contains("'gaussian:abc'")) << notes[0].toStdString();
  // A real change still takes the refusal with it.
  sensor->setCurrentText("gaussian:0.5");
  emit sensor->activated(sensor->currentIndex());
  EXPECT_EQ(w_->document().controller().sensor, "gaussian:0.5");
  for (const QLabel* l : w_->controllerPanel()->findChildren<QLabel*>()) {
    EXPECT_FALSE(l->isVisibleTo(w_->controllerPanel()) && l->text().startsWith("✖")) << l->text().toStdString();
  }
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
  EXPECT_EQ(w_->simulation().lastSnapshot().settings.sensor, "gaussian:0.5");
  EXPECT_EQ(w_->simulation().lastSnapshot().settings.filter, "kalman");
  step(1);
  step(2);
  step(3);
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("measured0"), 3);
  EXPECT_EQ(w_->charts().tip().pointCount("estimate0"), 4);
  const StepRecord& last = w_->simulation().liveSteps().back();
  EXPECT_NE(last.y_meas, last.y_after);
  EXPECT_GT(last.filter_covariance(1, 1), 0.0);
  // The ideal sensor shows no such series.
  sensor->setCurrentText("ideal");
  emit sensor->activated(sensor->currentIndex());
  waitForPlan();
  step(1);
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->charts().tip().pointCount("measured1"), -1);
}

TEST_F(MainWindowTest, TheRobustnessTabRunsACampaignInTheBackground) {
  RobustnessPanel* lab = w_->robustnessPanel();
  lab->samplesField()->setValue(3);
  lab->targetsField()->setText("9");
  lab->controllersField()->setText("none,mech-50");
  lab->variationField()->setText("mu:prostate:0.3");
  lab->sensorField()->setText("ultrasound:1.2:0.1");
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
  EXPECT_TRUE(lab->variationField()->problem().contains("no layer named 'liver'")) << lab->variationField()->problem().toStdString();
  // So is an unknown controller typed in the other field, beside the list.
  lab->variationField()->setText("mu:0.3");
  lab->controllersField()->setText("none,mech-5O");
  EXPECT_EQ(lab->controllersField()->otherField()->text(), "mech-5O");
  EXPECT_FALSE(lab->start());
  EXPECT_TRUE(lab->controllersField()->problem().contains("mech-5O")) << lab->controllersField()->problem().toStdString();
}

// Issue 23: the Robustness tab shows a target's pass-distance histogram as well as the box
// plots, and exports the plot shown, once there is a campaign to show.
TEST_F(MainWindowTest, TheRobustnessTabShowsHistogramsAndExportsThePlotShown) {
  RobustnessPanel* lab = w_->robustnessPanel();
  QTemporaryDir dir;
  // Nothing to export before a campaign: the button is off and asks nothing.
  EXPECT_FALSE(lab->exportButton()->isEnabled());
  dialogs_->save_files.push_back({dir.filePath("early.png"), "PNG (*.png)"});
  EXPECT_FALSE(lab->exportPlot());
  EXPECT_EQ(dialogs_->save_files.size(), 1u);
  dialogs_->save_files.clear();

  const int samples = 4;
  lab->samplesField()->setValue(samples);
  lab->targetsField()->setText("9");
  lab->tasksField()->setCurrentIndex(lab->tasksField()->findData("point"));
  lab->controllersField()->setText("none,mech-50");
  ASSERT_TRUE(lab->start());
  EXPECT_FALSE(lab->exportButton()->isEnabled());
  ASSERT_TRUE(waitFor([&] { return !lab->running() && !lab->result().rows.empty(); }, 120000));
  ASSERT_EQ(lab->result().rows.size(), 2u * samples);
  EXPECT_TRUE(lab->exportButton()->isEnabled());
  // The plot offers the campaign's task and targets only.
  ASSERT_EQ(lab->taskField()->count(), 1);
  EXPECT_EQ(lab->taskField()->currentData().toString(), "point");
  ASSERT_EQ(lab->histogramTargetField()->count(), 1);
  EXPECT_EQ(lab->histogramTargetField()->currentData().toInt(), 9);

  // The histogram: one series per controller, each counting that controller's sample runs
  // (a step line: every bin's count twice, zeros at the ends).
  lab->viewField()->setCurrentIndex(lab->viewField()->findData(static_cast<int>(RobustnessPanel::View::kHistogram)));
  EXPECT_TRUE(lab->histogramTargetField()->isVisibleTo(lab));
  EXPECT_TRUE(lab->plot().title().contains("target 9")) << lab->plot().title().toStdString();
  EXPECT_EQ(lab->plot().seriesCount(), 2);
  auto* view = lab->plot().widget()->findChild<QChartView*>();
  ASSERT_NE(view, nullptr);
  QMap<QString, double> counted;
  for (QAbstractSeries* a : view->chart()->series()) {
    auto* s = qobject_cast<QXYSeries*>(a);
    ASSERT_NE(s, nullptr);
    for (const QPointF& p : s->points()) counted[s->name()] += p.y() / 2.0;
  }
  EXPECT_EQ(counted.keys(), QStringList({"mech-50", "none"}));
  EXPECT_DOUBLE_EQ(counted.value("none"), samples);
  EXPECT_DOUBLE_EQ(counted.value("mech-50"), samples);

  // Export: the button asks for a file; PNG at 900×600 and an SVG that parses.
  FigureOptions screen_sized;  // 900 × 600 px at 96 DPI
  dialogs_->figures = {screen_sized};
  dialogs_->save_files.push_back({dir.filePath("hist.png"), "PNG (*.png)"});
  QTest::mouseClick(lab->exportButton(), Qt::LeftButton);
  const QImage png(dir.filePath("hist.png"));
  ASSERT_FALSE(png.isNull());
  EXPECT_EQ(png.size(), QSize(900, 600));
  EXPECT_TRUE(notBlank(png));
  EXPECT_TRUE(w_->lastMessage().contains("hist.png")) << w_->lastMessage().toStdString();
  dialogs_->save_files.push_back({dir.filePath("hist.svg"), "SVG (*.svg)"});
  ASSERT_TRUE(lab->exportPlot());
  EXPECT_TRUE(QSvgRenderer(dir.filePath("hist.svg")).isValid());
  EXPECT_TRUE(readBytes(dir.filePath("hist.svg")).contains("Pass distance, target 9"));
  // The box plots again, exported as PDF.
  lab->viewField()->setCurrentIndex(lab->viewField()->findData(static_cast<int>(RobustnessPanel::View::kBoxes)));
  EXPECT_EQ(lab->plot().seriesCount(), 2 * 4);
  dialogs_->save_files.push_back({dir.filePath("boxes.pdf"), "PDF (*.pdf)"});
  ASSERT_TRUE(lab->exportPlot());
  EXPECT_TRUE(readBytes(dir.filePath("boxes.pdf")).startsWith("%PDF"));
  // A file that cannot be written is a warning naming it.
  dialogs_->save_files.push_back({dir.filePath("no/such/dir/x.png"), "PNG (*.png)"});
  EXPECT_FALSE(lab->exportPlot());
  EXPECT_EQ(dialogs_->warnings, 1);
  EXPECT_TRUE(dialogs_->last_warning.contains("x.png")) << dialogs_->last_warning.toStdString();
}

// Issue 23: at 1280×800 the Study dock is about 265 px high (seen under Xvfb); the Robustness
// tab's Run button and every field show in it without scrolling.
TEST_F(MainWindowTest, TheRobustnessTabsControlsShowInAShortDock) {
  RobustnessPanel* lab = w_->robustnessPanel();
  auto* dock = w_->findChild<QDockWidget*>("study");
  ASSERT_NE(dock, nullptr);
  dock->show();
  dock->raise();
  auto* tabs = dock->findChild<QTabWidget*>();
  ASSERT_NE(tabs, nullptr);
  tabs->setCurrentWidget(lab);
  w_->resize(1280, 760);
  w_->resizeDocks({dock}, {265}, Qt::Vertical);
  QApplication::processEvents();
  auto* area = qobject_cast<QScrollArea*>(dock->widget());
  ASSERT_NE(area, nullptr);
  QWidget* viewport = area->viewport();
  ASSERT_LE(dock->height(), 280);
  QList<QWidget*> controls;
  for (QPushButton* b : lab->findChildren<QPushButton*>()) {
    if (b->text() == "Run campaign" || b->text() == "Cancel") controls << b;
  }
  ASSERT_EQ(controls.size(), 2);
  for (QLabel* l : lab->findChildren<QLabel*>()) {
    if (l->buddy()) controls << l << l->buddy();
  }
  for (QFormLayout* f : lab->findChildren<QFormLayout*>()) {  // a form's rows, where there is one
    for (int r = 0; r < f->rowCount(); ++r) {
      if (QLayoutItem* i = f->itemAt(r, QFormLayout::FieldRole); i && i->widget()) controls << i->widget();
    }
  }
  EXPECT_GE(controls.size(), 2 + 2 * 10);  // the buttons, ten fields and their labels
  for (QWidget* c : controls) {
    const QRect r(c->mapTo(viewport, QPoint(0, 0)), c->size());
    EXPECT_TRUE(viewport->rect().contains(r))
        << c->metaObject()->className() << " " << c->objectName().toStdString() << " at y " << r.top()
        << "–" << r.bottom() << ", viewport height " << viewport->height();
  }
}

/// The page content streams of a PDF that QPdfWriter wrote (Flate-compressed), decoded;
/// empty if one cannot be found or decoded.
QList<QByteArray> pdfPageContents(const QByteArray& pdf) {
  QList<QByteArray> out;
  const QRegularExpression contents(R"(/Contents (\d+) 0 R)");
  for (auto it = contents.globalMatch(QString::fromLatin1(pdf)); it.hasNext();) {
    const QByteArray head = "\n" + it.next().captured(1).toLatin1() + " 0 obj";
    const qsizetype at = pdf.indexOf(head);
    const qsizetype begin = at < 0 ? -1 : pdf.indexOf("stream\n", at);
    const qsizetype end = begin < 0 ? -1 : pdf.indexOf("\nendstream", begin);
    if (end < 0 || !pdf.mid(at, begin - at).contains("/FlateDecode")) return {};
    // qUncompress wants the size ahead of the zlib data (a hint: it grows its buffer).
    const QByteArray data = pdf.mid(begin + 7, end - begin - 7);
    const quint32 hint = static_cast<quint32>(data.size()) * 8;
    QByteArray z(4, '\0');
    for (int k = 0; k < 4; ++k) z[k] = static_cast<char>((hint >> (24 - 8 * k)) & 0xff);
    z += data;
    const QByteArray page = qUncompress(z);
    if (page.isEmpty()) return {};
    out << page;
  }
  return out;
}

/// The closepath operators ("h") of a content stream that come when there is no current
/// point (no "m" or "re" since the last painting operator): poppler's "No current point in
/// closepath". Strings are skipped (a glyph's code could read "h").
int closepathsWithoutPoint(const QByteArray& content) {
  QString text = QString::fromLatin1(content);
  text.replace(QRegularExpression(R"(\((?:\\.|[^\\)])*\))"), " ");   // literal strings
  text.replace(QRegularExpression(R"(<(?!<)[0-9A-Fa-f\s]*>)"), " ");  // hex strings
  bool point = false;
  int bad = 0;
  for (const QString& tok : text.split(QRegularExpression(R"([\s\[\]]+)"), Qt::SkipEmptyParts)) {
    if (tok == "m" || tok == "re") {
      point = true;
    } else if (QStringList{"S", "s", "f", "F", "f*", "B", "B*", "b", "b*", "n"}.contains(tok)) {
      point = false;
    } else if (tok == "h" && !point) {
      ++bad;
    }
  }
  return bad;
}

// A path item shows only while its path draws something.
TEST(SetPathOrHide, HidesAnItemWhosePathDrawsNothing) {
  QGraphicsScene scene;
  QGraphicsPathItem* item = scene.addPath(QPainterPath());
  QPainterPath line;
  line.moveTo(0, 0);
  line.lineTo(1, 1);
  setPathOrHide(item, line);
  EXPECT_TRUE(item->isVisible());
  EXPECT_EQ(item->path(), line);
  setPathOrHide(item, QPainterPath());
  EXPECT_FALSE(item->isVisible());
  QPainterPath lone;
  lone.moveTo(2, 3);  // one point, as a trace of one tip
  setPathOrHide(item, lone);
  EXPECT_FALSE(item->isVisible());
  setPathOrHide(item, line);
  EXPECT_TRUE(item->isVisible());
}

// Issue 23: the slice as PDF has no closepath without a current point (poppler warned
// "No current point in closepath" on every export: the empty organ-at-risk warning path).
TEST_F(MainWindowTest, TheSlicePdfClosesNoPathWithoutAPoint) {
  QTemporaryDir dir;
  QString err;
  const auto check = [&](const QString& name) {
    const QString file = dir.filePath(name);
    ASSERT_TRUE(w_->exports().exportSlice(file, &err)) << err.toStdString();
    const QList<QByteArray> pages = pdfPageContents(readBytes(file));
    ASSERT_EQ(pages.size(), 1) << name.toStdString();
    EXPECT_GT(pages[0].count(" m\n"), 10);  // the stream is read: the slice's paths are in it
    EXPECT_EQ(closepathsWithoutPoint(pages[0]), 0) << name.toStdString();
  };
  // Before a run (nothing near an organ at risk, no trace) and after a few steps.
  check("before.pdf");
  for (std::size_t n = 1; n <= 3; ++n) step(n);
  w_->simulation().renderFrame();
  check("stepped.pdf");
  // The checker finds what poppler complains of.
  EXPECT_EQ(closepathsWithoutPoint("q 1 0 0 scn h f Q"), 1);
  EXPECT_EQ(closepathsWithoutPoint("1 2 m 3 4 l h f <0068> Tj (h) Tj"), 0);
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
    const StepRecord& r = w_->simulation().liveSteps().back();
    EXPECT_EQ(r.inputs[1], w_->simulation().liveSteps().front().inputs[1] - w_->simulation().liveSteps().front().dx_applied[1]);
    EXPECT_LE(std::abs(r.inputs[2] - (w_->simulation().liveSteps().front().inputs[2] - w_->simulation().liveSteps().front().dx_applied[2])),
              0.5 + 1e-9);
    shown = shown || (w_->simulation().liveValuesText().contains("active: ") && w_->simulation().liveValuesText().contains("template budget"));
    if (w_->simulation().lastSnapshot().stop != StopReason::kRunning) break;
  }
  EXPECT_TRUE(shown) << w_->simulation().liveValuesText().toStdString();
  // A bad subset typed into the combo is refused with the field named, the settings kept.
  inputs->setCurrentText("insert,elbow");
  emit inputs->activated(inputs->currentIndex());
  EXPECT_EQ(w_->document().controller().inputs, "insert,template");
}

// ---------------------------------------------------------------------------------------
// The window for real screens and users (issue 9)

TEST_F(MainWindowTest, EveryExampleOpensShowsItsLessonStepsAndRuns) {
  const QStringList examples = exampleResources();
  // Every file of resources/examples is compiled in.
  const QStringList files = QDir(NEEDLELAB_PHANTOM_DIR "/../resources/examples")
                                .entryList({"*.nlsession"}, QDir::Files, QDir::Name);
  ASSERT_GE(files.size(), 4);
  ASSERT_EQ(examples.size(), files.size());
  for (const QString& e : examples) {
    SCOPED_TRACE(e.toStdString());
    QString err;
    ASSERT_TRUE(w_->sessions().openExample(e, &err)) << err.toStdString();
    const QString title = exampleTitle(e);
    EXPECT_FALSE(title.endsWith(".nlsession"));
    EXPECT_TRUE(w_->findChild<QDockWidget*>("notes")->isVisible());
    EXPECT_TRUE(w_->notesView()->toPlainText().startsWith(title)) << w_->notesView()->toPlainText().toStdString();
    EXPECT_GE(w_->sessions().session().runs.size(), 2u);  // the lesson's runs, kept for comparison
    EXPECT_TRUE(w_->windowTitle().contains(title)) << w_->windowTitle().toStdString();
    waitForPlan();
    step(1);
    QTest::mouseClick(w_->runButton(), Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000));
    EXPECT_EQ(w_->simulation().lastSnapshot().stop, StopReason::kGoalReached);
    w_->simulation().renderFrame();
    // The kept runs and the live one are overlaid, named by what tells them apart.
    EXPECT_GE(w_->charts().tip().seriesCount(), 3);
    if (e.contains("path-or-point")) {
      EXPECT_EQ(w_->charts().inputs().seriesLabel("base0"), "path: base");
      EXPECT_EQ(w_->charts().inputs().seriesLabel("base1"), "point: base");
      EXPECT_EQ(w_->charts().inputs().seriesLabel("template2"), "path (live): template");
      EXPECT_EQ(w_->charts().inputs().title(), "Base and template lateral position — target 9");
    }
    EXPECT_TRUE(w_->controllerPanel()->stateText().startsWith("finished after"))
        << w_->controllerPanel()->stateText().toStdString();
    // Not the user's file: saving asks where.
    EXPECT_TRUE(w_->sessions().hasUnsavedChanges());
    // The over-compression lesson: the live run went below the phantom's warning level.
    EXPECT_EQ(w_->simulation().liveValuesText().contains("below the warning level"), e.contains("over-compression"))
        << w_->simulation().liveValuesText().toStdString();
  }
}

TEST_F(MainWindowTest, TheWindowFitsALaptopScreenAfterSteppingAndRunning) {
  for (std::size_t n = 1; n <= 3; ++n) step(n);
  w_->simulation().renderFrame();
  QApplication::processEvents();
  // Every dock shown, the Jacobians opened: the window still fits 1280×800 (minus a title bar).
  for (QDockWidget* d : w_->findChildren<QDockWidget*>()) d->show();
  w_->controllerPanel()->findChild<QToolButton*>("jacobians_toggle")->setChecked(true);
  QApplication::processEvents();
  EXPECT_LE(w_->minimumSizeHint().width(), 1280);
  EXPECT_LE(w_->minimumSizeHint().height(), 760);
  EXPECT_LE(w_->minimumSize().height(), 760);
  w_->resize(1280, 760);
  QApplication::processEvents();
  EXPECT_LE(w_->height(), 760);
  // A geometry from a larger screen is brought back onto this one.
  w_->setGeometry(5000, 4000, 3000, 2000);
  w_->clampToScreen();
  const QRect screen = w_->screen()->availableGeometry();
  EXPECT_TRUE(screen.contains(w_->frameGeometry().topLeft())) << screen.width() << "x" << screen.height();
  // (The offscreen screen is 800×600, smaller than the window's minimum: then the minimum.)
  EXPECT_LE(w_->width(), std::max(screen.width(), w_->minimumSizeHint().width()));
  EXPECT_LE(w_->height(), std::max(screen.height(), w_->minimumSizeHint().height()));
}

TEST_F(MainWindowTest, DebuggerShortcutsStepRunPauseAndResetAndTheStateSaysSo) {
  EXPECT_TRUE(w_->controllerPanel()->stateText().startsWith("idle"));
  EXPECT_EQ(w_->action("step")->shortcut(), QKeySequence(Qt::Key_F10));
  EXPECT_EQ(w_->action("run_pause")->shortcut(), QKeySequence(Qt::Key_F5));
  EXPECT_EQ(w_->action("reset")->shortcut(), QKeySequence(Qt::SHIFT | Qt::Key_F5));
  EXPECT_EQ(w_->action("fit")->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_0));
  EXPECT_TRUE(w_->stepButton()->toolTip().contains("F10"));
  EXPECT_TRUE(w_->runButton()->toolTip().contains("F5"));
  EXPECT_TRUE(w_->resetButton()->toolTip().contains("Shift+F5"));
  for (const char* key : {"F10", "F5", "Shift+F5", "Ctrl+0"}) {
    EXPECT_TRUE(shortcutsText().contains(key)) << key;
  }
  w_->action("step")->trigger();  // F10
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().size() == 1; }));
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->controllerPanel()->stateText(), "paused at step 1");
  w_->action("run_pause")->trigger();  // F5: run
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().running; }));
  w_->simulation().renderFrame();
  EXPECT_TRUE(w_->controllerPanel()->stateText().startsWith("running")) << w_->controllerPanel()->stateText().toStdString();
  w_->action("run_pause")->trigger();  // F5 again: pause
  ASSERT_TRUE(waitFor([&] { return !w_->simulation().lastSnapshot().running; }));
  w_->simulation().renderFrame();
  EXPECT_TRUE(w_->controllerPanel()->stateText().startsWith("paused at step") ||
              w_->controllerPanel()->stateText().startsWith("finished"))
      << w_->controllerPanel()->stateText().toStdString();
  w_->action("reset")->trigger();  // Shift+F5
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  w_->simulation().renderFrame();
  EXPECT_TRUE(w_->controllerPanel()->stateText().startsWith("idle"));
  // A finished run says why.
  w_->action("run_pause")->trigger();
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000));
  w_->simulation().renderFrame();
  EXPECT_TRUE(w_->controllerPanel()->stateText().contains("goal")) << w_->controllerPanel()->stateText().toStdString();
}

TEST_F(MainWindowTest, ATargetIsDeletedFromTheTableTheEditMenuAndTheContextMenu) {
  const std::size_t n = w_->phantom().targets.size();
  QTableWidget* table = w_->targetsPanel()->table();
  // The Delete key in the table.
  w_->document().selectTarget(9);
  table->setFocus();
  QTest::keyClick(table, Qt::Key_Delete);
  EXPECT_EQ(w_->phantom().targets.size(), n - 1);
  EXPECT_EQ(w_->phantom().findTarget(9), nullptr);
  // Edit → Delete target.
  w_->document().selectTarget(8);
  w_->action("delete_target")->trigger();
  EXPECT_EQ(w_->phantom().findTarget(8), nullptr);
  // The table's context menu offers it.
  bool offered = false;
  for (QAction* a : table->actions()) offered = offered || a->text() == "Delete target";
  EXPECT_EQ(table->contextMenuPolicy(), Qt::ActionsContextMenu);
  EXPECT_TRUE(offered);
  // Each one undoable.
  w_->undoStack()->undo();
  w_->undoStack()->undo();
  EXPECT_EQ(w_->phantom().targets.size(), n);
}

TEST_F(MainWindowTest, EverySettingShowsItsUnit) {
  // "Lateral step bound" is a text field (its range starts at 1e-6 mm): no suffix showed "mm".
  int text_fields = 0;
  for (const SettingField& f : controllerSettingFields()) {
    auto* label = w_->controllerPanel()->findChild<QLabel*>(QString("label_") + f.key);
    QWidget* editor = w_->controllerPanel()->fieldEditor(f.key);
    if (!label || !editor || !*f.unit) continue;
    if (auto* spin = qobject_cast<QDoubleSpinBox*>(editor)) {
      EXPECT_EQ(spin->suffix(), QString(" ") + f.unit) << f.key;
    } else if (qobject_cast<QLineEdit*>(editor)) {
      ++text_fields;
      EXPECT_TRUE(label->text().endsWith(QString("[%1]").arg(f.unit))) << f.key << ": " << label->text().toStdString();
    }
  }
  EXPECT_GT(text_fields, 0);
  auto* bound = w_->controllerPanel()->findChild<QLabel*>("label_regulation_bound_mm");
  ASSERT_NE(bound, nullptr);
  EXPECT_EQ(bound->text(), "Lateral step bound [mm]");
}

TEST_F(MainWindowTest, TheReliabilityPageNamesTheRecoveryFolderWhereItIs) {
  // The README said ~/.local/share/NeedleLab/recovery; the files are one level deeper. The
  // section moved from the README to docs/RELIABILITY.md.
  const QString data_home = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  QString relative = SessionController::recoveryDirectory();
  ASSERT_TRUE(relative.startsWith(data_home)) << relative.toStdString();
  relative = relative.mid(data_home.size());  // "/NeedleLab/NeedleLab/recovery"
  const QString page = QString::fromUtf8(readBytes(NEEDLELAB_PHANTOM_DIR "/../docs/RELIABILITY.md"));
  EXPECT_TRUE(page.contains("~/.local/share" + relative + "/")) << relative.toStdString();
}

TEST_F(MainWindowTest, TheTemplateIsDrawnWhereItsInputMovesIt) {
  // Example 4's unregulated run moves the template by about 22 mm; the plate and its holes
  // follow (they stayed at 0, and the needle crossed the drawn grid between holes).
  QString err;
  ASSERT_TRUE(w_->sessions().openExample(":/examples/4-over-compression.nlsession", &err)) << err.toStdString();
  w_->simulation().renderFrame();
  EXPECT_NEAR(w_->sliceView()->drawnTemplateCentreMm(), 0.0, 1e-9);
  for (int i = 0; i < 44; ++i) w_->simulation().step();
  ASSERT_TRUE(waitFor([&] {
    return w_->simulation().liveSteps().size() >= 44 || w_->simulation().lastSnapshot().stop != StopReason::kRunning;
  }, 60000));
  w_->simulation().renderFrame();
  const StepRecord& last = w_->simulation().liveSteps().back();
  const double shift = last.inputs[2] - w_->simulation().lastSnapshot().initial_inputs[2];
  EXPECT_GT(std::abs(shift), 5.0);
  EXPECT_NEAR(w_->sliceView()->drawnTemplateCentreMm(), shift, 1e-6);
  // Exaggerated, it moves by the same true millimetres.
  w_->sliceView()->setLateralExaggeration(5.0);
  w_->simulation().renderFrame();
  EXPECT_NEAR(w_->sliceView()->drawnTemplateCentreMm(), shift, 1e-6);
}

TEST_F(MainWindowTest, ChartsNameRunsForPeopleZoomAndHideSeriesFromTheLegend) {
  for (std::size_t n = 1; n <= 5; ++n) step(n);
  w_->simulation().renderFrame();
  Plot& inputs = w_->charts().inputs();
  EXPECT_TRUE(inputs.title().contains("target 9")) << inputs.title().toStdString();
  // The x axis fits the run (5 steps), not a fixed 100.
  EXPECT_LE(inputs.xRange().y(), 10.0);
  EXPECT_GE(inputs.xRange().y(), 5.0);
  // Legend click hides and shows a series.
  ASSERT_TRUE(inputs.seriesVisible("base0"));
  inputs.clickLegend("base0");
  EXPECT_FALSE(inputs.seriesVisible("base0"));
  inputs.clickLegend("base0");
  EXPECT_TRUE(inputs.seriesVisible("base0"));
  // Zoom to a rectangle, and back; a zoomed chart keeps its range while the run goes on.
  Plot& tip = w_->charts().tip();
  tip.zoomTo(QRectF(QPointF(0.0, -1.0), QPointF(5.0, 1.0)));
  EXPECT_TRUE(tip.isZoomed());
  EXPECT_NEAR(tip.xRange().y(), 5.0, 1e-9);
  step(6);
  w_->simulation().renderFrame();
  EXPECT_NEAR(tip.xRange().y(), 5.0, 1e-9);
  tip.resetZoom();
  EXPECT_FALSE(tip.isZoomed());
  EXPECT_GT(tip.xRange().y(), 5.0);
  // The lateral error is against depth, and cond(J) has a value per step.
  EXPECT_EQ(w_->charts().error().pointCount("error0"), 6);
  EXPECT_EQ(w_->charts().conditioning().pointCount("cond0"), 6);
  // The limits that acted are in their own strip, named for their run: the cond(J) axis
  // keeps to cond ≥ 1 (its marks were rows at log₁₀ cond −0.8 … −5.6, the axis to −7.5).
  EXPECT_GT(w_->charts().conditioning().yRange().x(), -0.5);
  ASSERT_GT(w_->charts().limits().pointCount("clipped0"), 0);  // the 1 mm insertion bound acts
  EXPECT_EQ(w_->charts().limits().seriesLabel("clipped0"), w_->charts().tip().seriesLabel("tip0") + ": insertion clipped");
  EXPECT_EQ(SimulationPresenter::runLabel(9, Task::kPointStabilization, controllerByName("mech-50")),
            "target 9 · point · mechanics −50 %");
  // A reset keeps the run; replayed, the two same names are numbered.
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  step(1);
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->charts().tip().seriesLabel("tip0"), "data-driven, regulated");
  EXPECT_EQ(w_->charts().tip().seriesLabel("tip1"), "data-driven, regulated (live)");
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  step(1);
  w_->simulation().renderFrame();
  EXPECT_EQ(w_->charts().tip().seriesLabel("tip1"), "data-driven, regulated (2)");
  EXPECT_EQ(w_->charts().tip().seriesLabel("tip2"), "data-driven, regulated (live)");
  EXPECT_EQ(inputs.title(), "Base and template lateral position — target 9 · point stabilisation");
}

TEST_F(MainWindowTest, TheSliceIsBuiltOncePerPhantomAndUpdatedInPlace) {
  SliceView* v = w_->sliceView();
  const int builds = v->staticBuilds();
  const int items = v->itemCount();
  for (std::size_t n = 1; n <= 5; ++n) step(n);
  for (int i = 0; i < 5; ++i) w_->simulation().renderFrame();
  EXPECT_EQ(v->staticBuilds(), builds) << "steps rebuilt the phantom's items";
  EXPECT_LE(v->itemCount(), items + 64)  // the needle's segments, reused from frame to frame
      << v->itemCount() << " items after 5 steps, " << items << " before them";
  // Frames of one state add nothing, whenever the frame timer drew in between.
  step(6);
  // The snapshot of step 6 taken (under load it can trail the step count), then drawn.
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().total_steps == 6; }));
  QTest::qWait(20);
  w_->simulation().renderFrame();
  const int drawn = v->itemCount();
  for (int i = 0; i < 3; ++i) w_->simulation().renderFrame();
  EXPECT_EQ(v->itemCount(), drawn) << "a frame of the same state added items (" << drawn << " then "
                                   << v->itemCount() << ", " << items << " before the steps)";
  EXPECT_LE(drawn, items + 64) << drawn << " items after 6 steps, " << items << " before them";
  EXPECT_EQ(v->staticBuilds(), builds) << "a step rebuilt the phantom's items";
  // A phantom change rebuilds it once (and the replanning after it does not again).
  w_->layerTable()->item(4, 3)->setText("1600");
  ASSERT_TRUE(waitFor([&] { return v->staticBuilds() > builds; }));
  waitForPlan();
  EXPECT_EQ(v->staticBuilds(), builds + 1);
}

TEST_F(MainWindowTest, TrueScaleByDefaultExaggerationIsAToggle) {
  SliceView* v = w_->sliceView();
  EXPECT_FALSE(v->isExaggerated());
  EXPECT_DOUBLE_EQ(v->lateralExaggeration(), 1.0);
  const QPointF a = v->toScene(50.0, 0.0), b = v->toScene(50.0, 10.0), c = v->toScene(60.0, 0.0);
  EXPECT_NEAR(std::abs(b.y() - a.y()), std::abs(c.x() - a.x()), 1e-9);  // 10 mm is 10 mm both ways
  w_->action("exaggerate")->trigger();
  EXPECT_TRUE(v->isExaggerated());
  EXPECT_GT(v->lateralExaggeration(), 1.0);
  const QPointF b2 = v->toScene(50.0, 10.0), a2 = v->toScene(50.0, 0.0);
  EXPECT_NEAR(std::abs(b2.y() - a2.y()), v->lateralExaggeration() * std::abs(c.x() - a.x()), 1e-6);
  // Mapping back stays in true mm.
  EXPECT_NEAR(v->toMm(b2).y(), 10.0, 1e-9);
  w_->action("exaggerate")->trigger();
  EXPECT_FALSE(v->isExaggerated());
}

TEST_F(MainWindowTest, TargetLabelsNeverOverlapAndTargetsAtOneSpotShareALabel) {
  w_->sliceView()->fitAll();
  w_->simulation().renderFrame();
  const std::vector<TargetLabel> labels = w_->sliceView()->targetLabels();
  ASSERT_FALSE(labels.empty());
  bool merged = false;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    merged = merged || labels[i].text == "4, 12" || labels[i].text == "12, 4";
    for (std::size_t j = i + 1; j < labels.size(); ++j) {
      EXPECT_FALSE(labels[i].rect.intersects(labels[j].rect))
          << labels[i].text.toStdString() << " overlaps " << labels[j].text.toStdString();
    }
  }
  EXPECT_TRUE(merged);  // targets 4 and 12 sit at the same spot
  // Zoomed in, every target still has its label.
  w_->sliceView()->scale(3.0, 3.0);
  w_->simulation().renderFrame();
  const std::vector<TargetLabel> zoomed = w_->sliceView()->targetLabels();
  for (std::size_t i = 0; i < zoomed.size(); ++i) {
    for (std::size_t j = i + 1; j < zoomed.size(); ++j) {
      EXPECT_FALSE(zoomed[i].rect.intersects(zoomed[j].rect))
          << zoomed[i].text.toStdString() << " overlaps " << zoomed[j].text.toStdString();
    }
  }
}

TEST_F(MainWindowTest, AClickThatOnlyActivatesTheWindowAddsNoTarget) {
  const std::size_t before = w_->phantom().targets.size();
  QEvent activate(QEvent::WindowActivate);
  clickAtMm(50.0, 2.0);  // first click installs the watcher and adds a target
  ASSERT_EQ(w_->phantom().targets.size(), before + 1);
  QApplication::sendEvent(w_.get(), &activate);
  clickAtMm(55.0, 3.0);  // right after activation: only activates
  EXPECT_EQ(w_->phantom().targets.size(), before + 1);
  QThread::msleep(350);
  clickAtMm(55.0, 3.0);
  EXPECT_EQ(w_->phantom().targets.size(), before + 2);
}

TEST_F(MainWindowTest, ATargetOutsideTheProstateIsAddedWithAWarning) {
  const std::size_t before = w_->phantom().targets.size();
  QString said;
  ASSERT_TRUE(w_->document().addTarget(15.0, 0.0, &said));  // soft tissue, in front of the gland
  EXPECT_EQ(w_->phantom().targets.size(), before + 1);
  EXPECT_TRUE(said.contains("outside the prostate")) << said.toStdString();
  ASSERT_TRUE(w_->document().addTarget(50.0, 1.0, &said));
  EXPECT_FALSE(said.contains("outside the prostate")) << said.toStdString();
}

/// The scene point at a viewport position, unrounded.
QPointF sceneAtPx(const SliceView* v, const QPointF& p) { return v->viewportTransform().inverted().map(p); }

/// Distance (px) from a point to a rectangle (0 inside it).
double distancePx(const QRect& r, const QPoint& p) {
  const int dx = std::max({r.left() - p.x(), 0, p.x() - r.right()});
  const int dy = std::max({r.top() - p.y(), 0, p.y() - r.bottom()});
  return std::hypot(dx, dy);
}

/// Turns the wheel over the slice's viewport at `at` by `notches` (positive: towards the user's zoom in).
void wheelAt(SliceView* v, const QPoint& at, int notches) {
  QWheelEvent wheel(QPointF(at), v->viewport()->mapToGlobal(QPointF(at)), QPoint(), QPoint(0, 120 * notches),
                    Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(v->viewport(), &wheel);
}

TEST_F(MainWindowTest, TheWheelAndCtrlPlusZoomAboutTheCursor) {
  SliceView* v = w_->sliceView();
  const QPoint at = v->mapFromScene(v->toScene(60.0, -3.0));
  ASSERT_TRUE(v->viewport()->rect().contains(at));
  ASSERT_GT((at - v->viewport()->rect().center()).manhattanLength(), 40) << "the point must be off the centre";
  // In, in, out to the fit, out beyond it: the scene point under the cursor stays there
  // (to within a pixel's worth of mm).
  for (int notches : {3, 3, -6, -4}) {
    const QPointF before = sceneAtPx(v, at);
    const double px_before = v->transform().m11();
    wheelAt(v, at, notches);
    const double px = v->transform().m11();
    EXPECT_NE(px, px_before);
    EXPECT_EQ(px > px_before, notches > 0);
    EXPECT_LT(QLineF(before, sceneAtPx(v, at)).length(), 1.0 / px) << notches << " notches at " << px << " px/mm";
  }
  // View → Zoom in / out (Ctrl++ / Ctrl+−) at the cursor when it is over the view ...
  wheelAt(v, at, 8);
  QCursor::setPos(v->viewport()->mapToGlobal(at));
  for (const char* name : {"zoom_in", "zoom_in", "zoom_out"}) {
    const QPointF before = sceneAtPx(v, at);
    const double px_before = v->transform().m11();
    w_->action(name)->trigger();
    EXPECT_NE(v->transform().m11(), px_before) << name;
    EXPECT_LT(QLineF(before, sceneAtPx(v, at)).length(), 1.0 / v->transform().m11()) << name;
  }
  // ... else at its centre.
  QCursor::setPos(v->viewport()->mapToGlobal(QPoint(-40, -40)));
  const QPointF centre = QRectF(v->viewport()->rect()).center();
  const QPointF before = sceneAtPx(v, centre);
  w_->action("zoom_in")->trigger();
  EXPECT_LT(QLineF(before, sceneAtPx(v, centre)).length(), 1.0 / v->transform().m11());
}

TEST_F(MainWindowTest, LabelsStayBesideTheirMarkersAtEveryZoom) {
  SliceView* v = w_->sliceView();
  v->fitAll();
  const double fit = v->transform().m11();
  QGraphicsRectItem* plate = nullptr;
  QGraphicsSimpleTextItem* name = nullptr;
  for (QGraphicsItem* i : v->scene()->items()) {
    if (auto* r = qgraphicsitem_cast<QGraphicsRectItem*>(i); r && r->toolTip().startsWith("Template")) plate = r;
    if (auto* t = qgraphicsitem_cast<QGraphicsSimpleTextItem*>(i); t && t->text() == "template") name = t;
  }
  ASSERT_TRUE(plate && name);
  const QPointF centre = QRectF(v->viewport()->rect()).center();
  for (double zoom : {0.5, 1.0, 8.0}) {
    v->zoomAt(zoom * fit / v->transform().m11(), centre);
    ASSERT_NEAR(v->transform().m11(), zoom * fit, 1e-9);
    // The template's name just above its plate, in view pixels, whatever the zoom.
    const QRectF plate_rect = plate->sceneBoundingRect();
    v->centerOn(plate_rect.center().x(), plate_rect.top());
    const QPoint top = v->mapFromScene(QPointF(plate_rect.center().x(), plate_rect.top()));
    const QRect text = name->deviceTransform(v->viewportTransform()).mapRect(name->boundingRect()).toAlignedRect();
    EXPECT_LE(distancePx(text, top), 8.0) << "at " << zoom << "×: the template's name is "
                                          << distancePx(text, top) << " px from its plate";
    EXPECT_LE(text.bottom(), top.y()) << "at " << zoom << "×: the template's name covers its plate";
    // Each target's label beside its dot.
    v->centerOn(v->toScene(50.0, -2.5));
    const std::vector<TargetLabel> labels = v->targetLabels();
    ASSERT_FALSE(labels.empty());
    for (const TargetLabel& l : labels) {
      const Target* t = w_->phantom().findTarget(l.text.split(", ").front().toInt());
      ASSERT_NE(t, nullptr) << l.text.toStdString();
      const QPoint dot = v->mapFromScene(v->toScene(t->depth_mm, t->y_mm));
      EXPECT_LE(distancePx(l.rect, dot), 3.0 * l.rect.height())
          << "at " << zoom << "×: label " << l.text.toStdString() << " is " << distancePx(l.rect, dot) << " px from its target";
      // ... and clear of the organs' names.
      for (const Organ& o : w_->phantom().organs) {
        for (QGraphicsItem* i : v->scene()->items()) {
          auto* text_item = qgraphicsitem_cast<QGraphicsSimpleTextItem*>(i);
          if (!text_item || text_item->text() != QString::fromStdString(o.name)) continue;
          const QRect organ_name =
              text_item->deviceTransform(v->viewportTransform()).mapRect(text_item->boundingRect()).toAlignedRect();
          EXPECT_FALSE(organ_name.intersects(l.rect)) << "at " << zoom << "×: label " << l.text.toStdString()
                                                      << " covers the name " << o.name;
        }
      }
    }
  }
}

TEST_F(MainWindowTest, TheSliceLegendsCoverNoTargetAndCanBeHidden) {
  SliceView* v = w_->sliceView();
  const QRect vp = v->viewport()->rect();
  std::vector<QRect> where_it_was;  // the legend's default place (top right), at the fit
  const auto covered = [&](const QRect& box) {
    for (const Target& t : w_->phantom().targets) {
      const QPoint c = v->mapFromScene(v->toScene(t.depth_mm, t.y_mm));
      if (box.intersects(QRect(c - QPoint(6, 6), QSize(13, 13)))) return t.id;
    }
    return -1;
  };
  const std::vector<QRect> at_fit = v->legendRects();
  ASSERT_EQ(at_fit.size(), 2u);
  const QRect top_right(QPoint(vp.right() - 8 - at_fit[0].width() + 1, at_fit[0].top()), at_fit[0].size());
  // Panned over the whole scene at 2× and 4× the fit: no legend box ever covers a target.
  int would_have_covered = 0;
  for (double zoom : {2.0, 2.0}) {
    v->zoomAt(zoom, QRectF(vp).center());
    QScrollBar* h = v->horizontalScrollBar();
    QScrollBar* s = v->verticalScrollBar();
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; j <= 20; ++j) {
        h->setValue(h->minimum() + (h->maximum() - h->minimum()) * i / 20);
        s->setValue(s->minimum() + (s->maximum() - s->minimum()) * j / 20);
        for (const QRect& box : v->legendRects()) {
          EXPECT_EQ(covered(box), -1) << "a legend box covers target " << covered(box) << " at " << i << ", " << j;
          EXPECT_TRUE(vp.contains(box));
        }
        if (covered(top_right) >= 0) ++would_have_covered;
      }
    }
  }
  EXPECT_GT(would_have_covered, 0) << "the sweep never put a target where the legend used to be";
  // Hidden from the View menu (and the slice's context menu): nothing drawn there.
  v->fitAll();
  QApplication::processEvents();
  const QImage shown = v->viewport()->grab().toImage();
  w_->action("slice_legends")->trigger();
  EXPECT_TRUE(v->legendRects().empty());
  const QImage hidden = v->viewport()->grab().toImage();
  const QRect box = at_fit[0].adjusted(3, 3, -3, -3);
  int differ = 0;
  for (int y = box.top(); y <= box.bottom(); y += 2) {
    for (int x = box.left(); x <= box.right(); x += 2) differ += shown.pixel(x, y) != hidden.pixel(x, y);
  }
  EXPECT_GT(differ, box.width() * box.height() / 40) << "hiding the legend changed nothing where it was";
  while (shown_.elapsed() < 320) QTest::qWait(10);
  QTest::mouseClick(v->viewport(), Qt::RightButton, {}, QRect(vp).center());
  QMenu* menu = nullptr;
  for (QMenu* m : v->findChildren<QMenu*>()) {
    if (m->isVisible()) menu = m;
  }
  ASSERT_NE(menu, nullptr) << "a right click opens no menu";
  EXPECT_TRUE(menu->actions().contains(v->legendsAction()));
  EXPECT_TRUE(menu->actions().contains(v->measureAction()));
  menu->close();
  v->legendsAction()->trigger();
  ASSERT_EQ(v->legendRects().size(), 2u);
  // Dragged, a box goes where it is dropped; dropped over a target, it keeps clear of it.
  const std::vector<Target> targets = w_->phantom().targets;
  const auto dragBox = [&](const QRect& from, const QPoint& to_top_left) {
    const QPoint grab = from.center(), to = to_top_left + (grab - from.topLeft());
    QTest::mousePress(v->viewport(), Qt::LeftButton, {}, grab);
    QMouseEvent move(QEvent::MouseMove, QPointF(to), v->viewport()->mapToGlobal(QPointF(to)), Qt::NoButton,
                     Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(v->viewport(), &move);
    QTest::mouseRelease(v->viewport(), Qt::LeftButton, {}, to);
  };
  const QRect layers = v->legendRects()[0];
  const QPoint free_spot(QRect(vp).center().x() - layers.width() / 2, vp.bottom() - 8 - layers.height() - 20);
  ASSERT_EQ(covered(QRect(free_spot, layers.size()).adjusted(-4, -4, 4, 4)), -1) << "the test's drop covers a target";
  dragBox(layers, free_spot);
  EXPECT_EQ(v->legendRects()[0].topLeft(), free_spot);
  const Target* t9 = w_->phantom().findTarget(9);
  dragBox(v->legendRects()[0], v->mapFromScene(v->toScene(t9->depth_mm, t9->y_mm)) - QPoint(20, 10));
  ASSERT_EQ(v->legendRects().size(), 2u);
  for (const QRect& r : v->legendRects()) EXPECT_EQ(covered(r), -1) << "a dropped legend covers target " << covered(r);
  EXPECT_EQ(w_->phantom().targets, targets) << "dragging a legend edited the targets";
}

TEST_F(MainWindowTest, TheDistanceToolMeasuresInMillimetres) {
  SliceView* v = w_->sliceView();
  const std::vector<Target> targets = w_->phantom().targets;
  // 10 px per mm: whole millimetres fall on whole pixels.
  v->setTransform(QTransform::fromScale(10.0, 10.0));
  v->centerOn(v->toScene(47.0, 1.0));
  const auto drag = [&](QPointF from_mm, QPointF to_mm, Qt::KeyboardModifiers mods) {
    const QPoint a = v->mapFromScene(v->toScene(from_mm.x(), from_mm.y()));
    const QPoint b = v->mapFromScene(v->toScene(to_mm.x(), to_mm.y()));
    ASSERT_TRUE(v->viewport()->rect().contains(a) && v->viewport()->rect().contains(b));
    QTest::mousePress(v->viewport(), Qt::LeftButton, mods, a);
    QMouseEvent move(QEvent::MouseMove, QPointF(b), v->viewport()->mapToGlobal(QPointF(b)), Qt::NoButton,
                     Qt::LeftButton, mods);
    QApplication::sendEvent(v->viewport(), &move);
    QTest::mouseRelease(v->viewport(), Qt::LeftButton, mods, b);
  };
  while (shown_.elapsed() < 320) QTest::qWait(10);
  // Shift + drag between two points 10 mm apart (a 6-8-10 triangle).
  const QImage before = v->viewport()->grab().toImage();
  drag({44.0, -3.0}, {50.0, 5.0}, Qt::ShiftModifier);
  SliceView::Measurement m = v->measurement();
  ASSERT_TRUE(m.shown);
  EXPECT_NEAR(m.length_mm, 10.0, 1e-9);
  EXPECT_NEAR(m.dx_mm, 6.0, 1e-9);
  EXPECT_NEAR(m.dy_mm, 8.0, 1e-9);
  EXPECT_EQ(m.text, QString("10.0 mm (\u0394x 6.0, \u0394y 8.0)"));
  EXPECT_EQ(w_->phantom().targets, targets) << "measuring edited the targets";
  // It is drawn beside the line's middle.
  const QImage drawn = v->viewport()->grab().toImage();
  const QPoint mid = v->mapFromScene(v->toScene(47.0, 1.0));
  int differ = 0;
  for (int y = mid.y() - 40; y <= mid.y() + 40; ++y) {
    for (int x = mid.x() - 60; x <= mid.x() + 60; ++x) differ += before.pixel(x, y) != drawn.pixel(x, y);
  }
  EXPECT_GT(differ, 200);
  // Escape clears it.
  v->setFocus();
  QTest::keyClick(v, Qt::Key_Escape);
  EXPECT_FALSE(v->measurement().shown);
  // A click clears it too, and adds no target.
  drag({44.0, -3.0}, {50.0, 5.0}, Qt::ShiftModifier);
  ASSERT_TRUE(v->measurement().shown);
  QTest::mouseClick(v->viewport(), Qt::LeftButton, {}, v->mapFromScene(v->toScene(45.0, 2.0)));
  EXPECT_FALSE(v->measurement().shown);
  EXPECT_EQ(w_->phantom().targets, targets);
  // View → Measure distance: a plain drag measures, in true mm with the lateral exaggeration.
  w_->action("measure")->trigger();
  EXPECT_EQ(v->tool(), SliceView::Tool::kMeasure);
  w_->action("exaggerate")->trigger();
  ASSERT_TRUE(v->isExaggerated());
  v->setTransform(QTransform::fromScale(10.0, 10.0));
  v->centerOn(v->toScene(47.0, 1.0));
  drag({44.0, 0.0}, {44.0, 2.0}, {});
  m = v->measurement();
  ASSERT_TRUE(m.shown);
  EXPECT_NEAR(m.length_mm, 2.0, 1e-9);
  EXPECT_EQ(m.text, QString("2.0 mm (\u0394x 0.0, \u0394y 2.0)"));
  EXPECT_EQ(w_->phantom().targets, targets);
  w_->action("measure")->trigger();
  EXPECT_EQ(v->tool(), SliceView::Tool::kTargets);
}

// A new configuration makes again only what it changed: a controller alone (a gain) builds
// no model, checks no target and plans nothing; the plan of another target is made, and a
// new scene builds the model, checks the targets and plans.
TEST(SimWorkerWork, AGainChangeRebuildsNoModelAndReplansNothing) {
  const Phantom phantom = loadPhantom(kPhantom.toStdString());
  ASSERT_GE(phantom.targets.size(), 2u);
  const int target = phantom.targets.back().id, other = phantom.targets.front().id;
  SimWorker worker;
  std::vector<SimSnapshot> got;
  QObject::connect(&worker, &SimWorker::snapshot, [&](const SimSnapshot& s) { got.push_back(s); });
  ControllerSettings settings = controllerByName("mech");
  worker.configure(phantom, target, Task::kPointStabilization, settings);
  ASSERT_FALSE(got.empty());
  ASSERT_TRUE(got.back().has_plan);
  const TargetPlan plan = got.back().plan;
  const SimWorker::Work first = worker.workDone();
  EXPECT_EQ(first.model_builds, 1);
  EXPECT_EQ(first.target_checks, 1);
  EXPECT_EQ(first.plans, 1);

  // A gain (and then the task): a new run on the same model and plan.
  settings.kp[1] *= 2.0;
  worker.configure(phantom, target, Task::kPointStabilization, settings);
  worker.configure(phantom, target, Task::kPathFollowing, settings);
  const SimWorker::Work after_gain = worker.workDone();
  EXPECT_EQ(after_gain.model_builds, first.model_builds);
  EXPECT_EQ(after_gain.target_checks, first.target_checks);
  EXPECT_EQ(after_gain.plans, first.plans);
  ASSERT_TRUE(got.back().has_plan);
  EXPECT_EQ(got.back().settings, settings);  // the run is the new controller's
  EXPECT_EQ(got.back().task, Task::kPathFollowing);
  EXPECT_EQ(got.back().plan.goal, plan.goal);
  EXPECT_EQ(got.back().plan.y_entry_mm, plan.y_entry_mm);
  EXPECT_TRUE(got.back().has_target_checks);  // still sent with every configuration
  EXPECT_EQ(got.back().total_steps, 0);

  // Another target: planned (the model and the checks stay).
  worker.configure(phantom, other, Task::kPathFollowing, settings);
  EXPECT_EQ(worker.workDone().model_builds, first.model_builds);
  EXPECT_EQ(worker.workDone().target_checks, first.target_checks);
  EXPECT_EQ(worker.workDone().plans, first.plans + 1);
  EXPECT_EQ(got.back().plan.target.id, other);

  // A new scene: everything again.
  Phantom stiffer = phantom;
  stiffer.scene.needle.youngs_modulus_mpa *= 1.1;
  worker.configure(stiffer, other, Task::kPathFollowing, settings);
  EXPECT_EQ(worker.workDone().model_builds, first.model_builds + 1);
  EXPECT_EQ(worker.workDone().target_checks, first.target_checks + 1);
  EXPECT_EQ(worker.workDone().plans, first.plans + 2);
}

// The organ check is the phantom's biopsy organ (core's biopsyOrgan()), whatever its name:
// here the gland is called "gland" and another organ "prostate" (not the biopsy organ).
TEST(DocumentTargets, AddChecksTheBiopsyOrganByItsFlagAndEveryEditIsUndoable) {
  Session s;
  s.phantom = loadPhantom(kPhantom.toStdString());
  bool renamed = false;
  for (Organ& o : s.phantom.organs) {
    if (o.biopsy) {
      o.name = "gland";
    } else if (!renamed) {
      o.name = "prostate";
      renamed = true;
    }
  }
  ASSERT_TRUE(renamed);
  Document doc;
  doc.replace(s, {});
  const std::size_t before = doc.phantom().targets.size();
  QString said;
  ASSERT_TRUE(doc.addTarget(15.0, 0.0, &said));  // soft tissue, in front of the gland
  EXPECT_TRUE(said.contains("outside the gland")) << said.toStdString();
  const int id = doc.selectedTarget();
  EXPECT_EQ(doc.phantom().targets.size(), before + 1);
  ASSERT_TRUE(doc.addTarget(50.0, 1.0, &said));  // inside it
  EXPECT_FALSE(said.contains("outside")) << said.toStdString();
  // Move, rename and delete: each one edit on the undo stack, each refused one none.
  const int edits = doc.undoStack()->count();
  EXPECT_FALSE(doc.moveTarget(id, -5.0, 0.0, &said));
  EXPECT_TRUE(said.contains("outside the tissue")) << said.toStdString();
  ASSERT_TRUE(doc.moveTarget(id, 48.0, 2.0, &said));
  ASSERT_TRUE(doc.renameTarget(id, "lesion A", &said));
  ASSERT_TRUE(doc.deleteTarget(id, &said));
  EXPECT_EQ(said, QString("deleted target %1").arg(id));
  EXPECT_EQ(doc.undoStack()->count(), edits + 3);
  EXPECT_EQ(doc.phantom().findTarget(id), nullptr);
  doc.undoStack()->undo();
  ASSERT_NE(doc.phantom().findTarget(id), nullptr);
  EXPECT_EQ(doc.phantom().findTarget(id)->name, "lesion A");
  doc.undoStack()->undo();
  doc.undoStack()->undo();
  EXPECT_DOUBLE_EQ(doc.phantom().findTarget(id)->depth_mm, 15.0);
  EXPECT_EQ(doc.phantom().findTarget(id)->name, "");
}

TEST_F(MainWindowTest, ExportsRenderTheSceneAtTheChosenSizeAndRunsCarryMetadata) {
  step(1);
  step(2);
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->exports().exportSlice(dir.filePath("s.png"), &err, QSize(600, 400))) << err.toStdString();
  const QImage png(dir.filePath("s.png"));
  EXPECT_EQ(png.size(), QSize(1200, 800));  // two device pixels per pixel
  ASSERT_TRUE(w_->exports().exportSlice(dir.filePath("s.pdf"), &err, QSize(600, 400)));
  QFile pdf(dir.filePath("s.pdf"));
  ASSERT_TRUE(pdf.open(QIODevice::ReadOnly));
  EXPECT_TRUE(pdf.read(5) == "%PDF-");
  ASSERT_TRUE(w_->exports().exportSlice(dir.filePath("s.svg"), &err, QSize(600, 400)));
  QSvgRenderer svg(dir.filePath("s.svg"));
  ASSERT_TRUE(svg.isValid());
  EXPECT_EQ(svg.viewBox(), QRect(0, 0, 600, 400));
  // The run's CSV and its sidecar.
  ASSERT_TRUE(w_->exports().exportRunCsv(dir.filePath("run.csv"), &err)) << err.toStdString();
  QFile meta(dir.filePath("run.meta.json"));
  ASSERT_TRUE(meta.open(QIODevice::ReadOnly)) << "no sidecar";
  const nlohmann::json j = nlohmann::json::parse(meta.readAll().toStdString());
  EXPECT_EQ(j.at("target").at("id"), 9);
  EXPECT_EQ(j.at("controller").at("name"), "data");
  EXPECT_EQ(j.at("steps"), 2);
  EXPECT_EQ(j.at("needlelab_version"), NEEDLELAB_VERSION_FOR_TESTS);
  // Every overlaid run in one table: reset keeps the run, one more live step.
  QTest::mouseClick(w_->resetButton(), Qt::LeftButton);
  ASSERT_TRUE(waitFor([&] { return w_->simulation().liveSteps().empty(); }));
  step(1);
  ASSERT_TRUE(w_->exports().exportOverlaidRunsCsv(dir.filePath("all.csv"), &err)) << err.toStdString();
  QFile all(dir.filePath("all.csv"));
  ASSERT_TRUE(all.open(QIODevice::ReadOnly));
  const QList<QByteArray> lines = all.readAll().split('\n');
  EXPECT_TRUE(lines[0].startsWith("run,label,")) << lines[0].toStdString();
  EXPECT_EQ(lines.size(), 1 + 3 + 2 + 1);  // header, 3 rows of the kept run, 2 live, last newline
  // No study yet: said, nothing written.
  EXPECT_FALSE(w_->exports().exportStudyCsv(dir.filePath("summary.csv"), &err));
  EXPECT_TRUE(err.contains("no study")) << err.toStdString();
  EXPECT_FALSE(QFile::exists(dir.filePath("summary.csv")));
}

TEST_F(MainWindowTest, TheStudyDockRunsTheChosenTargetsTasksAndControllers) {
  StudyPanel* study = w_->studyPanel();
  EXPECT_EQ(study->spec().controllers, (std::vector<std::string>{"data", "data-raw", "mech+50", "mech-50"}));
  study->setChoice("9", false, true, "mech*0.25,mech-50-exact");
  const StudySpec spec = study->spec();
  EXPECT_EQ(spec.target_ids, std::vector<int>{9});
  EXPECT_EQ(spec.tasks, std::vector<Task>{Task::kPointStabilization});
  w_->studyPanel()->start();
  ASSERT_TRUE(waitFor([&] { return !w_->studyPanel()->running() && !w_->studyPanel()->results().empty(); }, 60000));
  ASSERT_EQ(w_->studyPanel()->results().size(), 2u);
  EXPECT_EQ(w_->studyPanel()->results()[0].controller, "mech*0.25");
  EXPECT_EQ(w_->studyPanel()->results()[1].controller, "mech-50-exact");
  QTemporaryDir dir;
  QString err;
  ASSERT_TRUE(w_->exports().exportStudyCsv(dir.filePath("summary.csv"), &err)) << err.toStdString();
  QFile csv(dir.filePath("summary.csv"));
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  EXPECT_EQ(csv.readAll().count('\n'), 3);
  // A bad choice is refused, naming it; the results stay.
  study->setChoice("9,99", true, true, "data");
  w_->studyPanel()->start();
  EXPECT_TRUE(w_->lastMessage().contains("99")) << w_->lastMessage().toStdString();
  EXPECT_EQ(w_->studyPanel()->results().size(), 2u);
  study->setChoice("", false, false, "data");
  w_->studyPanel()->start();
  EXPECT_TRUE(w_->lastMessage().contains("Tasks")) << w_->lastMessage().toStdString();
}

// Issue 23: the Study and Robustness tabs' controllers, sensor and tissue variation are
// checkable lists of the registries' entries (a parameter where an entry has one, an "other"
// field for the rest) that give the study and the campaign the names the free text gave.
TEST_F(MainWindowTest, TheStudyAndRobustnessTabsPickFromTheRegistriesLists) {
  StudyPanel* study = w_->studyPanel();
  PickList* controllers = study->controllersField();
  // Unchecking every entry refuses, said beside the list.
  for (const QString& c : controllers->chosen()) {
    ASSERT_NE(controllers->checkBox(c), nullptr) << c.toStdString();
    controllers->checkBox(c)->click();
  }
  ASSERT_TRUE(controllers->chosen().isEmpty());
  study->start();
  EXPECT_FALSE(study->running());
  EXPECT_TRUE(w_->lastMessage().contains("Controllers")) << w_->lastMessage().toStdString();
  EXPECT_EQ(controllers->problem(), "choose at least one");
  auto* beside = controllers->findChild<QLabel*>("pick_list_problem");
  ASSERT_NE(beside, nullptr);
  EXPECT_TRUE(beside->isVisibleTo(controllers));
  // Two checked, in the order checked; a parameter typed; the request lists exactly them.
  controllers->checkBox("mech-50-exact")->click();
  EXPECT_TRUE(controllers->problem().isEmpty());  // cleared by the change
  EXPECT_FALSE(beside->isVisibleTo(controllers));
  controllers->parameterField("mech*S")->setText("0.25");
  controllers->checkBox("mech*S")->click();
  study->setChoice("9", false, true, controllers->text());
  EXPECT_EQ(study->spec().controllers, (std::vector<std::string>{"mech-50-exact", "mech*0.25"}));
  // A checked entry without its parameter is refused, naming it.
  controllers->parameterField("mech*S")->clear();
  study->start();
  EXPECT_FALSE(study->running());
  EXPECT_TRUE(controllers->problem().contains("mech*S")) << controllers->problem().toStdString();
  // What the list does not name goes to the other field, and on to the study.
  controllers->setText("data,mech*0.5,mech*2");
  EXPECT_TRUE(controllers->checkBox("data")->isChecked());
  EXPECT_EQ(controllers->parameterField("mech*S")->text(), "0.5");
  EXPECT_EQ(controllers->otherField()->text(), "mech*2");
  EXPECT_EQ(controllers->text(), "data,mech*0.5,mech*2");

  // The Robustness tab: controllers, sensor (one) and variation terms, each from its list.
  RobustnessPanel* lab = w_->robustnessPanel();
  PickList* lab_controllers = lab->controllersField();
  for (const QString& c : lab_controllers->chosen()) lab_controllers->checkBox(c)->click();
  lab_controllers->checkBox("none")->click();
  lab_controllers->checkBox("mech+50")->click();
  lab->variationField()->checkBox("mu:CV")->click();  // the default mu:0.3 off
  QTest::keyClicks(lab->variationField()->parameterField("mu:LAYER:CV"), "prostate:0.2");  // typing checks it
  QTest::keyClicks(lab->variationField()->parameterField("bevel:SD"), "0.1");
  lab->sensorField()->checkBox("ultrasound:S:D")->click();  // one sensor: gaussian unchecked
  lab->sensorField()->parameterField("ultrasound:S:D")->setText("1.2:0.1");
  MonteCarloSpec spec;
  QString error;
  ASSERT_TRUE(lab->campaign(spec, &error)) << error.toStdString();
  EXPECT_EQ(spec.study.controllers, (std::vector<std::string>{"none", "mech+50"}));
  EXPECT_EQ(spec.vary, "mu:prostate:0.2,bevel:0.1");
  EXPECT_EQ(spec.sensor, "ultrasound:1.2:0.1");
  EXPECT_EQ(lab->sensorField()->chosen(), QStringList{"ultrasound:1.2:0.1"});
  // The same campaign as the free text gave.
  lab->controllersField()->setText("none,mech+50");
  lab->variationField()->setText("mu:prostate:0.2,bevel:0.1");
  lab->sensorField()->setText("ultrasound:1.2:0.1");
  MonteCarloSpec typed;
  ASSERT_TRUE(lab->campaign(typed, &error)) << error.toStdString();
  EXPECT_EQ(typed.study.controllers, spec.study.controllers);
  EXPECT_EQ(typed.vary, spec.vary);
  EXPECT_EQ(typed.sensor, spec.sensor);
  EXPECT_TRUE(lab->variationField()->otherField()->text().isEmpty());
  // Nothing varied is "none"; no controller is refused beside the list.
  for (const QString& v : lab->variationField()->chosen()) lab->variationField()->checkBox(v.startsWith("mu:") ? "mu:LAYER:CV" : "bevel:SD")->click();
  ASSERT_TRUE(lab->campaign(spec, &error)) << error.toStdString();
  EXPECT_EQ(spec.vary, "none");
  for (const QString& c : lab_controllers->chosen()) lab_controllers->checkBox(c)->click();
  EXPECT_FALSE(lab->start());
  EXPECT_EQ(lab_controllers->problem(), "choose at least one");
  EXPECT_TRUE(w_->lastMessage().contains("controllers")) << w_->lastMessage().toStdString();
}

// Issue 23: the study's and the campaign's tables are kept in the session: saved, another
// session opened, and this one opened again, both tabs show the same tables without running.
TEST_F(MainWindowTest, TheStudyAndCampaignTablesAreKeptInTheSession) {
  auto cells = [](QTableWidget* t) {
    QStringList out;
    for (int c = 0; c < t->columnCount(); ++c) out << t->horizontalHeaderItem(c)->text();
    for (int r = 0; r < t->rowCount(); ++r) {
      for (int c = 0; c < t->columnCount(); ++c) out << (t->item(r, c) ? t->item(r, c)->text() : "·");
    }
    return out;
  };
  StudyPanel* study = w_->studyPanel();
  study->setChoice("8,9", false, true, "data,mech-50");
  study->start();
  ASSERT_TRUE(waitFor([&] { return !study->running() && !study->results().empty(); }, 60000));
  RobustnessPanel* lab = w_->robustnessPanel();
  lab->samplesField()->setValue(2);
  lab->targetsField()->setText("9");
  lab->controllersField()->setText("none,mech-50");
  ASSERT_TRUE(lab->start());
  ASSERT_TRUE(waitFor([&] { return !lab->running() && !lab->result().rows.empty(); }, 120000));
  const QStringList study_cells = cells(w_->studyTable());
  const QStringList campaign_cells = cells(lab->table());
  ASSERT_EQ(w_->studyTable()->rowCount(), 2);
  ASSERT_EQ(lab->table()->rowCount(), 4);
  EXPECT_TRUE(w_->sessions().hasUnsavedChanges());
  QTemporaryDir dir;
  QString err;
  const QString file = dir.filePath("kept.nlsession");
  ASSERT_TRUE(w_->sessions().saveSessionTo(file, &err)) << err.toStdString();
  ASSERT_TRUE(w_->sessions().newSession(&err)) << err.toStdString();
  EXPECT_EQ(w_->studyTable()->rowCount(), 0);
  EXPECT_EQ(lab->table()->rowCount(), 0);
  ASSERT_TRUE(w_->sessions().openSession(file, &err)) << err.toStdString();
  EXPECT_EQ(cells(w_->studyTable()), study_cells);
  EXPECT_EQ(cells(lab->table()), campaign_cells);
  EXPECT_FALSE(study->running());
  EXPECT_FALSE(lab->running());
  // The runs are not kept: a row click says so instead of charting nothing.
  w_->studyTable()->cellClicked(0, 3);
  EXPECT_TRUE(w_->lastMessage().contains("run the study again")) << w_->lastMessage().toStdString();
  EXPECT_FALSE(lab->exportButton()->isEnabled());

  // A damaged table: the session opens without it, and the warning names the field.
  nlohmann::json doc = nlohmann::json::parse(readBytes(file).toStdString());
  doc["campaign"][0]["n"] = "two";
  const QString damaged = dir.filePath("damaged.nlsession");
  QFile out(damaged);
  ASSERT_TRUE(out.open(QIODevice::WriteOnly));
  out.write(QByteArray::fromStdString(doc.dump()));
  out.close();
  const int warnings = dialogs_->warnings;
  ASSERT_TRUE(w_->sessions().openSession(damaged, &err)) << err.toStdString();
  EXPECT_EQ(dialogs_->warnings, warnings + 1);
  EXPECT_TRUE(dialogs_->last_warning.contains("campaign[0].n")) << dialogs_->last_warning.toStdString();
  EXPECT_EQ(lab->table()->rowCount(), 0);
  EXPECT_EQ(cells(w_->studyTable()), study_cells);
  EXPECT_EQ(w_->selectedTarget(), 9);
}

TEST_F(MainWindowTest, IconsHelpAndEveryDockFromTheViewMenu) {
  EXPECT_FALSE(w_->windowIcon().isNull());
  const QList<QSize> sizes = applicationIcon().availableSizes();
  for (int s : {16, 32, 48, 64, 128, 256}) EXPECT_TRUE(sizes.contains(QSize(s, s))) << s;
  EXPECT_FALSE(w_->stepButton()->icon().isNull());
  EXPECT_FALSE(w_->runButton()->icon().isNull());
  EXPECT_FALSE(w_->pauseButton()->icon().isNull());
  EXPECT_FALSE(w_->resetButton()->icon().isNull());
  const QString about = aboutText();
  EXPECT_TRUE(about.contains(NEEDLELAB_VERSION_FOR_TESTS));
  EXPECT_TRUE(about.contains(QT_VERSION_STR));
  EXPECT_TRUE(about.contains("Eigen"));
  EXPECT_TRUE(about.contains("Resolved-Rate Controllers"));
  EXPECT_TRUE(about.contains("Licence"));
  // Every dock can be closed and reopened from View → Panels.
  for (QDockWidget* d : w_->findChildren<QDockWidget*>()) {
    SCOPED_TRACE(d->objectName().toStdString());
    d->close();
    EXPECT_FALSE(d->isVisible());
    d->toggleViewAction()->trigger();
    EXPECT_TRUE(d->isVisible());
    bool listed = false;
    for (QMenu* m : w_->findChildren<QMenu*>()) listed = listed || m->actions().contains(d->toggleViewAction());
    EXPECT_TRUE(listed);
  }
  // Every settings control says what it is.
  for (QWidget* c : w_->controllerPanel()->findChildren<QWidget*>()) {
    if (qobject_cast<QLineEdit*>(c) || qobject_cast<QComboBox*>(c) || qobject_cast<QPushButton*>(c) ||
        qobject_cast<QAbstractSpinBox*>(c) || qobject_cast<QToolButton*>(c)) {
      // A combo's or spin box's own line edit.
      if (qobject_cast<QComboBox*>(c->parent()) || qobject_cast<QAbstractSpinBox*>(c->parent())) continue;
      EXPECT_FALSE(c->toolTip().isEmpty()) << c->metaObject()->className() << " " << c->objectName().toStdString();
    }
  }
}

TEST_F(MainWindowTest, UnsavedWorkIsAutosavedAndANormalQuitRemovesIt) {
  EXPECT_GT(SessionController::autosaveIntervalS(), 0);
  // No changes: nothing to keep.
  w_->sessions().autosaveNow();
  EXPECT_FALSE(QFile::exists(w_->sessions().recoveryFile()));
  clickAtMm(45.0, 8.0);
  ASSERT_TRUE(w_->sessions().hasUnsavedChanges());
  w_->sessions().autosaveNow();
  ASSERT_TRUE(QFile::exists(w_->sessions().recoveryFile()));
  EXPECT_TRUE(w_->sessions().recoveryFile().startsWith(QString::fromLocal8Bit(qgetenv("XDG_DATA_HOME"))));
  EXPECT_EQ(loadSession(w_->sessions().recoveryFile().toStdString()), w_->sessions().session());
  // Quitting, the user discards the changes: the recovery file goes too.
  dialogs_->save_answers.push_back(Dialogs::Answer::kDiscard);
  EXPECT_TRUE(w_->close());
  EXPECT_FALSE(QFile::exists(w_->sessions().recoveryFile()));
}

TEST_F(MainWindowTest, TheWorkOfAWindowThatDiedIsOfferedAtTheNextStart) {
  // A process that is gone: a child that exited.
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  ASSERT_GT(dead, 0);
  waitpid(dead, nullptr, 0);
  Session lost = w_->sessions().session();
  Target t;
  t.id = 77;
  t.depth_mm = 50.0;
  t.y_mm = 3.0;
  lost.phantom.targets.push_back(t);
  QDir().mkpath(SessionController::recoveryDirectory());
  saveSession(lost, SessionController::recoveryFileOf(dead).toStdString());
  // Declined: the file is removed, the work in the window untouched.
  dialogs_->confirmations.push_back(false);
  EXPECT_FALSE(w_->sessions().offerRecovery());
  EXPECT_EQ(w_->phantom().findTarget(77), nullptr);
  EXPECT_FALSE(QFile::exists(SessionController::recoveryFileOf(dead)));
  // Accepted: the lost session is back, marked unsaved.
  saveSession(lost, SessionController::recoveryFileOf(dead).toStdString());
  dialogs_->confirmations.push_back(true);
  EXPECT_TRUE(w_->sessions().offerRecovery());
  ASSERT_NE(w_->phantom().findTarget(77), nullptr);
  EXPECT_TRUE(w_->sessions().hasUnsavedChanges());
  EXPECT_FALSE(QFile::exists(SessionController::recoveryFileOf(dead)));
  // A file of a process still running (ours) is never offered.
  dialogs_->confirmations.push_back(true);
  saveSession(lost, w_->sessions().recoveryFile().toStdString());
  const int asked = dialogs_->confirmed;
  EXPECT_FALSE(w_->sessions().offerRecovery());
  EXPECT_EQ(dialogs_->confirmed, asked);
  QFile::remove(w_->sessions().recoveryFile());
}

// The child half of the next test, run only by it: a real window process whose own timer
// autosaves the unsaved work (interval 1 s), then waits for its SIGKILL.
TEST(RecoveryChild, DISABLED_AutosavesAndWaitsToBeKilled) {
  QSettings().setValue("autosave/interval_s", 1);
  MainWindow w;
  QString err;
  ASSERT_TRUE(w.sessions().loadPhantomFile(kPhantom, &err)) << err.toStdString();
  w.show();
  ASSERT_TRUE(w.document().addTarget(47.5, 6.25));
  ASSERT_TRUE(waitFor([&] { return QFile::exists(w.sessions().recoveryFile()); }, 20000));
  std::cout << "autosaved " << w.sessions().recoveryFile().toStdString() << std::endl;
  QTest::qWait(120000);  // killed long before, or gone by itself if the parent died
  ADD_FAILURE() << "not killed within 120 s";
}

TEST_F(MainWindowTest, AWindowKilledWithSigkillHasItsWorkOfferedAtTheNextStart) {
  QProcess child;
  child.setProgram(QCoreApplication::applicationFilePath());
  child.setArguments({"--gtest_also_run_disabled_tests", "--gtest_filter=RecoveryChild.DISABLED_AutosavesAndWaitsToBeKilled"});
  child.setProcessChannelMode(QProcess::MergedChannels);
  child.start();
  ASSERT_TRUE(child.waitForStarted(10000));
  QByteArray out;
  ASSERT_TRUE(waitFor([&] {
    out += child.readAll();
    return out.contains("autosaved ") || child.state() == QProcess::NotRunning;
  }, 60000)) << out.toStdString();
  ASSERT_TRUE(out.contains("autosaved ")) << out.toStdString();
  const QString lost_file = SessionController::recoveryFileOf(child.processId());
  ASSERT_TRUE(QFile::exists(lost_file));
  ASSERT_EQ(::kill(static_cast<pid_t>(child.processId()), SIGKILL), 0);
  ASSERT_TRUE(child.waitForFinished(10000));
  EXPECT_EQ(child.exitStatus(), QProcess::CrashExit);
  EXPECT_TRUE(QFile::exists(lost_file));  // a kill runs no cleanup

  // The next start (this window) offers it; accepted, the killed window's target is back.
  const auto added = [&] {
    for (const Target& t : w_->phantom().targets) {
      if (std::abs(t.depth_mm - 47.5) < 1e-9 && std::abs(t.y_mm - 6.25) < 1e-9) return true;
    }
    return false;
  };
  ASSERT_FALSE(added());
  // One file per offer; under ctest -j another test's dead window may be offered first.
  for (int offers = 0; offers < 5 && QFile::exists(lost_file); ++offers) {
    dialogs_->confirmations.push_back(true);
    EXPECT_TRUE(w_->sessions().offerRecovery());
  }
  EXPECT_TRUE(added());
  EXPECT_TRUE(w_->sessions().hasUnsavedChanges());
  EXPECT_FALSE(QFile::exists(lost_file));
}

TEST_F(MainWindowTest, ExportPlanReportWritesAPdfAndItsCsv) {
  QTemporaryDir dir;
  dialogs_->save_files = {{dir.filePath("plan"), "PDF (*.pdf)"}};
  w_->action("export_report")->trigger();
  // The runs go on a worker: the window keeps its event loop, nothing is written yet.
  EXPECT_TRUE(w_->exports().reportJob().running());
  EXPECT_FALSE(QFile::exists(dir.filePath("plan.pdf")));
  ASSERT_TRUE(waitFor([&] { return !w_->exports().reportJob().running(); }, 60000));
  EXPECT_EQ(dialogs_->warnings, 0) << dialogs_->last_warning.toStdString();
  QFile pdf(dir.filePath("plan.pdf"));
  ASSERT_TRUE(pdf.open(QIODevice::ReadOnly)) << w_->lastMessage().toStdString();
  EXPECT_TRUE(pdf.read(5) == "%PDF-");
  QFile csv(dir.filePath("plan.csv"));
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(csv.readAll()).trimmed().split('\n');
  EXPECT_EQ(lines.size(), 13);  // header + the 12 targets
  EXPECT_TRUE(lines.front().startsWith("target,name,depth_mm"));
  EXPECT_TRUE(w_->lastMessage().contains("plan report written")) << w_->lastMessage().toStdString();
}

TEST_F(MainWindowTest, ThePlanReportRunsTheSessionsControllerAsTheWindowDoes) {
  // Example 5: mechanics-based with a minimum stretch of 0.95 on target 8, point
  // stabilisation. The report's row must be the window's run, not the unconstrained one.
  QString err;
  ASSERT_TRUE(w_->sessions().openExample(":/examples/5-minimum-stretch.nlsession", &err)) << err.toStdString();
  ASSERT_EQ(w_->selectedTarget(), 8);
  ASSERT_EQ(w_->document().task(), Task::kPointStabilization);
  ASSERT_EQ(w_->document().controller().min_stretch, 0.95);
  w_->action("run_pause")->trigger();
  ASSERT_TRUE(waitFor([&] { return w_->simulation().lastSnapshot().stop != StopReason::kRunning; }, 60000));
  ASSERT_TRUE(waitFor([&] { return static_cast<int>(w_->simulation().liveSteps().size()) == w_->simulation().lastSnapshot().total_steps; }));
  double window_min = 1.0;
  for (const StepRecord& r : w_->simulation().liveSteps()) window_min = std::min(window_min, r.min_stretch);
  const int window_steps = static_cast<int>(w_->simulation().liveSteps().size());
  EXPECT_GT(window_min, 0.9);  // the constraint acted (the plain run reaches 0.86)

  QTemporaryDir dir;
  dialogs_->save_files = {{dir.filePath("plan.pdf"), "PDF (*.pdf)"}};
  w_->action("export_report")->trigger();
  ASSERT_TRUE(waitFor([&] { return !w_->exports().reportJob().running(); }, 120000));
  EXPECT_EQ(dialogs_->warnings, 0) << dialogs_->last_warning.toStdString();
  const QStringList lines = QString::fromUtf8(readBytes(dir.filePath("plan.csv"))).trimmed().split('\n');
  ASSERT_GT(lines.size(), 1);
  const QStringList header = lines.front().split(',');
  const int at_stretch = header.indexOf("point_min_stretch");
  const int at_settings = header.indexOf("controller_settings");
  ASSERT_GE(at_stretch, 0);
  ASSERT_GE(at_settings, 0);
  bool found = false;
  for (const QString& line : lines) {
    if (!line.startsWith("8,")) continue;
    found = true;
    // No field before these holds a comma (names and holes are quoted without one here).
    const QStringList cells = line.split(',');
    EXPECT_NEAR(cells.value(at_stretch).toDouble(), window_min, 1e-7) << line.toStdString();
    EXPECT_TRUE(cells.value(at_settings).contains("min_stretch=0.95")) << line.toStdString();
  }
  EXPECT_TRUE(found);
  EXPECT_GT(window_steps, 0);
}

TEST_F(MainWindowTest, ACancelledPlanReportWritesNothing) {
  QTemporaryDir dir;
  dialogs_->save_files = {{dir.filePath("plan.pdf"), "PDF (*.pdf)"}};
  int done = 0, total = 0;
  QObject::connect(&w_->exports().reportJob(), &BackgroundJob::progressed, [&](int d, int t) {
    done = d;
    total = t;
  });
  w_->action("export_report")->trigger();
  ASSERT_TRUE(w_->exports().reportJob().running());
  EXPECT_FALSE(w_->action("export_report")->isEnabled());  // one report at a time
  auto* progress = w_->findChild<QProgressDialog*>();
  ASSERT_NE(progress, nullptr);
  emit progress->canceled();  // its Cancel button
  ASSERT_TRUE(waitFor([&] { return !w_->exports().reportJob().running(); }, 60000));
  EXPECT_TRUE(w_->action("export_report")->isEnabled());
  // The runs stopped early: the 12 plans and 48 runs did not all finish.
  EXPECT_TRUE(total == 0 || done < total) << done << " of " << total;
  EXPECT_EQ(dialogs_->warnings, 0) << dialogs_->last_warning.toStdString();
  EXPECT_FALSE(QFile::exists(dir.filePath("plan.pdf")));
  EXPECT_FALSE(QFile::exists(dir.filePath("plan.csv")));
  EXPECT_TRUE(w_->lastMessage().contains("cancelled")) << w_->lastMessage().toStdString();
}

TEST_F(MainWindowTest, APlanReportAsksBeforeReplacingTheCsvBesideIt) {
  QTemporaryDir dir;
  ASSERT_NO_FATAL_FAILURE(writeBytes(dir.filePath("plan.csv"), "someone's table\n"));
  // Declined: nothing starts, the old CSV stays, no PDF.
  dialogs_->save_files = {{dir.filePath("plan.pdf"), "PDF (*.pdf)"}};
  dialogs_->confirmations = {false};
  w_->action("export_report")->trigger();
  EXPECT_FALSE(w_->exports().reportJob().running());
  EXPECT_FALSE(QFile::exists(dir.filePath("plan.pdf")));
  EXPECT_EQ(readBytes(dir.filePath("plan.csv")), QByteArray("someone's table\n"));
  // Accepted: both are written.
  dialogs_->save_files = {{dir.filePath("plan.pdf"), "PDF (*.pdf)"}};
  dialogs_->confirmations = {true};
  w_->action("export_report")->trigger();
  ASSERT_TRUE(waitFor([&] { return !w_->exports().reportJob().running(); }, 60000));
  EXPECT_TRUE(QFile::exists(dir.filePath("plan.pdf")));
  EXPECT_TRUE(readBytes(dir.filePath("plan.csv")).startsWith("target,name,depth_mm"));
}

TEST_F(MainWindowTest, AMultiFrameDicomIsImportedAtTheFrameTheUserChooses) {
  QTemporaryDir dir;
  const std::string file = dir.filePath("cine.dcm").toStdString();
  {
    // Three 2 × 1 frames: frame k is 100 k and 100 k + 10, shown through the identity window.
    DcmFileFormat ff;
    DcmDataset* ds = ff.getDataset();
    ds->putAndInsertString(DCM_SOPClassUID, UID_UltrasoundMultiframeImageStorage);
    ds->putAndInsertString(DCM_SOPInstanceUID, "1.2.826.0.1.3680043.2.1143.40");
    ds->putAndInsertString(DCM_PhotometricInterpretation, "MONOCHROME2");
    ds->putAndInsertUint16(DCM_SamplesPerPixel, 1);
    ds->putAndInsertUint16(DCM_Rows, 1);
    ds->putAndInsertUint16(DCM_Columns, 2);
    ds->putAndInsertUint16(DCM_BitsAllocated, 8);
    ds->putAndInsertUint16(DCM_BitsStored, 8);
    ds->putAndInsertUint16(DCM_HighBit, 7);
    ds->putAndInsertUint16(DCM_PixelRepresentation, 0);
    ds->putAndInsertString(DCM_NumberOfFrames, "3");
    ds->putAndInsertString(DCM_WindowCenter, "128");
    ds->putAndInsertString(DCM_WindowWidth, "256");
    const Uint8 px[6] = {0, 10, 100, 110, 200, 210};
    ds->putAndInsertUint8Array(DCM_PixelData, px, 6);
    ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  }
  // Asked which frame, the user cancels: nothing changes and nothing is said.
  const int warnings = dialogs_->warnings;
  dialogs_->open_files = {QString::fromStdString(file)};
  w_->action("import_image")->trigger();
  EXPECT_FALSE(w_->phantom().background.has_value());
  EXPECT_EQ(dialogs_->warnings, warnings);
  // Frame 2 chosen: the phantom names it, the view shows it, and a save keeps it.
  dialogs_->open_files = {QString::fromStdString(file)};
  dialogs_->numbers = {2.0};
  w_->action("import_image")->trigger();
  ASSERT_TRUE(w_->phantom().background.has_value());
  EXPECT_EQ(w_->phantom().background->frame, 2);
  const QImage& shown = w_->sliceView()->backgroundImage().image;
  ASSERT_EQ(shown.width(), 2);
  EXPECT_EQ(qGray(shown.pixel(0, 0)), 200);
  EXPECT_EQ(qGray(shown.pixel(1, 0)), 210);
  // Undo goes back to no image; redo shows frame 2 again, read anew.
  w_->undoStack()->undo();
  EXPECT_FALSE(w_->phantom().background.has_value());
  w_->undoStack()->redo();
  EXPECT_EQ(qGray(w_->sliceView()->backgroundImage().image.pixel(0, 0)), 200);
}

TEST_F(MainWindowTest, ASliceImageSitsAtTrueScaleAndIsScaledMovedAndSavedWithThePlan) {
  QTemporaryDir dir;
  QImage png(200, 100, QImage::Format_RGB32);
  png.fill(Qt::gray);
  ASSERT_TRUE(png.save(dir.filePath("us.png")));
  // Known spacing and origin: pixel (i, j) lands at (x0 + i·sx, y0 − j·sy), also exaggerated.
  Phantom p = w_->phantom();
  p.background = BackgroundImage{dir.filePath("us.png").toStdString(), true, {{0.2, 0.3}}, {{-5.0, 12.0}}, 0.6};
  QString error;
  ASSERT_TRUE(w_->document().editPhantom(p, "image", Document::kKeepSelection, &error)) << error.toStdString();
  SliceView* v = w_->sliceView();
  ASSERT_NE(v->backgroundItem(), nullptr) << v->backgroundError().toStdString();
  for (double factor : {1.0, 5.0}) {
    v->setLateralExaggeration(factor);
    for (auto [i, j] : {std::pair{0, 0}, std::pair{100, 40}, std::pair{199, 99}}) {
      const QPointF drawn = v->backgroundItem()->mapToScene(QPointF(i + 0.5, j + 0.5));
      const std::array<double, 2> mm = backgroundPixelToMm(*p.background, i, j);
      const QPointF expected = v->toScene(mm[0], mm[1]);
      EXPECT_NEAR(drawn.x(), expected.x(), 1e-9) << i << "," << j;
      EXPECT_NEAR(drawn.y(), expected.y(), 1e-9) << i << "," << j;
    }
  }
  v->setLateralExaggeration(1.0);
  EXPECT_NEAR(v->backgroundItem()->opacity(), 0.6, 1e-12);
  // Two clicks 20 mm apart at the present scale are said to be 10 mm apart: half the spacing,
  // the first point in place.
  const std::size_t targets = w_->phantom().targets.size();
  w_->action("image_scale")->trigger();
  dialogs_->numbers = {10.0};
  clickAtMm(10.0, 0.0);
  clickAtMm(30.0, 0.0);
  EXPECT_EQ(w_->phantom().targets.size(), targets);  // the clicks were the tool's, not new targets
  ASSERT_TRUE(w_->phantom().background.has_value());
  const BackgroundImage& scaled = *w_->phantom().background;
  EXPECT_NEAR(scaled.pixel_spacing_mm[0], 0.1, 1e-3);
  EXPECT_NEAR(scaled.pixel_spacing_mm[1], 0.15, 1e-3);
  const double i10 = (10.0 - scaled.origin_mm[0]) / scaled.pixel_spacing_mm[0];
  EXPECT_NEAR(i10, (10.0 + 5.0) / 0.2, 0.5);  // the first point is still over the same pixel
  w_->undoStack()->undo();
  EXPECT_DOUBLE_EQ(w_->phantom().background->pixel_spacing_mm[0], 0.2);
  // A drag with the move tool moves the origin by the drag.
  w_->action("image_move")->trigger();
  ASSERT_EQ(v->tool(), SliceView::Tool::kMoveImage);
  const QPoint from = v->mapFromScene(v->toScene(20.0, 0.0)), to = v->mapFromScene(v->toScene(30.0, 5.0));
  QTest::mousePress(v->viewport(), Qt::LeftButton, {}, from);
  QTest::mouseMove(v->viewport(), to);
  QTest::mouseRelease(v->viewport(), Qt::LeftButton, {}, to);
  EXPECT_NEAR(w_->phantom().background->origin_mm[0], -5.0 + 10.0, 0.5);
  EXPECT_NEAR(w_->phantom().background->origin_mm[1], 12.0 + 5.0, 0.5);
  w_->action("image_move")->trigger();
  EXPECT_EQ(v->tool(), SliceView::Tool::kTargets);
  // The opacity slider.
  w_->findChild<QSlider*>("image_opacity")->setValue(30);
  EXPECT_NEAR(w_->phantom().background->opacity, 0.3, 1e-12);
  // Saved with the plan, relative to it, and shown again when it is opened.
  dialogs_->save_files = {{dir.filePath("plan.nlsession"), "NeedleLab session (*.nlsession)"}};
  w_->action("save_session_as")->trigger();
  QFile saved(dir.filePath("plan.nlsession"));
  ASSERT_TRUE(saved.open(QIODevice::ReadOnly));
  EXPECT_TRUE(saved.readAll().contains("\"file\": \"us.png\""));
  const Session back = loadSession(dir.filePath("plan.nlsession").toStdString());
  ASSERT_TRUE(back.phantom.background.has_value());
  EXPECT_EQ(back.phantom.background->file, dir.filePath("us.png").toStdString());
}

TEST_F(MainWindowTest, ImportingASliceImageGuessesAScaleAndABadOneKeepsThePlan) {
  QTemporaryDir dir;
  QImage png(300, 150, QImage::Format_RGB32);
  png.fill(Qt::darkGray);
  ASSERT_TRUE(png.save(dir.filePath("gel.jpg")));
  dialogs_->open_files = {dir.filePath("gel.jpg")};
  w_->action("import_image")->trigger();
  ASSERT_TRUE(w_->phantom().background.has_value()) << dialogs_->last_warning.toStdString();
  const BackgroundImage& b = *w_->phantom().background;
  // As wide as the tissue (75.5 mm), the left edge at the skin, centred on the axis.
  EXPECT_NEAR(b.pixel_spacing_mm[0] * 300, 75.5, 1e-9);
  EXPECT_NEAR(b.origin_mm[0] - 0.5 * b.pixel_spacing_mm[0], 0.0, 1e-12);
  EXPECT_NEAR(b.origin_mm[1] - 149 * b.pixel_spacing_mm[1] / 2, 0.0, 1e-12);
  EXPECT_TRUE(w_->lastMessage().contains("Set slice image scale")) << w_->lastMessage().toStdString();
  // A corrupt DICOM: refused with the file and the reason; the plan as it was.
  ASSERT_NO_FATAL_FAILURE(
      writeBytes(dir.filePath("bad.dcm"), QByteArray(128, '\0') + "DICM" + QByteArray(40, '\x7f')));
  const Phantom before = w_->phantom();
  dialogs_->open_files = {dir.filePath("bad.dcm")};
  w_->action("import_image")->trigger();
  EXPECT_EQ(dialogs_->warnings, 1);
  EXPECT_TRUE(dialogs_->last_warning.contains("bad.dcm")) << dialogs_->last_warning.toStdString();
  EXPECT_EQ(w_->phantom(), before);
}

TEST(SliceViewMotion, MovingTissueIsDrawnWhereItIsWithItsPlannedPlaceFaint) {
  // The drifting-gland scenario with the tip past the ramp: the prostate's tissue 3 mm
  // toward +y. Its outline and the targets in it are drawn there; the planned places faint.
  const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/scenarios/drift-lateral.json");
  ASSERT_FALSE(p.scene.motion.empty());
  SliceView view;
  view.resize(800, 500);
  view.setPhantom(p);
  const auto organ = [&](const std::string& key) -> const QGraphicsPolygonItem* {
    for (QGraphicsItem* item : view.scene()->items()) {
      if (item->data(1).toString().toStdString() == key) return dynamic_cast<QGraphicsPolygonItem*>(item);
    }
    return nullptr;
  };
  const auto dotOf = [&](int id, bool planned) -> const QGraphicsItem* {
    for (QGraphicsItem* item : view.scene()->items()) {
      const bool is_planned = item->data(1).toString() == QString("planned target %1").arg(id);
      if ((planned && is_planned) || (!planned && item->data(0).isValid() && item->data(0).toInt() == id)) return item;
    }
    return nullptr;
  };
  const QGraphicsPolygonItem* prostate = organ("organ:prostate");
  const QGraphicsPolygonItem* planned = organ("planned:prostate");
  ASSERT_NE(prostate, nullptr);
  ASSERT_NE(planned, nullptr);
  const QPointF at_plan = prostate->polygon().boundingRect().center();
  EXPECT_FALSE(planned->isVisible());
  const Target& nine = *p.findTarget(9);
  ASSERT_TRUE(p.scene.tissue.layers.back().name == "prostate" && nine.depth_mm > 20.5);
  ASSERT_NE(dotOf(9, false), nullptr);
  ASSERT_NE(dotOf(9, true), nullptr);
  EXPECT_EQ(dotOf(9, false)->pos(), view.toScene(nine.depth_mm, nine.y_mm));

  SliceOverlay o;
  o.motion = motionAt(p.scene.tissue.layers, p.scene.motion, 60.0);
  view.setOverlay(o);
  const QPointF lateral = view.toScene(0.0, 3.0) - view.toScene(0.0, 0.0);
  const QPointF moved = prostate->polygon().boundingRect().center() - at_plan;
  EXPECT_NEAR(moved.x(), lateral.x(), 1e-9);
  EXPECT_NEAR(moved.y(), lateral.y(), 1e-6);
  EXPECT_TRUE(planned->isVisible());
  EXPECT_EQ(planned->polygon().boundingRect().center(), at_plan);
  const QPointF dot = dotOf(9, false)->pos();
  EXPECT_NEAR(QLineF(dot, view.toScene(nine.depth_mm, nine.y_mm + 3.0)).length(), 0.0, 1e-6);
  EXPECT_TRUE(dotOf(9, true)->isVisible());
  EXPECT_EQ(dotOf(9, true)->pos(), view.toScene(nine.depth_mm, nine.y_mm));

  // Without motion (a new run, a phantom that does not move) everything is back as planned.
  view.setOverlay(SliceOverlay{});
  EXPECT_EQ(prostate->polygon().boundingRect().center(), at_plan);
  EXPECT_FALSE(planned->isVisible());
  EXPECT_FALSE(dotOf(9, true)->isVisible());
  EXPECT_EQ(dotOf(9, false)->pos(), view.toScene(nine.depth_mm, nine.y_mm));
}

TEST(RunChartsMotion, TheTipChartShowsTheAimCarriedByTheTissue) {
  // Three steps in a moving tissue: the chart draws what the controller aimed at (the
  // desired tip of each step, moved with its layer) beside the planned path.
  ChartRun run;
  run.label = "drifting gland";
  run.desired_path = {TipState(10.0, 0.0, 0.0), TipState(20.0, 0.0, 0.0)};
  run.steps.resize(3);
  for (int n = 0; n < 3; ++n) {
    run.steps[n].step = n;
    run.steps[n].y_after = TipState(n + 1.0, 0.0, 0.0);
    run.steps[n].y_desired = TipState(n + 1.0, 0.5 * n, 0.0);
    run.steps[n].motion = {{"prostate", 0.5 * n, 0.0, std::nullopt}};
  }
  RunCharts charts;
  charts.show({run});
  EXPECT_EQ(charts.tip().pointCount("aim0"), 3);
  EXPECT_EQ(charts.tip().pointCount("desired0"), 2);
  for (StepRecord& r : run.steps) r.motion.clear();  // a still tissue: the plan is the aim
  charts.show({run});
  EXPECT_EQ(charts.tip().pointCount("aim0"), -1);  // no such series
}

TEST(RunChartsBevel, TheTipChartMarksWhereTheBevelTurned) {
  // Three steps, the bevel turned in the second (twice) and the third: two marks, at the
  // tips after those steps; a run that never turns has no such series.
  ChartRun run;
  run.label = "bevel steering";
  run.steps.resize(3);
  const int flips[3] = {0, 2, 3};
  for (int n = 0; n < 3; ++n) {
    run.steps[n].step = n;
    run.steps[n].y_after = TipState(n + 1.0, 0.1 * n, 0.0);
    run.steps[n].bevel_flips = flips[n];
  }
  const QVector<QPointF> marks = bevelFlipMarks(run.steps);
  ASSERT_EQ(marks.size(), 2);
  EXPECT_EQ(marks[0], QPointF(2.0, 0.1));
  EXPECT_EQ(marks[1], QPointF(3.0, 0.2));
  RunCharts charts;
  charts.show({run});
  EXPECT_EQ(charts.tip().pointCount("flips0"), 2);
  for (StepRecord& r : run.steps) r.bevel_flips = 0;
  charts.show({run});
  EXPECT_EQ(charts.tip().pointCount("flips0"), -1);  // no such series
}

TEST_F(MainWindowTest, ThePhantomEditorEditsEveryRowOfTheFieldTables) {
  // Each row of the needle, template, bevel and tissue-model tables is a row of the editor,
  // each row of the layer table a column: a valid new value typed into its cell is the
  // phantom's.
  auto* editor = w_->findChild<PhantomEditor*>();
  ASSERT_NE(editor, nullptr);
  QTableWidget* params = editor->parameterTable();
  const std::vector<PhantomField>& rows = phantomFields();
  ASSERT_EQ(params->rowCount(), static_cast<int>(rows.size()));
  const auto editRows = [&](const auto& fields, auto record) {
    for (const auto& f : fields) {
      int row = -1;
      for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
        if (std::string(rows[r].key) == f.key && std::string(rows[r].label) == f.label) row = r;
      }
      ASSERT_GE(row, 0) << f.key << " is not in the editor";
      Phantom want = w_->phantom();
      ASSERT_TRUE(needlelab::testing::nudgeField(want.scene, want.scene.*record, f)) << f.key;
      params->item(row, 0)->setText(QString::number(rows[row].get(want.scene), 'g', 17));
      EXPECT_EQ(w_->phantom().scene, want.scene) << f.key << ": " << w_->lastMessage().toStdString();
    }
  };
  editRows(needleFields(), &Scene::needle);
  editRows(templateFields(), &Scene::needle_template);
  editRows(bevelFields(), &Scene::bevel);
  editRows(tissueModelFields(), &Scene::tissue);

  QTableWidget* layers = editor->layerTable();
  ASSERT_EQ(layers->columnCount(), static_cast<int>(layerFields().size()));
  for (int c = 0; c < layers->columnCount(); ++c) {
    const RecordField<Layer>& f = layerFields()[c];
    Phantom want = w_->phantom();
    ASSERT_TRUE(needlelab::testing::nudgeField(want.scene, want.scene.tissue.layers[1], f)) << f.key;
    const QString text = std::visit(
        [&](auto m) {
          const auto& v = want.scene.tissue.layers[1].*m;
          if constexpr (std::is_same_v<std::remove_cvref_t<decltype(v)>, std::string>) {
            return QString::fromStdString(v);
          } else {
            return QString::number(static_cast<double>(v), 'g', 17);
          }
        },
        f.member);
    layers->item(1, c)->setText(text);
    EXPECT_EQ(w_->phantom().scene.tissue.layers[1], want.scene.tissue.layers[1])
        << f.key << ": " << w_->lastMessage().toStdString();
  }
}


// ---------------------------------------------------------------------------------------
// Docks readable at 1280×800 (issue 23)

namespace {
/// The window at a laptop's size, its left docks at their minimum width, `dock` raised.
void showAtLaptopSize(MainWindow* w, const char* dock) {
  w->resize(1280, 800);
  auto* d = w->findChild<QDockWidget*>(dock);
  ASSERT_NE(d, nullptr);
  d->show();
  d->raise();
  w->resizeDocks({d}, {280}, Qt::Horizontal);
  for (int i = 0; i < 5; ++i) QApplication::processEvents();
}
}  // namespace

TEST_F(MainWindowTest, AtLaptopSizeTheLayersTableShowsItsRowsAndKeepsTheNamesWhenScrolled) {
  showAtLaptopSize(w_.get(), "phantom");
  QTableWidget* layers = w_->phantomEditor()->layerTable();
  ASSERT_GE(layers->rowCount(), 5);
  // Every one of the prostate's five layers in view without scrolling.
  for (int r = 0; r < 5; ++r) {
    const QRect cell = layers->visualRect(layers->model()->index(r, 1));
    EXPECT_TRUE(layers->viewport()->rect().contains(cell)) << "row " << r << " at y " << cell.y()
                                                           << ", viewport height " << layers->viewport()->height();
  }
  // The dock is narrower than the columns: scrolled to the last one, the names are still there.
  ASSERT_GT(layers->horizontalHeader()->length(), layers->viewport()->width());
  layers->scrollTo(layers->model()->index(0, layers->columnCount() - 1));
  QApplication::processEvents();
  ASSERT_GT(layers->horizontalScrollBar()->value(), 0);
  for (int r = 0; r < 5; ++r) {
    const int y = layers->visualRect(layers->model()->index(r, 1)).center().y();
    const QPoint at = layers->viewport()->mapTo(w_.get(), QPoint(8, y));
    QWidget* under = w_->childAt(at);
    ASSERT_NE(under, nullptr);
    auto* view = qobject_cast<QTableView*>(under->parentWidget());
    ASSERT_NE(view, nullptr) << under->metaObject()->className();
    const QModelIndex shown = view->indexAt(under->mapFrom(w_.get(), at));
    EXPECT_EQ(shown.column(), 0) << "row " << r;
    EXPECT_EQ(shown.data().toString().toStdString(), w_->phantom().scene.tissue.layers[r].name);
  }
  // The frozen names edit the same document: a rename there is a rename.
  layers->item(0, 0)->setText("epidermis");
  EXPECT_EQ(w_->phantom().scene.tissue.layers[0].name, "epidermis");
}

TEST_F(MainWindowTest, AtLaptopSizeTheSelectedTargetsWarningsAreShownInFullUnderTheTable) {
  showAtLaptopSize(w_.get(), "targets");
  waitForPlan();
  auto* label = w_->targetsPanel()->findChild<QLabel*>("target_warnings");
  ASSERT_NE(label, nullptr);
  EXPECT_FALSE(label->isVisible());  // target 9 has none at the default margin
  w_->targetsPanel()->organMarginBox()->setValue(20.0);
  ASSERT_TRUE(waitFor([&] { return !w_->simulation().targetChecks().at(9).warnings.empty(); }, 20000));
  ASSERT_TRUE(waitFor([&] { return label->isVisible(); }, 5000));
  const std::string warning = warningText(w_->simulation().targetChecks().at(9).warnings.front());
  EXPECT_TRUE(label->text().contains(QString::fromStdString(warning))) << label->text().toStdString();
  // Wrapped within the dock's width, not cut like the table's last column.
  QApplication::processEvents();
  const QRect in_panel(label->mapTo(w_->targetsPanel(), QPoint(0, 0)), label->size());
  EXPECT_TRUE(w_->targetsPanel()->rect().contains(in_panel));
  EXPECT_GE(label->height(), label->heightForWidth(label->width()));
  // And the row is marked where it shows: the warning icon on its number, the text its tooltip.
  QTableWidget* t = w_->targetsPanel()->table();
  for (int r = 0; r < t->rowCount(); ++r) {
    if (t->item(r, 0)->data(Qt::UserRole).toInt() != 9) continue;
    EXPECT_FALSE(t->item(r, 0)->icon().isNull());
    EXPECT_TRUE(t->item(r, 0)->toolTip().contains(QString::fromStdString(warning)));
  }
}

TEST_F(MainWindowTest, AtLaptopSizeTheJacobiansFitTheControllerDocksWidth) {
  showAtLaptopSize(w_.get(), "controller");
  step(1);
  w_->simulation().renderFrame();
  w_->controllerPanel()->findChild<QToolButton*>("jacobians_toggle")->setChecked(true);
  QApplication::processEvents();
  QLabel* jac = nullptr;
  for (QLabel* l : w_->controllerPanel()->findChildren<QLabel*>()) {
    if (l->text().startsWith("rows x, y, slope")) jac = l;
  }
  ASSERT_NE(jac, nullptr);
  ASSERT_TRUE(jac->isVisible());
  // The dock scrolls up and down only: all of the text within its viewport's width.
  auto* scroll = qobject_cast<QScrollArea*>(w_->findChild<QDockWidget*>("controller")->widget());
  ASSERT_NE(scroll, nullptr);
  EXPECT_LE(jac->mapTo(scroll->viewport(), QPoint(0, 0)).x() + jac->sizeHint().width(), scroll->viewport()->width())
      << jac->text().toStdString();
}

TEST_F(MainWindowTest, TheCalibrateDialogFitsTheScreenAndScrollsInside) {
  CalibrateDialog* d = w_->calibrateDialog();
  d->show();
  QApplication::processEvents();
  const QRect available = d->screen()->availableGeometry();
  EXPECT_LE(d->height(), 0.85 * available.height()) << d->height() << " of " << available.height();
  EXPECT_LE(d->width(), available.width());
  auto* scroll = d->findChild<QScrollArea*>("calibrate_scroll");
  ASSERT_NE(scroll, nullptr);
  EXPECT_TRUE(scroll->widget()->isAncestorOf(d->findChild<QPlainTextEdit*>()));
  d->close();
}

TEST_F(MainWindowTest, NewSessionAsksFirstThenOpensAnUnsavedProstateSession) {
  ASSERT_NE(w_->action("new_session"), nullptr);
  EXPECT_EQ(w_->action("new_session")->shortcut(), QKeySequence(QKeySequence::New));
  // Some work: a session of the user's, a target added and a setting changed.
  QTemporaryDir dir;
  ASSERT_TRUE(w_->sessions().saveSessionTo(dir.filePath("mine.nlsession"), nullptr));
  clickAtMm(45.0, 8.0);
  ASSERT_TRUE(w_->isWindowModified());
  const Session before = w_->sessions().session();
  ASSERT_EQ(before.phantom.targets.size(), 13u);
  // Cancel: the work stays as it is.
  dialogs_->save_answers = {Dialogs::Answer::kCancel};
  w_->action("new_session")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 1);
  EXPECT_EQ(w_->sessions().session(), before);
  EXPECT_EQ(w_->document().filePath(), dir.filePath("mine.nlsession"));
  // Discard: a new session on the bundled prostate phantom, no file, nothing unsaved.
  dialogs_->save_answers = {Dialogs::Answer::kDiscard};
  w_->action("new_session")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 2);
  EXPECT_EQ(w_->phantom(), loadPhantom(kPhantom.toStdString()));
  EXPECT_TRUE(w_->document().filePath().isEmpty());
  EXPECT_TRUE(w_->sessions().session().runs.empty());
  EXPECT_FALSE(w_->isWindowModified());
  EXPECT_FALSE(w_->windowTitle().contains("mine.nlsession")) << w_->windowTitle().toStdString();
  // Nothing unsaved now: no question the next time.
  w_->action("new_session")->trigger();
  EXPECT_EQ(dialogs_->asked_to_save, 2);
}

}  // namespace
}  // namespace needlelab::ui
