#include "main_window.h"
#include "scenario_menu.h"

#include <QAction>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDateTime>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLocale>
#include <QMap>
#include <QMenuBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTextBrowser>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <algorithm>

#include "background_job.h"
#include "calibrate_dialog.h"
#include "igtl_server_dialog.h"
#include "dialogs.h"
#include "document.h"
#include "export_service.h"
#include "help.h"
#include "panels/charts_panel.h"
#include "panels/controller_panel.h"
#include "panels/panel_factories.h"
#include "panels/phantom_editor.h"
#include "panels/robustness_panel.h"
#include "panels/study_panel.h"
#include "panels/targets_panel.h"
#include "session_controller.h"
#include "simulation_presenter.h"
#include "slice_image_editor.h"
#include "slice_view.h"

namespace needlelab::ui {

namespace {

/// The docks' arrangement saved between sessions; a new arrangement raises it, so that an old
/// saved one is not restored over it.
constexpr int kDockLayoutVersion = 2;

/// The dock of a registered panel, made as its factory says.
QDockWidget* makeDock(QMainWindow* w, const PanelFactory& f, QWidget* panel) {
  auto* d = new QDockWidget(QCoreApplication::translate("PanelFactory", f.title), w);
  d->setObjectName(f.id);
  if (*f.tooltip != '\0') d->setToolTip(QCoreApplication::translate("PanelFactory", f.tooltip));
  if (f.scrolling == PanelFactory::Scrolling::kNone) {
    d->setWidget(panel);
  } else {
    auto* area = new QScrollArea;
    area->setWidget(panel);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    d->setWidget(area);
    if (f.scrolling == PanelFactory::Scrolling::kVertical) {
      area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
      d->setMinimumWidth(panel->minimumSizeHint().width() + area->verticalScrollBar()->sizeHint().width() + 6);
    }
  }
  if (f.min_width > 0) d->setMinimumWidth(f.min_width);
  return d;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), doc_(new Document(this)), dialogs_(std::make_unique<Dialogs>()) {
  setWindowIcon(applicationIcon());
  view_ = new SliceView(this);
  setCentralWidget(view_);
  buildDocks();

  // The parts that do the work.
  sim_ = std::make_unique<SimulationPresenter>(
      *doc_, SimulationPresenter::Views{view_, &charts(), controller_, targets_});
  sessions_ = std::make_unique<SessionController>(*doc_, *sim_, this, dialogs_);
  exports_ = std::make_unique<ExportService>(
      ExportService::Sources{doc_, sim_.get(), &charts(), view_, study_}, this, dialogs_);
  image_ = std::make_unique<SliceImageEditor>(*doc_, *view_, this, dialogs_);
  robustness_->setDialogs(dialogs_);
  for (QObject* part : {static_cast<QObject*>(sim_.get()), static_cast<QObject*>(sessions_.get()),
                        static_cast<QObject*>(exports_.get()), static_cast<QObject*>(image_.get())}) {
    connect(part, SIGNAL(message(QString)), this, SLOT(setMessage(QString)));
  }
  buildMenus();
  buildStatusBar();

  // The panels ask the simulation; the study shows its runs on the charts.
  connect(sim_.get(), &SimulationPresenter::keptRunsNote, findChild<ChartsPanel*>(), &ChartsPanel::setNote);
  connect(targets_, &TargetsPanel::organMarginChanged, sim_.get(), &SimulationPresenter::setOrganMarginMm);
  connect(controller_, &ControllerPanel::stepRequested, sim_.get(), &SimulationPresenter::step);
  connect(controller_, &ControllerPanel::runRequested, sim_.get(), &SimulationPresenter::run);
  connect(controller_, &ControllerPanel::pauseRequested, sim_.get(), &SimulationPresenter::pause);
  connect(controller_, &ControllerPanel::resetRequested, sim_.get(), &SimulationPresenter::reset);
  // A study row: its target selected, its task (and the clicked cell's controller) in the
  // controller dock, its runs on the charts, raised.
  connect(study_, &StudyPanel::runsSelected, this, [this](const std::vector<RunResult>& runs, const QString& what, int chosen) {
    doc_->selectTarget(runs.front().plan.target.id);
    const ControllerSettings settings = chosen >= 0 ? runs[chosen].settings : doc_->controller();
    doc_->editController(runs.front().task, settings, tr("controller of the study row"));
    sim_->showStudyRuns(runs);
    if (auto* charts = findChild<QDockWidget*>("charts")) {
      charts->show();
      charts->raise();
    }
    setMessage(what);
  });

  // The title follows the document, its file and the live run.
  connect(doc_, &Document::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc_, &Document::filePathChanged, this, &MainWindow::updateTitle);
  connect(sim_.get(), &SimulationPresenter::liveRunChanged, this, &MainWindow::updateTitle);
  connect(sessions_.get(), &SessionController::titleChanged, this, &MainWindow::updateTitle);
  connect(sessions_.get(), &SessionController::opened, this, [this] {
    showNotes();
    view_->fitAll();
  });

  // The slice view asks for plan edits.
  connect(view_, &SliceView::addTargetRequested, this, [this](double x, double y) {
    QString said;
    doc_->addTarget(x, y, &said);
    setMessage(said);
  });
  connect(view_, &SliceView::moveTargetRequested, this, [this](int id, double x, double y) {
    QString why;
    if (!doc_->moveTarget(id, x, y, &why)) {
      setMessage(why);
      view_->setPhantom(doc_->phantom());  // the dragged target back where it is
    }
  });
  connect(view_, &SliceView::deleteTargetRequested, this, [this](int id) { targets_->deleteTarget(id); });
  connect(view_, &SliceView::targetSelected, doc_, &Document::selectTarget);

  // Size: the last one, clamped to the screen; at first start most of the screen.
  QSettings settings;
  const QRect avail = screen() ? screen()->availableGeometry() : QRect(0, 0, 1600, 1000);
  const bool restored = restoreGeometry(settings.value("window/geometry").toByteArray());
  if (!restoreState(settings.value("window/state").toByteArray(), kDockLayoutVersion) || !restored) {
    const QSize first(std::min(1600, avail.width() * 95 / 100), std::min(1000, avail.height() * 92 / 100));
    resize(first);
    move(avail.center() - QPoint(first.width() / 2, first.height() / 2));
    auto* targets = findChild<QDockWidget*>("targets");
    auto* controller = findChild<QDockWidget*>("controller");
    auto* charts = findChild<QDockWidget*>("charts");
    resizeDocks({targets, controller}, {first.width() * 22 / 100, first.width() * 25 / 100}, Qt::Horizontal);
    resizeDocks({charts}, {first.height() * 40 / 100}, Qt::Vertical);
    targets->raise();
  }
  clampToScreen();
  updateTitle();
}

MainWindow::~MainWindow() {
  study_->cancel();
  robustness_->cancel();
  // The parts go before the docks they render into (the simulation thread stops here).
  image_.reset();
  exports_.reset();
  sessions_.reset();
  sim_.reset();
}

void MainWindow::clampToScreen() {
  const QRect avail = screen() ? screen()->availableGeometry() : QRect(0, 0, 1600, 1000);
  QRect g = frameGeometry();
  const QSize frame = g.size() - geometry().size();
  QSize inner = size();
  if (g.width() > avail.width()) inner.setWidth(avail.width() - frame.width());
  if (g.height() > avail.height()) inner.setHeight(avail.height() - frame.height());
  if (inner != size()) resize(inner);
  g = frameGeometry();
  QPoint at = g.topLeft();
  at.setX(std::clamp(at.x(), avail.left(), std::max(avail.left(), avail.right() - g.width() + 1)));
  at.setY(std::clamp(at.y(), avail.top(), std::max(avail.top(), avail.bottom() - g.height() + 1)));
  if (at != g.topLeft()) move(at);
}

void MainWindow::buildDocks() {
  // A dock for each registered panel, placed as its factory says.
  QMap<QString, QDockWidget*> docks;
  for (const PanelFactory& f : panelFactories()) {
    QWidget* panel = f.make(*doc_);
    QDockWidget* d = makeDock(this, f, panel);
    addDockWidget(f.area, d);
    if (QDockWidget* other = docks.value(f.beside)) {
      if (f.placement == PanelFactory::Beside::kTabs) {
        tabifyDockWidget(other, d);
        other->raise();
      } else if (f.placement == PanelFactory::Beside::kAbove) {
        splitDockWidget(d, other, Qt::Vertical);
      }
    }
    if (f.hidden) d->hide();
    // Every panel's messages (a panel may hold others, as the study's tabs do) go to the
    // status bar.
    QList<QWidget*> parts = panel->findChildren<QWidget*>();
    parts.prepend(panel);
    for (QWidget* w : parts) {
      if (w->metaObject()->indexOfSignal("message(QString)") >= 0) {
        connect(w, SIGNAL(message(QString)), this, SLOT(setMessage(QString)));
      }
    }
    docks[f.id] = d;
  }
  // The panels the window wires (by their type, not their place).
  targets_ = findChild<TargetsPanel*>();
  editor_ = findChild<PhantomEditor*>();
  controller_ = findChild<ControllerPanel*>();
  study_ = findChild<StudyPanel*>();
  robustness_ = findChild<RobustnessPanel*>();
  notes_ = findChild<QTextBrowser*>("notes_view");
}

QAction* MainWindow::addAction(QMenu* menu, const QString& name, const QString& text,
                               const std::function<void()>& handler) {
  QAction* a = menu->addAction(text, this, handler);
  a->setObjectName(name);
  return a;
}

QAction* MainWindow::action(const QString& name) const { return findChild<QAction*>(name); }

void MainWindow::buildMenus() {
  SessionController* s = sessions_.get();
  ExportService* x = exports_.get();
  QMenu* file = menuBar()->addMenu(tr("&File"));
  addAction(file, "new_session", tr("&New session"), [s] { s->newSessionInteractive(); })->setShortcut(QKeySequence::New);
  addAction(file, "open_phantom", tr("Open &phantom…"), [s] { s->openPhantomInteractive(); });
  // File → Open scenario: the scenario phantoms beside the last phantom opened (scenario_menu.h).
  connect(s, &SessionController::phantomOpened, this, [this](const QString& f) {
    if (const QString d = scenarioDirectoryFor(f); !d.isEmpty()) scenario_dir_ = d;
  });
  addScenarioMenu(file, [this] { return scenario_dir_; }, [this, s](const QString& f) {
    if (!s->maybeSave(tr("Open a scenario"))) return;
    QString err;
    if (!s->loadPhantomFile(f, &err)) dialogs_->warn(this, tr("Open scenario"), err);
  });
  addAction(file, "open_session", tr("&Open session…"), [s] { s->openSessionInteractive(); })
      ->setShortcut(QKeySequence::Open);
  s->setRecentMenu(file->addMenu(tr("Open &recent")));
  addAction(file, "save_session", tr("&Save session"), [s] { s->save(); })->setShortcut(QKeySequence::Save);
  addAction(file, "save_session_as", tr("Save session &as…"), [s] { s->saveAs(); })
      ->setShortcut(QKeySequence::SaveAs);
  file->addSeparator();
  addAction(file, "export_charts", tr("Export &charts (PNG, SVG, PDF)…"), [x] { x->exportChartsInteractive(); });
  addAction(file, "export_run", tr("Export run &data (CSV)…"), [x] { x->exportRunInteractive(); });
  addAction(file, "import_image", tr("&Import slice image (PNG, JPEG, DICOM)…"), [this] { image_->importInteractive(); });
  QAction* export_report =
      addAction(file, "export_report", tr("Export plan &report (PDF, CSV)…"), [x] { x->exportReportInteractive(); });
  connect(&x->reportJob(), &BackgroundJob::runningChanged, export_report,
          [export_report](bool running) { export_report->setEnabled(!running); });
  addAction(file, "export_slice", tr("Export s&lice view (PNG, SVG, PDF)…"), [x] { x->exportSliceInteractive(); });
  addAction(file, "export_study", tr("Export the s&tudy table (CSV)…"), [x] { x->exportStudyInteractive(); });
  addAction(file, "export_overlaid", tr("Export the &overlaid runs (CSV)…"), [x] { x->exportOverlaidInteractive(); });
  file->addSeparator();
  addAction(file, "quit", tr("&Quit"), [this] { close(); })->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  // Delete the selected target (also the Delete key on the slice and in the targets table).
  addAction(edit, "delete_target", tr("&Delete target"), [this] {
    if (doc_->selectedTarget() < 0) {
      setMessage(tr("no target is selected: nothing to delete"));
      return;
    }
    targets_->deleteTarget(doc_->selectedTarget());
  });
  connect(undo, &QAction::triggered, this, [this] { setMessage(tr("undone: %1").arg(doc_->undoStack()->redoText())); });
  connect(redo, &QAction::triggered, this, [this] { setMessage(tr("redone: %1").arg(doc_->undoStack()->undoText())); });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  addAction(view, "fit", tr("&Fit the whole scene"), [this] { view_->fitAll(); })
      ->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
  // At the cursor when it is over the slice, else at its centre.
  addAction(view, "zoom_in", tr("Zoom &in"), [this] { view_->zoomAtCursor(1.25); })->setShortcut(QKeySequence::ZoomIn);
  addAction(view, "zoom_out", tr("Zoom &out"), [this] { view_->zoomAtCursor(0.8); })->setShortcut(QKeySequence::ZoomOut);
  view->addAction(view_->legendsAction());
  view->addAction(view_->measureAction());
  exaggerate_ = new QAction(tr("&Exaggerate lateral distances"), this);
  exaggerate_->setObjectName("exaggerate");
  exaggerate_->setCheckable(true);
  exaggerate_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  exaggerate_->setToolTip(tr("Draw lateral distances larger than depths (not to scale; the y ruler "
                             "stays in true millimetres) (Ctrl+E)"));
  view->addAction(exaggerate_);
  view->addSeparator();
  QMenu* panels = view->addMenu(tr("&Panels"));
  for (QDockWidget* d : findChildren<QDockWidget*>()) panels->addAction(d->toggleViewAction());

  QMenu* run = menuBar()->addMenu(tr("&Run"));
  addAction(run, "step", tr("&Step"), [this] { controller_->stepButton()->click(); })
      ->setShortcut(QKeySequence(Qt::Key_F10));
  run->actions().back()->setIcon(QIcon(":/icons/step.svg"));
  addAction(run, "run_pause", tr("&Run / Pause"), [this] {
    if (sim_->lastSnapshot().running) {
      sim_->pause();
    } else if (sim_->lastSnapshot().stop == StopReason::kRunning) {
      sim_->run(controller_->runIntervalMs());
    }
  })->setShortcut(QKeySequence(Qt::Key_F5));
  run->actions().back()->setIcon(QIcon(":/icons/run.svg"));
  addAction(run, "reset", tr("R&eset"), [this] { sim_->reset(); })->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_F5));
  run->actions().back()->setIcon(QIcon(":/icons/reset.svg"));
  run->addSeparator();
  addAction(run, "run_study", tr("Run the biopsy-target &study"), [this] { study_->start(); });
  for (QAction* a : run->actions()) a->setShortcutContext(Qt::ApplicationShortcut);

  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  addAction(tools, "calibrate", tr("&Calibrate phantom to measurements…"), [this] { calibrateDialog()->show(); });
  addAction(tools, "igtl_server", tr("&OpenIGTLink server…"), [this] { igtlServerDialog()->show(); });
  tools->addSeparator();
  addAction(tools, "image_scale", tr("Set slice image &scale (two clicks)…"), [this] {
    if (!doc_->phantom().background) return setMessage(tr("no slice image: File → Import slice image…"));
    view_->setTool(SliceView::Tool::kPickScalePoints);
    setMessage(tr("click two points of known distance on the image"));
  });
  QAction* move = addAction(tools, "image_move", tr("&Move slice image (drag)"), [this] {
    view_->setTool(action("image_move")->isChecked() ? SliceView::Tool::kMoveImage : SliceView::Tool::kTargets);
    if (action("image_move")->isChecked()) setMessage(tr("drag the image to align it; uncheck Tools → Move slice image to edit targets"));
  });
  move->setCheckable(true);
  connect(view_->measureAction(), &QAction::toggled, move, [move](bool on) { move->setChecked(move->isChecked() && !on); });
  addAction(tools, "image_remove", tr("&Remove slice image"), [this] { image_->removeImage(); });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  QMenu* examples = help->addMenu(tr("&Examples"));
  examples->setObjectName("examples_menu");
  for (const QString& e : exampleResources()) {
    examples->addAction(exampleTitle(e), this, [s, e] { s->openExampleInteractive(e); });
  }
  addAction(help, "shortcuts", tr("&Keyboard shortcuts"), [this] {
    dialogs_->inform(this, tr("Keyboard shortcuts"), shortcutsText());
  });
  addAction(help, "about", tr("&About NeedleLab"), [this] { dialogs_->inform(this, tr("About NeedleLab"), aboutText()); });
}

