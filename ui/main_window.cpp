#include "main_window.h"
#include "scenario_menu.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFile>
#include <QLockFile>
#include <QLabel>
#include <QMenuBar>
#include <QPainter>
#include <QPdfWriter>
#include <QScreen>
#include <QSvgGenerator>
#include <QTextBrowser>
#include <QToolButton>
#include <QPushButton>
#include <QScrollArea>
#include <QProgressDialog>
#include <QSettings>
#include <QSignalBlocker>
#include <QSlider>
#include <QStatusBar>
#include <QTabWidget>
#include <QScrollBar>
#include <QStandardPaths>
#include <QCoreApplication>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QUndoStack>
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "background_job.h"
#include "calibrate_dialog.h"
#include "control/registry.h"
#include "dialogs.h"
#include "document.h"
#include "io/atomic_file.h"
#include "io/plan_report_csv.h"
#include "plan_report_pdf.h"
#include "render_file.h"
#include "io/phantom_file.h"
#include "io/session_file.h"
#include "io/study_files.h"
#include "panels/controller_panel.h"
#include "panels/phantom_editor.h"
#include "panels/robustness_panel.h"
#include "panels/study_panel.h"
#include "panels/targets_panel.h"
#include "slice_view.h"
#include "version.h"

// The compiled-in resources (resources/needlelab.qrc) live in this static library: register
// them before the first window looks for its icons or examples. Outside any namespace, as
// Q_INIT_RESOURCE requires.
static void initNeedlelabResources() { Q_INIT_RESOURCE(needlelab); }

namespace needlelab::ui {

namespace {

constexpr int kFrameMs = 30;  // chart and view refresh: coalesced, one replace per series
/// The docks' arrangement saved between sessions; a new arrangement raises it, so that an old
/// saved one is not restored over it.
constexpr int kDockLayoutVersion = 2;
constexpr int kAutosaveDefaultS = 60;  ///< Autosave of unsaved work, seconds (setting autosave/interval_s).
constexpr int kOverlaidRuns = 6;  // kept runs of the target shown beside the live one
constexpr int kMaxShownNotesChars =
    20000;                                ///< Notes the dock lays out; the session keeps them all.
constexpr int kMaxShownTitleChars = 200;  ///< The notes' title (first line) the dock shows.
constexpr int kMaxUnbrokenChars = 60;     ///< A word this long gets a break opportunity.
constexpr const char* kSessionFilter = "NeedleLab session (*.nlsession)";
constexpr const char* kOpenSessionFilter = "NeedleLab session (*.nlsession *.json)";
constexpr const char* kPhantomFilter = "Phantom (*.json)";

/// Three matrices side by side, four decimals, labelled.
QString matricesText(const std::vector<std::pair<QString, Eigen::Matrix3d>>& ms) {
  QString head, rows[3];
  for (const auto& [name, m] : ms) {
    head += name.leftJustified(28);
    for (int r = 0; r < 3; ++r) {
      rows[r] += QString("[%1 %2 %3]  ")
                     .arg(m(r, 0), 7, 'f', 4)
                     .arg(m(r, 1), 7, 'f', 4)
                     .arg(m(r, 2), 7, 'f', 4)
                     .leftJustified(28);
    }
  }
  return head.trimmed() + "\n" + rows[0] + "\n" + rows[1] + "\n" + rows[2];
}

QString vecText(const Eigen::Vector3d& v) {
  return QString("[%1 mm, %2 mm, %3 %]")
      .arg(v[0], 0, 'f', 3)
      .arg(v[1], 0, 'f', 3)
      .arg(100.0 * v[2], 0, 'f', 2);
}

/// A dock holding a panel that scrolls rather than grows.
QDockWidget* dock(QMainWindow* w, const QString& title, const QString& name, QWidget* panel,
                  bool scroll) {
  auto* d = new QDockWidget(title, w);
  d->setObjectName(name);
  if (scroll) {
    auto* area = new QScrollArea;
    area->setWidget(panel);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    d->setWidget(area);
  } else {
    d->setWidget(panel);
  }
  return d;
}

/// Plain text for the notes dock, escaped, with a zero-width space (a break opportunity) after
/// every kMaxUnbrokenChars characters without a space: Qt lays an unbroken line out in time
/// quadratic in its length (a 0.25 MB token took 10 s), a broken one in linear time.
QString breakableHtml(const QString& text) {
  QString out;
  out.reserve(text.size() + text.size() / kMaxUnbrokenChars + 16);
  int run = 0;
  for (const QChar c : text) {
    run = c.isSpace() ? 0 : run + 1;
    if (run > kMaxUnbrokenChars) {
      out += QChar(0x200B);
      run = 1;
    }
    out += c;
  }
  return out.toHtmlEscaped();
}

/// The notes as the dock shows them: the first line a title, paragraphs separated by blank
/// lines. Layout is bounded: at most kMaxShownNotesChars characters are shown, with a line
/// saying how many more the session holds, and long words are breakable.
QString notesHtml(const QString& notes) {
  QString title = notes.section('\n', 0, 0);
  QString body = notes.section('\n', 1);
  qsizetype hidden = 0;
  if (title.size() > kMaxShownTitleChars) {
    body = title.mid(kMaxShownTitleChars) + '\n' + body;
    title = title.left(kMaxShownTitleChars) + QChar(0x2026);
  }
  if (body.size() > kMaxShownNotesChars) {
    hidden = body.size() - kMaxShownNotesChars;
    body.truncate(kMaxShownNotesChars);
  }
  QString html = "<h3>" + breakableHtml(title) + "</h3>";
  for (const QString& para : body.split("\n\n", Qt::SkipEmptyParts)) {
    html += "<p>" + breakableHtml(para.trimmed()).replace('\n', ' ') + "</p>";
  }
  if (hidden > 0) {
    html +=
        QString("<p><i>%1 (%2 more characters are not shown here; the session keeps them)</i></p>")
            .arg(QChar(0x2026))
            .arg(hidden);
  }
  return html;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      doc_(new Document(this)),
      report_job_(new BackgroundJob(this)),
      dialogs_(std::make_unique<Dialogs>()) {
  initNeedlelabResources();
  setWindowIcon(applicationIcon());
  view_ = new SliceView(this);
  setCentralWidget(view_);
  buildDocks();
  buildMenus();

  // The simulation thread.
  sim_thread_ = new QThread(this);
  worker_ = new SimWorker;
  organ_margin_mm_ = QSettings().value("plan/organ_margin_mm", kDefaultOrganMarginMm).toDouble();
  worker_->setOrganMargin(organ_margin_mm_);  // before it runs on its thread (no plant yet)
  worker_->moveToThread(sim_thread_);
  connect(sim_thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(this, &MainWindow::configureRequested, worker_, &SimWorker::configure);
  connect(this, &MainWindow::stepRequested, worker_, &SimWorker::step);
  connect(this, &MainWindow::runRequested, worker_, &SimWorker::run);
  connect(this, &MainWindow::pauseRequested, worker_, &SimWorker::pause);
  connect(this, &MainWindow::resetRequested, worker_, &SimWorker::reset);
  connect(worker_, &SimWorker::snapshot, this, &MainWindow::onSnapshot);
  connect(worker_, &SimWorker::failed, this, [this](const QString& m) {
    sim_failure_ = m;
    setMessage(m);
  });
  sim_thread_->start();

  // Frame timer: render what arrived since the last frame.
  frame_timer_ = new QTimer(this);
  frame_timer_->setInterval(kFrameMs);
  connect(frame_timer_, &QTimer::timeout, this, &MainWindow::renderFrame);
  frame_timer_->start();

  // Autosave of unsaved work, for recovery after a crash.
  // This window's claim on its recovery file: a lock file that Qt recognises as stale once
  // the process is gone (same host), so that another window never takes a live one's work.
  // Taken by the first autosave, before it writes: a window that never autosaves (a
  // screenshot, a test) leaves no recovery folder in the user's data directory.
  recovery_lock_ = std::make_unique<QLockFile>(recoveryFile() + ".lock");
  recovery_lock_->setStaleLockTime(0);  // stale only when its process is gone, never by age
  autosave_timer_ = new QTimer(this);
  connect(autosave_timer_, &QTimer::timeout, this, &MainWindow::autosaveNow);
  if (autosaveIntervalS() > 0) autosave_timer_->start(autosaveIntervalS() * 1000);

  // The document drives the view and the simulation.
  connect(doc_, &Document::phantomChanged, this, [this] {
    view_->setPhantom(doc_->phantom());
    view_->setSelectedTarget(doc_->selectedTarget());
    reconfigure();
  });
  connect(doc_, &Document::selectionChanged, this, [this](int id) {
    view_->setSelectedTarget(id);
    reconfigure();
  });
  connect(doc_, &Document::controllerChanged, this, &MainWindow::reconfigure);
  connect(doc_, &Document::runsChanged, this, [this] { frame_dirty_ = true; });
  connect(doc_, &Document::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc_, &Document::filePathChanged, this, &MainWindow::updateTitle);

  // The slice view asks for plan edits.
  connect(view_, &SliceView::addTargetRequested, this, [this](double x, double y) { addTarget(x, y); });
  connect(view_, &SliceView::moveTargetRequested, this,
          [this](int id, double x, double y) { moveTarget(id, x, y); });
  connect(view_, &SliceView::deleteTargetRequested, this, [this](int id) { deleteTarget(id); });
  connect(view_, &SliceView::targetSelected, this, [this](int id) { selectTarget(id); });
  mouse_label_ = new QLabel("x — mm, y — mm", this);
  statusBar()->addPermanentWidget(mouse_label_);
  connect(view_, &SliceView::mouseMovedMm, this, [this](double x, double y) {
    mouse_label_->setText(QString("x %1 mm, y %2 mm").arg(x, 0, 'f', 2).arg(y, 0, 'f', 2));
  });
  // Lateral exaggeration: off (true scale) by default; a toggle in the View menu and here.
  auto* factor = new QDoubleSpinBox;
  factor->setObjectName("exaggeration_factor");
  factor->setRange(1.5, 20.0);
  factor->setValue(5.0);
  factor->setPrefix("×");
  factor->setToolTip("How many times larger lateral distances are drawn when exaggerating");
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
  // The slice image's opacity (enabled when there is one); one undoable edit per change.
  opacity_ = new QSlider(Qt::Horizontal);
  opacity_->setObjectName("image_opacity");
  opacity_->setRange(0, 100);
  opacity_->setFixedWidth(90);
  opacity_->setToolTip("Opacity of the slice image under the plan (File → Import slice image…)");
  auto* opacity_label = new QLabel("image");
  statusBar()->addPermanentWidget(opacity_label);
  statusBar()->addPermanentWidget(opacity_);
  auto set_opacity = [this] {
    if (!opacity_->isSliderDown()) setImageOpacity(opacity_->value() / 100.0);
  };
  connect(opacity_, &QSlider::valueChanged, this, set_opacity);
  connect(opacity_, &QSlider::sliderReleased, this, set_opacity);
  connect(view_, &SliceView::scalePointsPicked, this, [this](QPointF a, QPointF b) { setImageScale(a, b); });
  connect(view_, &SliceView::imageMoveRequested, this, [this](double dx, double dy) { moveImage(dx, dy); });
  connect(doc_, &Document::phantomChanged, this, [this] { showImageState(); });
  showImageState();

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
  // Destroyed without a crash (a screenshot, a test): nothing to recover.
  QFile::remove(recoveryFile());
  QFile::remove(recoveryFile() + ".origin");
  cancelStudy();
  robustness_->cancel();
  sim_thread_->quit();
  sim_thread_->wait();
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
  targets_ = new TargetsPanel(doc_);
  editor_ = new PhantomEditor(doc_);
  controller_ = new ControllerPanel(doc_);
  study_ = new StudyPanel(doc_);
  robustness_ = new RobustnessPanel(doc_);
  const auto show = [this](const QString& m) { setMessage(m); };
  connect(targets_, &TargetsPanel::message, this, show);
  targets_->setOrganMargin(organMarginMm());
  connect(targets_, &TargetsPanel::organMarginChanged, this, &MainWindow::setOrganMarginMm);
  connect(editor_, &PhantomEditor::message, this, show);
  connect(controller_, &ControllerPanel::message, this, show);
  connect(study_, &StudyPanel::message, this, show);
  connect(robustness_, &RobustnessPanel::message, this, show);
  QDockWidget* targets_dock = dock(this, "Targets", "targets", targets_, false);
  addDockWidget(Qt::LeftDockWidgetArea, targets_dock);
  // Targets and phantom share the left column as tabs: each gets its whole height.
  QDockWidget* phantom_dock = dock(this, "Phantom", "phantom", editor_, false);
  addDockWidget(Qt::LeftDockWidgetArea, phantom_dock);
  tabifyDockWidget(targets_dock, phantom_dock);
  QDockWidget* controller_dock = dock(this, "Controller", "controller", controller_, true);
  addDockWidget(Qt::RightDockWidgetArea, controller_dock);
  // Never wider than it can show: the settings fit the dock, which scrolls only vertically.
  if (auto* area = qobject_cast<QScrollArea*>(controller_dock->widget())) {
    area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    controller_dock->setMinimumWidth(controller_->minimumSizeHint().width() +
                                     area->verticalScrollBar()->sizeHint().width() + 6);
  }

  connect(controller_, &ControllerPanel::stepRequested, this, [this] { emit stepRequested(); });
  connect(controller_, &ControllerPanel::runRequested, this, [this](int ms) { emit runRequested(ms); });
  connect(controller_, &ControllerPanel::pauseRequested, this, [this] { emit pauseRequested(); });
  connect(controller_, &ControllerPanel::resetRequested, this, [this] { emit resetRequested(); });

  // Live charts.
  auto* tabs = new QTabWidget;
  charts_ = std::make_unique<RunCharts>(tabs);
  tabs->addTab(charts_->tip().widget(), "Tip");
  tabs->addTab(charts_->inputs().widget(), "Inputs");
  tabs->addTab(charts_->error().widget(), "Lateral error");
  // cond(J), and the limits that acted on a chart of their own (a row per run and limit,
  // named for its run): beneath cond(J) both were too low to read at 1280×800.
  tabs->addTab(charts_->conditioning().widget(), "cond(J)");
  tabs->addTab(charts_->limits().widget(), "Limits");
  tabs->setTabToolTip(0, "Tip deflection against depth: true tip, measurements, estimate, plan");
  tabs->setTabToolTip(1, "Base (blue, solid) and template (orange, dashed) against step");
  tabs->setTabToolTip(2, "Lateral error y − y_d against depth");
  tabs->setTabToolTip(3, "log₁₀ cond(J) per step");
  tabs->setTabToolTip(4, "The steps in which a limit acted: a row per run and limit");
  tabs->setMinimumHeight(200);
  charts_tabs_ = tabs;
  QDockWidget* charts_dock = dock(this, "Charts", "charts", tabs, false);
  addDockWidget(Qt::BottomDockWidgetArea, charts_dock);
  auto* study_tabs = new QTabWidget;
  study_tabs->addTab(study_, "Paper study");
  study_tabs->addTab(robustness_, "Robustness (Monte Carlo)");
  // The robustness form is tall: the dock scrolls rather than raise the window's minimum.
  QDockWidget* study_dock = dock(this, "Study", "study", study_tabs, true);
  addDockWidget(Qt::BottomDockWidgetArea, study_dock);
  tabifyDockWidget(charts_dock, study_dock);
  charts_dock->raise();
  targets_dock->setMinimumWidth(280);
  // The session's notes (the bundled examples explain their lesson here), beside the slice.
  notes_ = new QTextBrowser;
  notes_->setOpenExternalLinks(true);
  notes_->setMinimumWidth(220);
  QDockWidget* notes_dock = dock(this, "Notes", "notes", notes_, false);
  notes_dock->setToolTip("What this session is about");
  addDockWidget(Qt::RightDockWidgetArea, notes_dock);
  splitDockWidget(notes_dock, findChild<QDockWidget*>("controller"), Qt::Vertical);
  notes_dock->hide();
  connect(study_, &StudyPanel::runsSelected, this,
          [this](const std::vector<RunResult>& runs, const QString& what) {
            std::vector<ChartRun> charts;
            for (const RunResult& r : runs) {
              ChartRun c;
              c.label = runLabel(r.plan.target.id, r.task, r.settings);
              c.initial_inputs = r.initial_inputs;
              c.steps = r.history;
              c.start = r.history.empty() ? TipState::Zero() : r.history.front().y;
              if (charts.empty()) {
                c.desired_path = r.plan.waypoints;
                c.desired_path.push_back(r.plan.goal);
              }
              charts.push_back(std::move(c));
            }
            charts_->show(charts, runs.empty() ? QString()
                                               : QString("study, target %1 · %2")
                                                     .arg(runs.front().plan.target.id)
                                                     .arg(taskName(runs.front().task) == std::string("path")
                                                              ? "path following"
                                                              : "point stabilisation"));
            charts_frozen_ = true;  // until the next live step
            setMessage(what);
          });
}

QAction* MainWindow::addAction(QMenu* menu, const QString& name, const QString& text,
                               const std::function<void()>& handler) {
  QAction* a = menu->addAction(text, this, handler);
  a->setObjectName(name);
  return a;
}

QAction* MainWindow::action(const QString& name) const { return findChild<QAction*>(name); }

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  addAction(file, "open_phantom", "Open &phantom…", [this] {
    if (!maybeSave("Open a phantom")) return;
    const QString f = dialogs_->openFile(this, "Open phantom", kPhantomFilter);
    QString err;
    if (!f.isEmpty() && !loadPhantomFile(f, &err)) dialogs_->warn(this, "Open phantom", err);
  });
  addScenarioMenu(file, [this] { return scenario_dir_; }, [this](const QString& f) {  // scenario_menu.h
    if (!maybeSave("Open a scenario")) return;
    QString err;
    if (!loadPhantomFile(f, &err)) dialogs_->warn(this, "Open scenario", err);
  });
  addAction(file, "open_session", "&Open session…", [this] {
    if (!maybeSave("Open a session")) return;
    const QString f = dialogs_->openFile(this, "Open session", kOpenSessionFilter);
    QString err;
    if (!f.isEmpty() && !openSession(f, &err)) dialogs_->warn(this, "Open session", err);
  })->setShortcut(QKeySequence::Open);
  recent_menu_ = file->addMenu("Open &recent");
  addAction(file, "save_session", "&Save session", [this] {
    QString err;
    if (doc_->filePath().isEmpty()) {
      saveAs();
    } else if (!saveSessionTo(doc_->filePath(), &err)) {
      dialogs_->warn(this, "Save session", err);
    }
  })->setShortcut(QKeySequence::Save);
  addAction(file, "save_session_as", "Save session &as…", [this] { saveAs(); })
      ->setShortcut(QKeySequence::SaveAs);
  file->addSeparator();
  addAction(file, "export_charts", "Export &charts (PNG, SVG, PDF)…", [this] { exportChartsInteractive(); });
  addAction(file, "export_run", "Export run &data (CSV)…", [this] {
    const QString f = dialogs_->saveFile(this, "Export run", last_export_dir_, "CSV (*.csv)");
    QString err;
    if (f.isEmpty()) return;
    if (!exportRunCsv(f, &err)) {
      dialogs_->warn(this, "Export", err);
    } else {
      setMessage("run data written to " + f);
    }
  });
  addAction(file, "import_image", "&Import slice image (PNG, JPEG, DICOM)…", [this] {
    const QString f = dialogs_->openFile(this, "Import slice image",
                                         "Slice images (*.png *.jpg *.jpeg *.dcm *.dicom);;All files (*)");
    if (f.isEmpty()) return;
    QString err;
    if (!importSliceImage(f, &err) && !err.isEmpty()) dialogs_->warn(this, "Import slice image", err);
  });
  QAction* export_report = addAction(file, "export_report", "Export plan &report (PDF, CSV)…", [this] {
    const QString f = dialogs_->saveFile(this, "Export plan report", last_export_dir_, "PDF (*.pdf)");
    if (f.isEmpty()) return;
    QString err;
    if (!startPlanReport(f, &err)) dialogs_->warn(this, "Export", err);
  });
  connect(report_job_, &BackgroundJob::runningChanged, export_report,
          [export_report](bool running) { export_report->setEnabled(!running); });
  addAction(file, "export_slice", "Export s&lice view (PNG, SVG, PDF)…", [this] {
    const QString f = dialogs_->saveFile(this, "Export slice", last_export_dir_,
                                         "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)");
    if (f.isEmpty()) return;
    const QSize size = dialogs_->chooseSize(this, "Slice image size", kSliceExportSize);
    if (size.isEmpty()) return;
    QString err;
    if (!exportSlice(f, &err, size)) {
      dialogs_->warn(this, "Export", err);
    } else {
      setMessage("slice written to " + f);
    }
  });
  addAction(file, "export_study", "Export the s&tudy table (CSV)…", [this] {
    const QString f = dialogs_->saveFile(this, "Export study table", last_export_dir_, "CSV (*.csv)");
    QString err;
    if (f.isEmpty()) return;
    if (!exportStudyCsv(f, &err)) {
      dialogs_->warn(this, "Export", err);
    } else {
      setMessage("study table written to " + f);
    }
  });
  addAction(file, "export_overlaid", "Export the &overlaid runs (CSV)…", [this] {
    const QString f = dialogs_->saveFile(this, "Export overlaid runs", last_export_dir_, "CSV (*.csv)");
    QString err;
    if (f.isEmpty()) return;
    if (!exportOverlaidRunsCsv(f, &err)) {
      dialogs_->warn(this, "Export", err);
    } else {
      setMessage("overlaid runs written to " + f);
    }
  });
  file->addSeparator();
  addAction(file, "quit", "&Quit", [this] { close(); })->setShortcut(QKeySequence::Quit);
  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = doc_->undoStack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undoStack()->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  // Delete the selected target (also the Delete key on the slice and in the targets table).
  addAction(edit, "delete_target", "&Delete target", [this] {
    if (doc_->selectedTarget() < 0) {
      setMessage("no target is selected: nothing to delete");
      return;
    }
    deleteTarget(doc_->selectedTarget());
  });
  connect(undo, &QAction::triggered, this, [this] { setMessage("undone: " + doc_->undoStack()->redoText()); });
  connect(redo, &QAction::triggered, this, [this] { setMessage("redone: " + doc_->undoStack()->undoText()); });
  QMenu* view = menuBar()->addMenu("&View");
  addAction(view, "fit", "&Fit the whole scene", [this] { view_->fitAll(); })
      ->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
  view->addAction("Zoom &in", QKeySequence::ZoomIn, this, [this] { view_->scale(1.25, 1.25); });
  view->addAction("Zoom &out", QKeySequence::ZoomOut, this, [this] { view_->scale(0.8, 0.8); });
  exaggerate_ = new QAction("&Exaggerate lateral distances", this);
  exaggerate_->setObjectName("exaggerate");
  exaggerate_->setCheckable(true);
  exaggerate_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  exaggerate_->setToolTip("Draw lateral distances larger than depths (not to scale; the y ruler "
                          "stays in true millimetres) (Ctrl+E)");
  view->addAction(exaggerate_);
  view->addSeparator();
  panels_menu_ = view->addMenu("&Panels");
  for (QDockWidget* d : findChildren<QDockWidget*>()) panels_menu_->addAction(d->toggleViewAction());

  QMenu* run = menuBar()->addMenu("&Run");
  addAction(run, "step", "&Step", [this] { controller_->stepButton()->click(); })
      ->setShortcut(QKeySequence(Qt::Key_F10));
  run->actions().back()->setIcon(QIcon(":/icons/step.svg"));
  addAction(run, "run_pause", "&Run / Pause", [this] {
    if (snapshot_.running) {
      emit pauseRequested();
    } else if (snapshot_.stop == StopReason::kRunning) {
      emit runRequested(controller_->runIntervalMs());
    }
  })->setShortcut(QKeySequence(Qt::Key_F5));
  run->actions().back()->setIcon(QIcon(":/icons/run.svg"));
  addAction(run, "reset", "R&eset", [this] { emit resetRequested(); })
      ->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_F5));
  run->actions().back()->setIcon(QIcon(":/icons/reset.svg"));
  run->addSeparator();
  addAction(run, "run_study", "Run the biopsy-target &study", [this] { startStudy(); });
  for (QAction* a : run->actions()) a->setShortcutContext(Qt::ApplicationShortcut);