void MainWindow::buildStatusBar() {
  // Where the mouse is on the slice.
  auto* mouse = new QLabel(tr("x — mm, y — mm"), this);
  mouse->setObjectName("mouse_position");
  statusBar()->addPermanentWidget(mouse);
  connect(view_, &SliceView::mouseMovedMm, mouse, [mouse](double x, double y) {
    // Numbers as the window's locale writes them (a decimal comma in German).
    const QLocale shown;
    mouse->setText(tr("x %1 mm, y %2 mm").arg(shown.toString(x, 'f', 2), shown.toString(y, 'f', 2)));
  });
  // Lateral exaggeration: off (true scale) by default; a toggle in the View menu and here.
  auto* factor = new QDoubleSpinBox;
  factor->setObjectName("exaggeration_factor");
  factor->setRange(1.5, 20.0);
  factor->setValue(5.0);
  factor->setPrefix("×");
  factor->setToolTip(tr("How many times larger lateral distances are drawn when exaggerating"));
  auto* toggle = new QToolButton;
  toggle->setDefaultAction(exaggerate_);
  toggle->setToolButtonStyle(Qt::ToolButtonTextOnly);
  statusBar()->addPermanentWidget(toggle);
  statusBar()->addPermanentWidget(factor);
  auto apply = [this, factor] {
    view_->setLateralExaggeration(exaggerate_->isChecked() ? factor->value() : 1.0);
    view_->fitAll();
  };
  connect(exaggerate_, &QAction::toggled, this, apply);
  connect(factor, &QDoubleSpinBox::valueChanged, this, [this, apply] {
    if (exaggerate_->isChecked()) apply();
  });
  // The slice image's opacity (enabled when there is one).
  statusBar()->addPermanentWidget(new QLabel(tr("image")));
  statusBar()->addPermanentWidget(image_->makeOpacitySlider());
}

void MainWindow::setDialogs(std::unique_ptr<Dialogs> dialogs) { dialogs_ = std::move(dialogs); }

void MainWindow::setMessage(const QString& m) {
  last_message_ = m;
  statusBar()->showMessage(m, 10000);
}

void MainWindow::updateTitle() {
  setWindowTitle(QString("NeedleLab — %1[*]").arg(sessions_->documentName()));
  setWindowModified(sessions_->hasUnsavedChanges());
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!sessions_->maybeSave(tr("Quit"))) {
    e->ignore();
    return;
  }
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState(kDockLayoutVersion));
  // A normal quit: the work was saved or deliberately discarded.
  sessions_->removeRecoveryFile();
  // A plan report still simulating is dropped (its files are not written).
  exports_->reportJob().cancel();
  e->accept();
}

void MainWindow::showNotes() {
  const QString notes = QString::fromStdString(doc_->session().notes);
  auto* dock = findChild<QDockWidget*>("notes");
  if (notes.isEmpty()) {
    notes_->clear();
    dock->hide();
    return;
  }
  // Plain text with paragraphs; the first line is the title.
  notes_->setHtml(notesHtml(notes));
  const bool was_hidden = dock->isHidden();
  dock->show();
  dock->raise();
  // Room for the lesson: about a third of the right column, the controller below.
  if (was_hidden) {
    resizeDocks({dock, findChild<QDockWidget*>("controller")}, {height() * 30 / 100, height() * 45 / 100},
                Qt::Vertical);
  }
}