  QMenu* tools = menuBar()->addMenu("&Tools");
  addAction(tools, "calibrate", "&Calibrate phantom to measurements…", [this] { calibrateDialog()->show(); });
  tools->addSeparator();
  addAction(tools, "image_scale", "Set slice image &scale (two clicks)…", [this] {
    if (!doc_->phantom().background) return setMessage("no slice image: File → Import slice image…");
    view_->setTool(SliceView::Tool::kPickScalePoints);
    setMessage("click two points of known distance on the image");
  });
  QAction* move = addAction(tools, "image_move", "&Move slice image (drag)", [this] {
    view_->setTool(action("image_move")->isChecked() ? SliceView::Tool::kMoveImage : SliceView::Tool::kTargets);
    if (action("image_move")->isChecked()) setMessage("drag the image to align it; uncheck Tools → Move slice image to edit targets");
  });
  move->setCheckable(true);
  addAction(tools, "image_remove", "&Remove slice image", [this] {
    if (doc_->phantom().background) editBackground(std::nullopt, "remove slice image");
  });

  QMenu* help = menuBar()->addMenu("&Help");
  QMenu* examples = help->addMenu("&Examples");
  examples->setObjectName("examples_menu");
  for (const QString& e : exampleResources()) {
    examples->addAction(exampleTitle(e), this, [this, e] {
      if (!maybeSave("Open an example")) return;
      QString err;
      if (!openExample(e, &err)) dialogs_->warn(this, "Open example", err);
    });
  }
  addAction(help, "shortcuts", "&Keyboard shortcuts", [this] {
    dialogs_->inform(this, "Keyboard shortcuts", shortcutsText());
  });
  addAction(help, "about", "&About NeedleLab", [this] { dialogs_->inform(this, "About NeedleLab", aboutText()); });
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  const QStringList files = QSettings().value("recentFiles").toStringList();
  for (const QString& f : files) {
    recent_menu_->addAction(f, this, [this, f] {
      if (!maybeSave("Open " + QFileInfo(f).fileName())) return;
      QString err;
      const bool ok = f.endsWith(".nlsession") ? openSession(f, &err) : loadPhantomFile(f, &err);
      if (!ok) dialogs_->warn(this, "Open", err);
    });
  }
  recent_menu_->setEnabled(!files.isEmpty());
}

void MainWindow::addRecentFile(const QString& file) {
  QSettings settings;
  QStringList files = settings.value("recentFiles").toStringList();
  const QString path = QFileInfo(file).absoluteFilePath();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > 8) files.removeLast();
  settings.setValue("recentFiles", files);
  rebuildRecentMenu();
}

void MainWindow::setDialogs(std::unique_ptr<Dialogs> dialogs) { dialogs_ = std::move(dialogs); }

void MainWindow::setMessage(const QString& m) {
  last_message_ = m;
  statusBar()->showMessage(m, 10000);
}

bool MainWindow::hasUnsavedChanges() const {
  return doc_->isModified() || live_.steps.size() != live_saved_steps_;
}

void MainWindow::updateTitle() {
  const QString name = !doc_->filePath().isEmpty() ? QFileInfo(doc_->filePath()).fileName()
                       : !example_title_.isEmpty() ? "example: " + example_title_
                                                   : QString::fromStdString(doc_->phantom().name);
  setWindowTitle(QString("NeedleLab — %1[*]").arg(name));
  setWindowModified(hasUnsavedChanges());
}

const Phantom& MainWindow::phantom() const { return doc_->phantom(); }
int MainWindow::selectedTarget() const { return doc_->selectedTarget(); }
QUndoStack* MainWindow::undoStack() const { return doc_->undoStack(); }
QTableWidget* MainWindow::layerTable() const { return editor_->layerTable(); }
QTableWidget* MainWindow::studyTable() const { return study_->table(); }
QPushButton* MainWindow::stepButton() const { return controller_->stepButton(); }
QPushButton* MainWindow::runButton() const { return controller_->runButton(); }
QPushButton* MainWindow::pauseButton() const { return controller_->pauseButton(); }
QPushButton* MainWindow::resetButton() const { return controller_->resetButton(); }
QComboBox* MainWindow::controllerCombo() const { return controller_->controllerCombo(); }
QComboBox* MainWindow::taskCombo() const { return controller_->taskCombo(); }

// ---------------------------------------------------------------------------------------
// Files

bool MainWindow::maybeSave(const QString& why) {
  if (!hasUnsavedChanges()) return true;
  switch (dialogs_->askToSave(this, why + ": save the changes to the current session first?")) {
    case Dialogs::Answer::kCancel: return false;
    case Dialogs::Answer::kDiscard: return true;
    case Dialogs::Answer::kSave: {
      QString err;
      if (!doc_->filePath().isEmpty()) {
        if (saveSessionTo(doc_->filePath(), &err)) return true;
        dialogs_->warn(this, "Save session", err);
        return false;
      }
      return saveAs();
    }
  }
  return false;
}

bool MainWindow::saveAs() {
  const QString f = dialogs_->saveFile(this, "Save session", doc_->filePath(), kSessionFilter);
  if (f.isEmpty()) return false;
  QString err;
  if (!saveSessionTo(f, &err)) {
    dialogs_->warn(this, "Save session", err);
    return false;
  }
  return true;
}

bool MainWindow::loadPhantomFile(const QString& file, QString* error) {
  try {
    Phantom p = loadPhantom(file.toStdString());
    Session s;
    s.selected_target = p.targets.empty() ? -1 : p.targets.back().id;
    s.phantom = std::move(p);
    s.task = doc_->task();
    s.controller = doc_->controller();
    live_ = ChartRun{};  // the old run belongs to the old document
    live_saved_steps_ = 0;
    doc_->replace(std::move(s), {});
    example_title_.clear();
    showNotes();
    addRecentFile(file);
    if (const QString d = scenarioDirectoryFor(file); !d.isEmpty()) scenario_dir_ = d;
    view_->fitAll();
    setMessage("opened phantom " + file);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    setMessage(e.what());
    return false;
  }
}

Session MainWindow::session() const {
  Session s = doc_->session();
  if (std::optional<RunTrace> live = liveTrace()) s.runs.push_back(std::move(*live));  // in progress
  return s;
}

bool MainWindow::saveSessionTo(const QString& file, QString* error) {
  try {
    saveSession(session(), file.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    setMessage(e.what());
    return false;
  }
  live_saved_steps_ = live_.steps.size();
  doc_->markSaved(file);
  QFile::remove(recoveryFile());  // saved: nothing to recover
  QFile::remove(recoveryFile() + ".origin");
  addRecentFile(file);
  updateTitle();
  setMessage("session saved to " + file);
  return true;
}

bool MainWindow::openSession(const QString& file, QString* error) {
  Session s;
  try {
    s = loadSession(file.toStdString());
  } catch (const std::exception& e) {
    // The current work stays as it is.
    if (error) *error = e.what();
    setMessage(QString("could not open session: ") + e.what());
    return false;
  }
  live_ = ChartRun{};
  live_saved_steps_ = 0;
  doc_->replace(std::move(s), file);
  example_title_.clear();
  showNotes();
  addRecentFile(file);
  view_->fitAll();
  setMessage("opened session " + file);
  return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!maybeSave("Quit")) {
    e->ignore();
    return;
  }
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState(kDockLayoutVersion));
  // A normal quit: the work was saved or deliberately discarded.
  QFile::remove(recoveryFile());
  QFile::remove(recoveryFile() + ".origin");
  // A plan report still simulating is dropped (its files are not written).
  report_job_->cancel();
  e->accept();
}

QString MainWindow::recoveryDirectory() {
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
}

QString MainWindow::recoveryFileOf(qint64 pid) {
  return recoveryDirectory() + QString("/session-%1.nlsession").arg(pid);
}

QString MainWindow::recoveryFile() const { return recoveryFileOf(QCoreApplication::applicationPid()); }

int MainWindow::autosaveIntervalS() {
  return std::clamp(QSettings().value("autosave/interval_s", kAutosaveDefaultS).toInt(), 0, 86400);
}

void MainWindow::autosaveNow() {
  if (!hasUnsavedChanges()) {
    QFile::remove(recoveryFile());
    QFile::remove(recoveryFile() + ".origin");
    return;
  }
  try {
    QDir().mkpath(recoveryDirectory());
    if (!recovery_lock_->isLocked()) (void)recovery_lock_->tryLock(0);
    writeFileAtomically(recoveryFile().toStdString(), sessionToJson(session()));
    writeFileAtomically((recoveryFile() + ".origin").toStdString(), doc_->filePath().toStdString());
  } catch (const std::exception& e) {
    setMessage(QString("autosave failed: ") + e.what());
  }
}