IgtlServerDialog* MainWindow::igtlServerDialog() {
  if (!igtl_dialog_) igtl_dialog_ = new IgtlServerDialog(*doc_, *sim_, this);
  return igtl_dialog_;
}

CalibrateDialog* MainWindow::calibrateDialog() {
  if (!calibrate_dialog_) {
    calibrate_dialog_ = new CalibrateDialog(this);
    connect(calibrate_dialog_, &CalibrateDialog::applyRequested, this,
            [this](const Phantom& calibrated, const QString& what) {
              // The fitted mechanics; the user's targets and outlines stay.
              Phantom p = doc_->phantom();
              p.scene = calibrated.scene;
              QString err;
              if (!doc_->editPhantom(p, what, Document::kKeepSelection, &err)) setMessage(err);
            });
  }
  calibrate_dialog_->setPhantom(doc_->phantom());
  return calibrate_dialog_;
}

void MainWindow::startLatencyProbe() {
  // A 5 ms timer: the longest gap between its ticks is the longest event-loop stall.
  if (!probe_timer_) {
    probe_timer_ = new QTimer(this);
    probe_timer_->setInterval(5);
    probe_timer_->setTimerType(Qt::PreciseTimer);
    connect(probe_timer_, &QTimer::timeout, this, [this] {
      const qint64 now = QDateTime::currentMSecsSinceEpoch();
      if (last_probe_ms_ > 0) max_stall_ms_ = std::max<double>(max_stall_ms_, now - last_probe_ms_);
      last_probe_ms_ = now;
    });
  }
  max_stall_ms_ = 0.0;
  last_probe_ms_ = 0;
  probe_timer_->start();
}