bool MainWindow::offerRecovery() {
  bool recovered = false;
  const QDir dir(recoveryDirectory());
  for (const QFileInfo& f : dir.entryInfoList({"session-*.nlsession"}, QDir::Files, QDir::Time)) {
    bool ok = false;
    const qint64 pid = f.completeBaseName().mid(QString("session-").size()).toLongLong(&ok);
    if (!ok || pid == QCoreApplication::applicationPid()) continue;
    if (recovered) continue;  // one at a time: the others stay for the next start
    // Another NeedleLab that is still running holds its lock; a crashed one's lock is stale
    // and taken over here (so two windows starting together do not both offer it).
    QLockFile claim(f.filePath() + ".lock");
    claim.setStaleLockTime(0);
    if (!claim.tryLock(0)) continue;
    QFile origin_file(f.filePath() + ".origin");
    QString origin;
    if (origin_file.open(QIODevice::ReadOnly)) origin = QString::fromUtf8(origin_file.readAll());
    const QString what = origin.isEmpty() ? QString("an unsaved session") : origin;
    if (dialogs_->confirm(this, "Recover unsaved work",
                                        QString("NeedleLab did not close normally. Recover the work on %1 "
                                                "autosaved at %2?")
                                            .arg(what, f.lastModified().toString("yyyy-MM-dd hh:mm:ss")))) {
      try {
        Session s = loadSession(f.filePath().toStdString());
        live_ = ChartRun{};
        live_saved_steps_ = 0;
        doc_->replace(std::move(s), origin);
        doc_->markModified();
        showNotes();
        view_->fitAll();
        recovered = true;
        autosaveNow();  // under this window's own name before the old file goes
        setMessage("recovered the work autosaved at " + f.lastModified().toString("hh:mm:ss") +
                   ": save it to keep it");
      } catch (const std::exception& e) {
        setMessage(QString("could not recover: ") + e.what());
        continue;  // keep the file for another try
      }
    }
    QFile::remove(f.filePath());
    QFile::remove(f.filePath() + ".origin");
    claim.unlock();  // removes the lock file
  }
  return recovered;
}

// ---------------------------------------------------------------------------------------
// Edits

bool MainWindow::addTarget(double x_mm, double y_mm) {
  const Phantom& now = doc_->phantom();
  if (now.scene.tissue.layerAt(x_mm) < 0 || x_mm <= 0.0) {
    setMessage(QString("no target added: x = %1 mm is outside the tissue (refused)").arg(x_mm, 0, 'f', 1));
    return false;
  }
  Phantom p = now;
  int id = 1;
  for (const Target& t : p.targets) id = std::max(id, t.id + 1);
  Target t;
  t.id = id;
  t.depth_mm = x_mm;
  t.y_mm = y_mm;
  p.targets.push_back(t);
  QString err;
  if (!doc_->editPhantom(p, QString("add target %1").arg(id), id, &err)) {
    setMessage(err);
    return false;
  }
  QString where;
  for (const Organ& o : now.organs) {
    if (QString::fromStdString(o.name).compare("prostate", Qt::CaseInsensitive) != 0) continue;
    QPolygonF poly;
    for (const auto& q : o.outline_mm) poly << QPointF(q[0], q[1]);
    if (!poly.containsPoint(QPointF(x_mm, y_mm), Qt::OddEvenFill)) where = " — outside the prostate";
  }
  setMessage(QString("added target %1 at depth %2 mm, y %3 mm%4").arg(id).arg(x_mm, 0, 'f', 1).arg(y_mm, 0, 'f', 1).arg(where));
  return true;
}

bool MainWindow::moveTarget(int id, double x_mm, double y_mm) {
  Phantom p = doc_->phantom();
  for (Target& t : p.targets) {
    if (t.id == id) {
      t.depth_mm = x_mm;
      t.y_mm = y_mm;
      t.has_slope = false;
    }
  }
  if (p.scene.tissue.layerAt(x_mm) < 0) {
    setMessage(QString("target %1 not moved: x = %2 mm is outside the tissue").arg(id).arg(x_mm, 0, 'f', 1));
    view_->setPhantom(doc_->phantom());
    return false;
  }
  QString err;
  if (!doc_->editPhantom(p, QString("move target %1").arg(id), Document::kKeepSelection, &err)) {
    setMessage(err);
    view_->setPhantom(doc_->phantom());
    return false;
  }
  return true;
}

bool MainWindow::deleteTarget(int id) { return targets_->deleteTarget(id); }
bool MainWindow::renameTarget(int id, const QString& name) { return targets_->renameTarget(id, name); }
void MainWindow::selectTarget(int id) { doc_->selectTarget(id); }

// ---------------------------------------------------------------------------------------
// Simulation

void MainWindow::reconfigure() {
  sim_failure_.clear();
  keepLiveRun();
  live_ = ChartRun{};
  live_saved_steps_ = 0;
  accepted_generation_ = snapshot_.generation + 1;
  emit configureRequested(doc_->phantom(), doc_->selectedTarget(), doc_->task(), doc_->controller());
  updateTitle();
}

std::optional<RunTrace> MainWindow::liveTrace() const {
  if (live_.steps.empty() || !snapshot_.has_plan) return std::nullopt;
  RunTrace t;
  t.label = live_.label.toStdString();
  t.target_id = snapshot_.plan.target.id;
  // The run's own task and controller, not what the panel shows now.
  t.task = snapshot_.task;
  t.controller = snapshot_.settings;
  t.stop = snapshot_.stop;
  if (!live_.steps.empty()) t.message = live_.steps.back().message;
  t.initial_inputs = live_.initial_inputs;
  t.steps = live_.steps;
  return t;
}

void MainWindow::keepLiveRun() {
  // A run with steps is kept, for overlaying and in the session.
  if (std::optional<RunTrace> t = liveTrace()) {
    live_saved_steps_ = 0;
    doc_->keepRun(std::move(*t));
  }
}

void MainWindow::onSnapshot(const SimSnapshot& s) {
  if (s.generation < accepted_generation_) return;  // from a scene already replaced
  if (s.generation != snapshot_.generation) {
    // A reset or a new scene: a run that moved is kept.
    keepLiveRun();
    live_ = ChartRun{};
    live_saved_steps_ = 0;
  }
  snapshot_ = s;
  live_.steps.insert(live_.steps.end(), s.new_steps.begin(), s.new_steps.end());
  live_.start = s.start;
  live_.initial_inputs = s.initial_inputs;
  live_.label = runLabel(s.plan.target.id, s.task, s.settings);
  live_.desired_path.clear();
  if (s.has_plan) {
    live_.desired_path = s.plan.waypoints;
    live_.desired_path.push_back(s.plan.goal);
  }
  if (s.has_target_checks) {
    // A new phantom or margin: entries, holes and warnings changed.
    target_checks_ = s.target_checks;
    targets_->setTargetChecks(s.target_checks);
    QMap<int, TargetInfo> info;
    for (const auto& [id, c] : s.target_checks) {
      QStringList warnings;
      for (const std::string& w : c.warnings) warnings << QString::fromStdString(w);
      info[id] = {c.y_entry_mm, QString::fromStdString(templateHoleName(c.hole)), warnings};
    }
    view_->setTargetInfo(info);
  }
  if (!s.message.isEmpty()) setMessage(s.message);
  frame_dirty_ = true;
  updateTitle();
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

void MainWindow::renderFrame() {
  if (!frame_dirty_) return;
  frame_dirty_ = false;

  // Slice overlay.
  SliceOverlay o;
  o.needle = snapshot_.needle;
  o.rest_path = snapshot_.rest_path;
  o.lambda_warn = doc_->phantom().scene.tissue.lambda_warn;
  if (!live_.steps.empty()) o.template_shift_mm = live_.steps.back().inputs[2] - live_.initial_inputs[2];
  for (const TipState& d : live_.desired_path) o.desired_path.append({d[0], d[1]});
  o.tip_trace.append({live_.start[0], live_.start[1]});
  for (const StepRecord& r : live_.steps) o.tip_trace.append({r.y_after[0], r.y_after[1]});
  o.bevel_flips = bevelFlipMarks(live_.steps);
  if (!live_.steps.empty() && live_.steps.back().predicted.count > 0) {  // predictive controllers
    const StepRecord& r = live_.steps.back();
    o.predicted_tips.append({r.y[0], r.y[1]});
    for (int k = 0; k < r.predicted.count; ++k) o.predicted_tips.append({r.predicted.tips[k][0], r.predicted.tips[k][1]});
  }
  // Stretches of the planned path and of the needle near an organ at risk (once a frame;
  // the live values read them too).
  near_ = nearOrgans();
  const NearOrgans& near = near_;
  for (const auto* stretches : {&near.planned, &near.needle}) {
    for (const auto& [segment, line] : *stretches) o.warning_segments.append(line);
  }
  view_->setOverlay(o);
  // Charts: the newest kept runs of the same target, then the live one.
  std::vector<ChartRun> runs;
  const std::vector<RunTrace>& kept = doc_->keptRuns();
  for (auto it = kept.rbegin(); it != kept.rend() && static_cast<int>(runs.size()) < kOverlaidRuns; ++it) {
    if (!snapshot_.has_plan || it->target_id != snapshot_.plan.target.id) continue;
    ChartRun c;
    c.label = QString::fromStdString(it->label);
    c.initial_inputs = it->initial_inputs;
    c.steps = it->steps;
    c.start = it->steps.empty() ? TipState::Zero() : it->steps.front().y;
    runs.insert(runs.begin(), std::move(c));
  }
  runs.push_back(live_);
  if (runs.size() > 1) runs.back().label += " (live)";  // beside kept runs of the same name
  QString context;
  if (snapshot_.has_plan) {
    // The task in the title only when every overlaid run has it (else the legend says).
    const QString task = snapshot_.task == Task::kPathFollowing ? "path" : "point";
    bool one_task = true;
    for (const ChartRun& r : runs) one_task = one_task && r.label.section(" · ", 1, 1) == task;
    context = QString("target %1").arg(snapshot_.plan.target.id);
    if (one_task) context += task == "path" ? " · path following" : " · point stabilisation";
  }
  if (!charts_frozen_ || !live_.steps.empty()) {
    charts_frozen_ = false;
    charts_->show(runs, context);
  }
  controller_->setLiveText(liveValuesText());
  controller_->setJacobiansText(jacobiansText());
  const bool finished = snapshot_.stop != StopReason::kRunning;
  QString reason = stopReasonName(snapshot_.stop);
  if (snapshot_.stop == StopReason::kGoalReached) reason = "goal reached";
  if (finished && !live_.steps.empty() && !live_.steps.back().message.empty()) {
    reason += " (" + QString::fromStdString(live_.steps.back().message) + ")";
  }
  controller_->setRunState(snapshot_.running, finished && snapshot_.has_plan,
                           static_cast<int>(live_.steps.size()), reason);
}

QString MainWindow::runLabel(int target_id, Task task, const ControllerSettings& settings) {
  return QString::fromStdString(runDisplayName(target_id, task, settings));
}

QString MainWindow::jacobiansText() const {
  if (!snapshot_.has_plan) return {};
  std::vector<std::pair<QString, Eigen::Matrix3d>> ms;
  if (!live_.steps.empty()) ms.push_back({"J used (this step)", live_.steps.back().jacobian});
  if (snapshot_.broyden.cwiseAbs().maxCoeff() > 0.0) ms.push_back({"data-driven J (Broyden)", snapshot_.broyden});
  ms.push_back({"mechanics J (nominal model)", snapshot_.model_j});
  return "rows x, y, slope; columns x_base, y_base, y_template\n" + matricesText(ms);
}

MainWindow::NearOrgans MainWindow::nearOrgans() const {
  NearOrgans out;
  if (!snapshot_.has_plan) return out;
  const Phantom& phantom = doc_->phantom();
  auto collect = [&](const Polyline& path, std::vector<std::pair<OrganProximity, QLineF>>& into) {
    for (const OrganProximity& p : organsNear(phantom, path, organMarginMm())) {
      for (std::size_t s = p.first_segment; s <= p.last_segment; ++s) {
        into.push_back({p, QLineF(path[s][0], path[s][1], path[s + 1][0], path[s + 1][1])});
      }
    }
  };
  collect(plannedTipPath(snapshot_.plan), out.planned);
  // The needle inside the tissue (x ≥ 0): the part before the skin is in the template's air.
  Polyline needle;
  const NeedleShape& n = snapshot_.needle;
  for (std::size_t i = 0; i < n.x_mm.size(); ++i) {
    if (n.x_mm[i] >= 0.0) needle.push_back({n.x_mm[i], n.y_mm[i]});
  }
  collect(needle, out.needle);
  return out;
}

double MainWindow::organMarginMm() const { return organ_margin_mm_; }

void MainWindow::setOrganMarginMm(double margin_mm) {
  if (margin_mm == organ_margin_mm_) return;
  organ_margin_mm_ = margin_mm;
  QSettings().setValue("plan/organ_margin_mm", margin_mm);
  targets_->setOrganMargin(margin_mm);
  // The worker checks the targets again and sends them; the live run goes on.
  QMetaObject::invokeMethod(worker_, [w = worker_, margin_mm] { w->setOrganMargin(margin_mm); });
  frame_dirty_ = true;
}

QString MainWindow::liveValuesText() const {
  if (!snapshot_.has_plan) return "Select or add a target to plan and steer.";
  QString t;
  t += QString("target %1: goal %2\n").arg(snapshot_.plan.target.id).arg(vecText(snapshot_.plan.goal));
  t += QString("entry offset %1 mm · step %2\n").arg(snapshot_.plan.y_entry_mm, 0, 'f', 3).arg(live_.steps.size());
  if (!live_.steps.empty()) {
    const StepRecord& r = live_.steps.back();
    t += "y    " + vecText(r.y_after) + "\n";
    t += "y_d  " + vecText(r.y_desired) + "\n";
    t += QString("error %1 mm · lateral %2 mm\ncond(J) %3%4\n")
             .arg(r.err_mm, 0, 'f', 3)
             .arg(r.y_after[1] - r.y_desired[1], 0, 'f', 3)
             .arg(r.condition, 0, 'g', 4)
             .arg(r.damped ? " (damped)" : "");
    QStringList sat;
    if (r.regulated) sat << "regulated";
    if (r.insertion_clipped) sat << "insertion clipped";
    if (r.lateral_limited) sat << "workspace limit";
    if (r.base_budget_active) sat << "base budget";
    if (r.template_budget_active) sat << "template budget";
    if (r.stretch_active) sat << "stretch limit";
    if (!sat.isEmpty()) t += "active: " + sat.join(", ") + "\n";
    t += QString("stretch λ %1").arg(r.min_stretch, 0, 'f', 3);
    if (r.predicted_stretch > 0.0) t += QString(" (model predicted %1)").arg(r.predicted_stretch, 0, 'f', 3);
    t += "\n";
    // The run's most compressed moment: over-compression mid-run is gone by the end.
    const auto worst = std::min_element(live_.steps.begin(), live_.steps.end(),
                                        [](const StepRecord& a, const StepRecord& b) { return a.min_stretch < b.min_stretch; });
    const double warn = doc_->phantom().scene.tissue.lambda_warn;
    t += QString("run's min λ %1 at step %2\n")
             .arg(worst->min_stretch, 0, 'f', 3)
             .arg(worst - live_.steps.begin() + 1);
    if (worst->min_stretch < warn) t += QString("  below the warning level %1\n").arg(warn);
    if (r.ls_residual > 0.0) t += QString("least-squares residual %1\n").arg(r.ls_residual, 0, 'g', 3);
    // The needle near an organ at risk (one line per organ and stretch).
    std::vector<OrganProximity> seen;
    for (const auto& [p, line] : near_.needle) {
      if (seen.empty() || seen.back().first_segment != p.first_segment || seen.back().organ != p.organ) {
        seen.push_back(p);
        t += "needle " + QString::fromStdString(proximityText(p)) + "\n";
      }
    }
    if (r.stop != StopReason::kRunning && !r.message.empty()) t += QString::fromStdString(r.message) + "\n";
  }
  return t.trimmed();
}

// ---------------------------------------------------------------------------------------
// Export

bool MainWindow::exportCharts(const QString& directory, const QString& stem, const QStringList& formats,
                              QString* error, bool replace) {
  renderFrame();
  if (!replace) {
    QStringList existing;
    for (const QString& name : RunCharts::exportNames(stem, formats)) {
      if (QFileInfo::exists(QDir(directory).filePath(name))) existing << name;
    }
    if (!existing.isEmpty()) {
      if (error) *error = "not replaced: " + existing.join(", ") + " exist in " + directory;
      return false;
    }
  }
  return charts_->exportAll(directory, stem, formats, error);
}

void MainWindow::exportChartsInteractive() {
  // One file name gives the stem and the format: <stem>_tip.png, <stem>_inputs.png, ...
  QString suggested = snapshot_.has_plan
                          ? QString("target%1_%2_%3")
                                .arg(snapshot_.plan.target.id)
                                .arg(taskName(snapshot_.task))
                                .arg(QString::fromStdString(snapshot_.settings.name))
                          : QString("charts");
  if (!last_export_dir_.isEmpty()) suggested = QDir(last_export_dir_).filePath(suggested);
  const QString f = dialogs_->saveFile(this, "Export charts (the name of the tip chart; the others follow)",
                                       suggested, "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)");
  if (f.isEmpty()) return;
  const QFileInfo info(f);
  const QString dir = info.absolutePath();
  QString stem = info.completeBaseName();
  if (stem.endsWith("_tip")) stem.chop(4);
  const QStringList formats = {info.suffix().toLower()};
  QString err;
  bool ok = exportCharts(dir, stem, formats, &err);
  if (!ok && err.startsWith("not replaced") &&
      dialogs_->confirm(this, "Export charts", err.mid(QString("not replaced: ").size()) + ". Replace them?")) {
    ok = exportCharts(dir, stem, formats, &err, true);
  }
  last_export_dir_ = dir;
  if (ok) {
    setMessage("charts written to " + RunCharts::exportNames(stem, formats).join(", ") + " in " + dir);
  } else {
    setMessage("charts not exported: " + err);
  }
}

bool MainWindow::editBackground(const std::optional<BackgroundImage>& background, const QString& what) {
  Phantom p = doc_->phantom();
  if (p.background == background) return true;
  p.background = background;
  QString error;
  const bool ok = doc_->editPhantom(p, what, Document::kKeepSelection, &error);
  if (!ok) setMessage(error);
  return ok;
}

bool MainWindow::importSliceImage(const QString& file, QString* error) {
  LoadedSliceImage loaded;
  if (!loadSliceImage(file, loaded, error)) return false;  // the plan stays as it is
  BackgroundImage b;
  b.file = QFileInfo(file).absoluteFilePath().toStdString();
  // A multi-frame file (an ultrasound cine loop): the frame to show, the first by default.
  if (loaded.frames > 1) {
    double chosen = 0.0;
    if (!dialogs_->askNumber(this, "Import slice image",
                             QString("%1 has %2 frames. The frame to show (from 0):")
                                 .arg(QFileInfo(file).fileName())
                                 .arg(loaded.frames),
                             0.0, 0.0, loaded.frames - 1.0, &chosen)) {
      if (error) error->clear();  // cancelled: nothing to warn of
      return false;
    }
    b.frame = static_cast<int>(std::lround(chosen));
    if (b.frame != 0 && !loadSliceImage(file, loaded, error, b.frame)) return false;
  }
  const std::vector<Layer>& layers = doc_->phantom().scene.tissue.layers;
  std::array<double, 2> sp{};
  if (loaded.dicom_has_spacing) {
    b.has_spacing = false;  // the file's own
    sp = loaded.dicom_spacing_mm;
  } else {
    // A first guess until Tools → Set slice image scale: the image as wide as the tissue.
    b.has_spacing = true;
    const double depth = layers.empty() ? 100.0 : layers.back().x_end_mm;
    const double s = std::clamp(depth / loaded.image.width(), 1e-4, 100.0);
    b.pixel_spacing_mm = {s, s};
    sp = b.pixel_spacing_mm;
  }
  // The left edge at the skin, centred on the insertion axis.
  b.origin_mm = {0.5 * sp[0], 0.5 * (loaded.image.height() - 1) * sp[1]};
  if (!editBackground(b, "import slice image")) {
    if (error) *error = lastMessage();
    return false;
  }
  setMessage(QString("slice image %1 (%2 × %3 px, %4 mm per pixel%5)")
                 .arg(QFileInfo(file).fileName() + (loaded.frames > 1 ? QString(", frame %1").arg(b.frame) : QString()))
                 .arg(loaded.image.width())
                 .arg(loaded.image.height())
                 .arg(sp[0], 0, 'g', 4)
                 .arg(loaded.dicom_has_spacing ? ", from the DICOM" : "; set its scale with Tools → Set slice image scale"));
  return true;
}

void MainWindow::setImageScale(QPointF a_mm, QPointF b_mm) {
  if (!doc_->phantom().background) return;
  BackgroundImage b = *doc_->phantom().background;
  const std::array<double, 2> sp = effectiveSpacing(b, view_->backgroundImage());
  const double measured = std::hypot(b_mm.x() - a_mm.x(), b_mm.y() - a_mm.y());
  if (!(measured > 0.0)) return setMessage("the two points are the same: no scale");
  double typed = 0.0;
  if (!dialogs_->askNumber(this, "Set slice image scale",
                           QString("The two points are %1 mm apart at the image's present scale. "
                                   "Their true distance (mm):").arg(measured, 0, 'f', 2),
                           measured, 1e-3, 1e4, &typed)) {
    return;
  }
  const double f = typed / measured;
  // The first point keeps its place: its pixel coordinates, at the new spacing.
  const double i = (a_mm.x() - b.origin_mm[0]) / sp[0], j = (b.origin_mm[1] - a_mm.y()) / sp[1];
  b.has_spacing = true;
  b.pixel_spacing_mm = {sp[0] * f, sp[1] * f};
  b.origin_mm = {a_mm.x() - i * b.pixel_spacing_mm[0], a_mm.y() + j * b.pixel_spacing_mm[1]};
  if (editBackground(b, "set slice image scale")) {
    setMessage(QString("slice image: %1 mm per pixel").arg(b.pixel_spacing_mm[0], 0, 'g', 4));
  }
}

void MainWindow::moveImage(double dx_mm, double dy_mm) {
  if (!doc_->phantom().background) return;
  BackgroundImage b = *doc_->phantom().background;
  b.origin_mm = {b.origin_mm[0] + dx_mm, b.origin_mm[1] + dy_mm};
  editBackground(b, "move slice image");
}

void MainWindow::setImageOpacity(double opacity) {
  if (!doc_->phantom().background) return;
  BackgroundImage b = *doc_->phantom().background;
  b.opacity = std::clamp(opacity, 0.0, 1.0);
  editBackground(b, "slice image opacity");
}

void MainWindow::showImageState() {
  const std::optional<BackgroundImage>& b = doc_->phantom().background;
  opacity_->setEnabled(b.has_value());
  if (b) {
    const QSignalBlocker block(opacity_);
    opacity_->setValue(static_cast<int>(std::lround(b->opacity * 100.0)));
  }
  if (b && !view_->backgroundError().isEmpty()) setMessage("slice image not shown: " + view_->backgroundError());
}

bool MainWindow::startPlanReport(const QString& file, QString* error) {
  if (report_job_->running()) {
    if (error) *error = "a plan report is being made: wait for it or cancel it";
    return false;
  }
  QString pdf = file;
  if (QFileInfo(pdf).suffix().toLower() != "pdf") pdf += ".pdf";
  const QString csv = QFileInfo(pdf).path() + "/" + QFileInfo(pdf).completeBaseName() + ".csv";
  // The file dialog asked about the PDF; the CSV beside it is this action's own choice.
  if (QFileInfo::exists(csv) &&
      !dialogs_->confirm(this, "Export plan report",
                         QFileInfo(csv).fileName() + " already exists beside the report. Replace it?")) {
    setMessage("plan report not written: " + csv + " kept");
    return true;
  }
  // The plan as it is now: the document's phantom and controller, the window's margin.
  auto phantom = std::make_shared<const Phantom>(doc_->phantom());
  const ControllerSettings controller = doc_->controller();  // every setting, as the window runs it
  const double margin = organMarginMm();
  const QString source = doc_->filePath().isEmpty() ? "(unsaved plan)" : doc_->filePath();
  auto report = std::make_shared<PlanReport>();
  // One dialog for the window's life: a modal progress dialog's setValue processes events,
  // in which the job can finish, so deleting the dialog when it does freed it under its own
  // setValue (ASan saw it). Progress that arrives after the job ended is dropped.
  if (!report_progress_) {
    report_progress_ = new QProgressDialog(this);
    report_progress_->setWindowTitle("Export plan report");
    report_progress_->setCancelButtonText("Cancel");
    report_progress_->setWindowModality(Qt::WindowModal);
    report_progress_->reset();  // not shown until a report starts
    connect(report_progress_, &QProgressDialog::canceled, report_job_, &BackgroundJob::cancel);
    connect(report_job_, &BackgroundJob::progressed, report_progress_, [this](int done, int total) {
      if (!report_job_->running()) return;
      report_progress_->setMaximum(total);
      report_progress_->setLabelText(
          QString("Simulating the plan report: %1 of %2 plans and runs").arg(done).arg(total));
      report_progress_->setValue(done);
    });
  }
  report_progress_->setRange(0, 0);
  report_progress_->setLabelText("Simulating the plan report…");
  report_progress_->setMinimumDuration(500);
  report_progress_->setValue(0);  // from now: shown if the report takes longer than that
  report_job_->start(
      [phantom, controller, margin, report](const JobControl& control) {
        *report = makePlanReport(
            *phantom, controller, margin, 0, [&control](int done, int total) { control.progress(done, total); },
            control.cancelFlag());
      },
      [this, phantom, report, source, pdf, csv](const QString& failure) {
        // Closed now: a dialog left short of its maximum (a failure or a cancel) would stay up
        // behind the warning.
        report_progress_->reset();
        report_progress_->hide();
        if (report_job_->cancelled()) {
          setMessage("plan report cancelled: nothing written");
          return;
        }
        QString why = failure.isEmpty() ? QString() : "plan report: " + failure;
        // The PDF and its CSV together: both replaced, or neither.
        QByteArray bytes;
        if (why.isEmpty() && planReportPdf(*report, *phantom, source, &bytes, &why)) {
          try {
            const std::string table = planReportCsv(*report);
            const FileContent files[] = {{pdf.toStdString(), std::string_view(bytes.constData(), bytes.size())},
                                         {csv.toStdString(), table}};
            writeFilesAtomically(files);
            setMessage("plan report written to " + pdf + " and " + csv);
            return;
          } catch (const std::exception& e) {
            why = QString("plan report: ") + e.what();
          }
        }
        setMessage(why);
        dialogs_->warn(this, "Export plan report", why);
      });
  return true;
}

bool MainWindow::exportSlice(const QString& file, QString* error, QSize size) {
  renderFrame();
  // PNG at two device pixels per screen pixel: sharp in print and on high-density screens;
  // SVG in CSS pixels, so that browsers and editors open it at `size`.
  RenderOptions options;
  options.png_pixel_ratio = 2.0;
  options.svg_resolution = 96;
  options.title = "NeedleLab slice";
  return renderToFile(file, size, [&](QPainter& p) { view_->renderScene(&p, size); }, error, options);
}

RunResult MainWindow::liveResult() const {
  RunResult r;
  r.plan = snapshot_.plan;
  r.task = snapshot_.task;
  r.settings = snapshot_.settings;
  r.controller = snapshot_.settings.name;
  r.stop = snapshot_.stop;
  r.initial_inputs = live_.initial_inputs;
  r.history = live_.steps;
  r.steps = static_cast<int>(r.history.size());
  if (!r.history.empty()) r.message = r.history.back().message;
  return r;
}

bool MainWindow::exportRunCsv(const QString& file, QString* error) {
  if (!snapshot_.has_plan) {
    if (error) *error = "no run to export: select a target first";
    return false;
  }
  try {
    writeRunFiles(liveResult(), file.toStdString());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool MainWindow::exportStudyCsv(const QString& file, QString* error) {
  if (study_->results().empty()) {
    if (error) *error = "no study to export: run it first (Run ▸ Run the biopsy-target study)";
    return false;
  }
  try {
    writeFileAtomically(file.toStdString(), studySummaryCsv(study_->results()));
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

bool MainWindow::exportOverlaidRunsCsv(const QString& file, QString* error) {
  // The kept runs of the shown target and the live one, as the charts overlay them: one
  // long table with the run's label in the first column.
  if (!snapshot_.has_plan) {
    if (error) *error = "no runs to export: select a target first";
    return false;
  }
  std::vector<RunResult> runs;
  for (const RunTrace& t : doc_->keptRuns()) {
    if (t.target_id != snapshot_.plan.target.id) continue;
    RunResult r;
    r.plan = snapshot_.plan;
    r.task = t.task;
    r.settings = t.controller;
    r.controller = t.label;
    r.initial_inputs = t.initial_inputs;
    r.history = t.steps;
    runs.push_back(std::move(r));
  }
  if (!live_.steps.empty()) {
    runs.push_back(liveResult());
    runs.back().controller = live_.label.toStdString();
  }
  if (runs.empty()) {
    if (error) *error = "no runs to export: step or run a controller first";
    return false;
  }
  std::string out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string csv = runStepsCsv(runs[i]);
    std::size_t line_start = 0;
    bool header = true;
    const std::string label = "\"" + runs[i].controller + "\"";
    while (line_start < csv.size()) {
      const std::size_t end = csv.find('\n', line_start);
      const std::string line = csv.substr(line_start, end - line_start);
      if (header) {
        if (i == 0) out += "run,label," + line + "\n";
      } else {
        out += std::to_string(i) + "," + label + "," + line + "\n";
      }
      header = false;
      line_start = end + 1;
    }
  }
  try {
    writeFileAtomically(file.toStdString(), out);
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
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

// ---------------------------------------------------------------------------------------
// Help: examples, shortcuts, about

QIcon MainWindow::applicationIcon() {
  initNeedlelabResources();
  // The PNG sizes, drawn from resources/icons/needlelab.svg (an SVG engine would hide them).
  QIcon icon;
  for (int size : {16, 32, 48, 64, 128, 256}) {
    icon.addFile(QString(":/icons/needlelab-%1.png").arg(size), QSize(size, size));
  }
  return icon;
}

QStringList MainWindow::exampleResources() {
  initNeedlelabResources();
  QStringList out;
  for (const QString& f : QDir(":/examples").entryList({"*.nlsession"}, QDir::Files, QDir::Name)) {
    out << ":/examples/" + f;
  }
  return out;
}

QString MainWindow::exampleTitle(const QString& resource) {
  QFile f(resource);
  if (!f.open(QIODevice::ReadOnly)) return QFileInfo(resource).completeBaseName();
  try {
    const Session s = parseSession(f.readAll().toStdString(), resource.toStdString());
    const QString first = QString::fromStdString(s.notes).section('\n', 0, 0).trimmed();
    if (!first.isEmpty()) return first;
  } catch (const std::exception&) {
  }
  return QFileInfo(resource).completeBaseName();
}

bool MainWindow::openExample(const QString& resource, QString* error) {
  QFile f(resource);
  if (!f.open(QIODevice::ReadOnly)) {
    if (error) *error = resource + ": cannot be read";
    return false;
  }
  Session s;
  try {
    s = parseSession(f.readAll().toStdString(), QFileInfo(resource).fileName().toStdString());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  live_ = ChartRun{};
  live_saved_steps_ = 0;
  // Not a file of the user's: Save asks where to keep it.
  doc_->replace(std::move(s), {});
  example_title_ = exampleTitle(resource);
  showNotes();
  updateTitle();
  view_->fitAll();
  setMessage("opened example: " + example_title_);
  return true;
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

QString MainWindow::shortcutsText() {
  return "<table cellpadding='3'>"
         "<tr><td><b>F10</b></td><td>Step: one control step</td></tr>"
         "<tr><td><b>F5</b></td><td>Run / Pause (toggles)</td></tr>"
         "<tr><td><b>Shift+F5</b></td><td>Reset the run (it stays on the charts)</td></tr>"
         "<tr><td><b>Ctrl+0</b></td><td>Fit the whole scene in the slice view</td></tr>"
         "<tr><td><b>Ctrl+E</b></td><td>Exaggerate lateral distances on and off</td></tr>"
         "<tr><td><b>Ctrl++ / Ctrl+−</b></td><td>Zoom the slice view in and out</td></tr>"
         "<tr><td><b>Delete</b></td><td>Delete the selected target (slice view)</td></tr>"
         "<tr><td><b>Ctrl+Z / Ctrl+Shift+Z</b></td><td>Undo / redo an edit</td></tr>"
         "<tr><td><b>Ctrl+O / Ctrl+S / Ctrl+Shift+S</b></td><td>Open, save, save session as</td></tr>"
         "<tr><td><b>Ctrl+Q</b></td><td>Quit (asks to save first)</td></tr>"
         "</table><p>Charts: drag a rectangle to zoom, right-click to see all the data, click a "
         "legend entry to hide or show its series.</p>";
}

QString MainWindow::aboutText() {
  return QString("<h3>NeedleLab %1</h3>"
                 "<p>Simulation and steering of bevel-tip biopsy needles through a movable "
                 "template into layered tissue.</p>"
                 "<p>The model and controllers follow Y. Wang, L. Al-Zogbi, J. Liu, L. Shepard, "
                 "A. Ghazi, J. Tokuda, S. Leonard, A. Krieger and I. Iordachita, <i>Shape "
                 "Manipulation of Bevel-Tip Needles for Prostate Biopsy Procedures: A Comparison of "
                 "Two Resolved-Rate Controllers</i>.</p>"
                 "<p>Built with Qt %2 (running %3) and Eigen %4.%5.%6.</p>"
                 "<p>Licence: none chosen yet by the project (there is no LICENSE file); ask the "
                 "NeedleLab team before redistributing.</p>")
      .arg(needlelabVersion())
      .arg(QT_VERSION_STR)
      .arg(qVersion())
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
}

// ---------------------------------------------------------------------------------------
// Study

void MainWindow::startStudy() { study_->start(); }
void MainWindow::cancelStudy() { study_->cancel(); }
bool MainWindow::studyRunning() const { return study_->running(); }
const std::vector<RunResult>& MainWindow::studyResults() const { return study_->results(); }

}  // namespace needlelab::ui