void MainWindow::stopLatencyProbe() {
  if (probe_timer_) probe_timer_->stop();
}

// ---------------------------------------------------------------------------------------
// The parts, for tests and the screenshot command

const Phantom& MainWindow::phantom() const { return doc_->phantom(); }
int MainWindow::selectedTarget() const { return doc_->selectedTarget(); }
QUndoStack* MainWindow::undoStack() const { return doc_->undoStack(); }
RunCharts& MainWindow::charts() const { return findChild<ChartsPanel*>()->charts(); }
QTabWidget* MainWindow::chartTabs() const { return findChild<ChartsPanel*>(); }
QTableWidget* MainWindow::layerTable() const { return editor_->layerTable(); }
QTableWidget* MainWindow::studyTable() const { return study_->table(); }
QPushButton* MainWindow::stepButton() const { return controller_->stepButton(); }
QPushButton* MainWindow::runButton() const { return controller_->runButton(); }
QPushButton* MainWindow::pauseButton() const { return controller_->pauseButton(); }
QPushButton* MainWindow::resetButton() const { return controller_->resetButton(); }
QComboBox* MainWindow::controllerCombo() const { return controller_->controllerCombo(); }
QComboBox* MainWindow::taskCombo() const { return controller_->taskCombo(); }

}  // namespace needlelab::ui
