#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>
#include <sstream>

#include "io/atomic_file.h"
#include "calibrate_dialog.h"
#include "slice_view.h"

namespace needlelab::ui {

namespace {

constexpr int kMaxKeptRuns = 6;
constexpr int kFrameMs = 30;  // chart and view refresh: coalesced, one replace per series
constexpr double kHolePitchMm = 5.0;

QString matrixText(const Eigen::Matrix3d& m) {
  QString s;
  for (int r = 0; r < 3; ++r) {
    s += QString("  [%1 %2 %3]\n")
             .arg(m(r, 0), 9, 'f', 4)
             .arg(m(r, 1), 9, 'f', 4)
             .arg(m(r, 2), 9, 'f', 4);
  }
  return s;
}

QString vecText(const Eigen::Vector3d& v) {
  return QString("[%1 mm, %2 mm, %3 %]")
      .arg(v[0], 0, 'f', 3)
      .arg(v[1], 0, 'f', 3)
      .arg(100.0 * v[2], 0, 'f', 2);
}

}  // namespace

/// One undoable edit of the phantom (targets or parameters): both versions kept whole.
class PhantomCommand : public QUndoCommand {
 public:
  PhantomCommand(MainWindow* w, Phantom before, int sel_before, Phantom after, int sel_after,
                 const QString& text)
      : QUndoCommand(text), w_(w), before_(std::move(before)), after_(std::move(after)),
        sel_before_(sel_before), sel_after_(sel_after) {}
  void undo() override { w_->applyPhantom(before_, sel_before_); }
  void redo() override { w_->applyPhantom(after_, sel_after_); }

 private:
  MainWindow* w_;
  Phantom before_, after_;
  int sel_before_, sel_after_;
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  undo_ = new QUndoStack(this);
  buildUi();
  buildMenus();

  // The simulation thread.
  sim_thread_ = new QThread(this);
  worker_ = new SimWorker;
  worker_->moveToThread(sim_thread_);
  connect(sim_thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(this, &MainWindow::configureRequested, worker_, &SimWorker::configure);
  connect(this, &MainWindow::stepRequested, worker_, &SimWorker::step);
  connect(this, &MainWindow::runRequested, worker_, &SimWorker::run);
  connect(this, &MainWindow::pauseRequested, worker_, &SimWorker::pause);
  connect(this, &MainWindow::resetRequested, worker_, &SimWorker::reset);
  connect(worker_, &SimWorker::snapshot, this, &MainWindow::onSnapshot);
  connect(worker_, &SimWorker::failed, this, [this](const QString& m) { setMessage(m); });
  sim_thread_->start();

  // Frame timer: render what arrived since the last frame.
  frame_timer_ = new QTimer(this);
  frame_timer_->setInterval(kFrameMs);
  connect(frame_timer_, &QTimer::timeout, this, &MainWindow::renderFrame);
  frame_timer_->start();

  connect(undo_, &QUndoStack::cleanChanged, this, [this] { updateTitle(); });
  QSettings settings("NeedleLab", "NeedleLab");
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  updateTitle();
}

MainWindow::~MainWindow() {
  cancelStudy();
  if (study_thread_.joinable()) study_thread_.join();
  sim_thread_->quit();
  sim_thread_->wait();
}

void MainWindow::buildUi() {
  view_ = new SliceView(this);
  setCentralWidget(view_);
  connect(view_, &SliceView::addTargetRequested, this, [this](double x, double y) { addTarget(x, y); });
  connect(view_, &SliceView::moveTargetRequested, this, [this](int id, double x, double y) { moveTarget(id, x, y); });
  connect(view_, &SliceView::deleteTargetRequested, this, [this](int id) { deleteTarget(id); });
  connect(view_, &SliceView::targetSelected, this, [this](int id) { selectTarget(id); });
  mouse_label_ = new QLabel("x — mm, y — mm", this);
  statusBar()->addPermanentWidget(mouse_label_);
  connect(view_, &SliceView::mouseMovedMm, this, [this](double x, double y) {
    mouse_label_->setText(QString("x %1 mm, y %2 mm").arg(x, 0, 'f', 2).arg(y, 0, 'f', 2));
  });

  // Targets.
  auto* targets = new QWidget;
  auto* tl = new QVBoxLayout(targets);
  target_list_ = new QListWidget;
  target_list_->setToolTip("Click the slice to add a target, drag it to move; double-click a row to rename");
  tl->addWidget(target_list_);
  auto* del = new QPushButton("Delete target");
  tl->addWidget(del);
  connect(del, &QPushButton::clicked, this, [this] { deleteTarget(selected_); });
  connect(target_list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row < static_cast<int>(phantom_.targets.size()) && phantom_.targets[row].id != selected_) {
      selectTarget(phantom_.targets[row].id);
    }
  });
  connect(target_list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    renameTarget(item->data(Qt::UserRole).toInt(), item->text().section(':', 0, 0).section(' ', 2).trimmed());
  });
  auto* targets_dock = new QDockWidget("Targets", this);
  targets_dock->setObjectName("targets");
  targets_dock->setWidget(targets);
  addDockWidget(Qt::LeftDockWidgetArea, targets_dock);

  // Layer and parameter editor.
  auto* editor = new QWidget;
  auto* el = new QVBoxLayout(editor);
  layer_table_ = new QTableWidget(0, 6);
  layer_table_->setHorizontalHeaderLabels({"name", "start [mm]", "end [mm]", "μ [Pa]", "α", "t_ref [mm]"});
  layer_table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layer_table_->verticalHeader()->setVisible(false);
  el->addWidget(new QLabel("Tissue layers"));
  el->addWidget(layer_table_);
  param_table_ = new QTableWidget(0, 1);
  param_table_->setHorizontalHeaderLabels({"value"});
  param_table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  el->addWidget(new QLabel("Needle, template and bevel"));
  el->addWidget(param_table_);
  connect(layer_table_, &QTableWidget::cellChanged, this, &MainWindow::onLayerCellChanged);
  connect(param_table_, &QTableWidget::cellChanged, this, &MainWindow::onParamCellChanged);
  auto* editor_dock = new QDockWidget("Phantom", this);
  editor_dock->setObjectName("phantom");
  editor_dock->setWidget(editor);
  addDockWidget(Qt::LeftDockWidgetArea, editor_dock);

  // Controller panel.
  auto* ctrl = new QWidget;
  auto* form = new QFormLayout(ctrl);
  task_combo_ = new QComboBox;
  task_combo_->addItem("point stabilisation", "point");
  task_combo_->addItem("path following", "path");
  form->addRow("Task", task_combo_);
  controller_combo_ = new QComboBox;
  controller_combo_->addItem("data-driven (regulated)", "data");
  controller_combo_->addItem("data-driven (unregulated)", "data-raw");
  controller_combo_->addItem("mechanics-based", "mech");
  form->addRow("Controller", controller_combo_);
  scale_spin_ = new QDoubleSpinBox;
  scale_spin_->setRange(0.1, 5.0);
  scale_spin_->setSingleStep(0.1);
  scale_spin_->setValue(1.5);
  scale_spin_->setToolTip("Model moduli = plant moduli × this (1.5: +50 %, 0.5: −50 %)");
  form->addRow("Model modulus scale", scale_spin_);
  jacobian_combo_ = new QComboBox;
  jacobian_combo_->addItem("central differences", "cd");
  jacobian_combo_->addItem("exact (linearised)", "exact");
  form->addRow("Model Jacobian", jacobian_combo_);
  const double kp_default[3] = {0.5, 1.0, 0.1};
  const char* kp_names[3] = {"Kp x", "Kp y", "Kp slope"};
  for (int i = 0; i < 3; ++i) {
    kp_spin_[i] = new QDoubleSpinBox;
    kp_spin_[i]->setRange(0.0, 2.0);
    kp_spin_[i]->setSingleStep(0.05);
    kp_spin_[i]->setValue(kp_default[i]);
    form->addRow(kp_names[i], kp_spin_[i]);
  }
  regulation_spin_ = new QDoubleSpinBox;
  regulation_spin_->setRange(0.01, 10.0);
  regulation_spin_->setValue(0.5);
  regulation_spin_->setSuffix(" mm");
  form->addRow("Lateral step bound", regulation_spin_);
  insertion_spin_ = new QDoubleSpinBox;
  insertion_spin_->setRange(0.05, 10.0);
  insertion_spin_->setValue(1.0);
  insertion_spin_->setSuffix(" mm");
  form->addRow("Insertion step bound", insertion_spin_);
  lateral_spin_ = new QDoubleSpinBox;
  lateral_spin_->setRange(1.0, 100.0);
  lateral_spin_->setValue(40.0);
  lateral_spin_->setSuffix(" mm");
  form->addRow("Lateral workspace ±", lateral_spin_);
  speed_spin_ = new QSpinBox;
  speed_spin_->setRange(0, 2000);
  speed_spin_->setValue(40);
  speed_spin_->setSuffix(" ms/step");
  form->addRow("Run speed", speed_spin_);
  for (QComboBox* c : {task_combo_, controller_combo_, jacobian_combo_}) {
    connect(c, &QComboBox::currentIndexChanged, this, [this] { reconfigure(); });
  }
  for (QDoubleSpinBox* s : {scale_spin_, regulation_spin_, insertion_spin_, lateral_spin_, kp_spin_[0], kp_spin_[1], kp_spin_[2]}) {
    connect(s, &QDoubleSpinBox::editingFinished, this, [this] { reconfigure(); });
  }
  auto* buttons = new QHBoxLayout;
  step_button_ = new QPushButton("Step");
  run_button_ = new QPushButton("Run");
  pause_button_ = new QPushButton("Pause");
  reset_button_ = new QPushButton("Reset");
  for (QPushButton* b : {step_button_, run_button_, pause_button_, reset_button_}) buttons->addWidget(b);
  form->addRow(buttons);
  connect(step_button_, &QPushButton::clicked, this, [this] { emit stepRequested(); });
  connect(run_button_, &QPushButton::clicked, this, [this] { emit runRequested(speed_spin_->value()); });
  connect(pause_button_, &QPushButton::clicked, this, [this] { emit pauseRequested(); });
  connect(reset_button_, &QPushButton::clicked, this, [this] { emit resetRequested(); });
  auto* clear_runs = new QPushButton("Clear overlaid runs");
  form->addRow(clear_runs);
  connect(clear_runs, &QPushButton::clicked, this, [this] {
    kept_runs_.clear();
    frame_dirty_ = true;
  });
  live_label_ = new QLabel;
  QFont mono("monospace");
  mono.setStyleHint(QFont::Monospace);
  mono.setPointSizeF(8.5);
  live_label_->setFont(mono);
  live_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  form->addRow(live_label_);
  auto* ctrl_dock = new QDockWidget("Controller", this);
  ctrl_dock->setObjectName("controller");
  ctrl_dock->setWidget(ctrl);
  addDockWidget(Qt::RightDockWidgetArea, ctrl_dock);

  // Lateral exaggeration, in the view's toolbar area of the status bar.
  exaggeration_spin_ = new QDoubleSpinBox;
  exaggeration_spin_->setRange(0.5, 20.0);
  exaggeration_spin_->setValue(view_->lateralExaggeration());
  exaggeration_spin_->setPrefix("lateral ×");
  statusBar()->addPermanentWidget(exaggeration_spin_);
  connect(exaggeration_spin_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    view_->setLateralExaggeration(v);
    view_->fitAll();
  });

  // Live charts.
  auto* tabs = new QTabWidget;
  charts_ = std::make_unique<RunCharts>(tabs);
  tabs->addTab(charts_->tip().widget(), "Tip");
  tabs->addTab(charts_->inputs().widget(), "Inputs");
  tabs->addTab(charts_->error().widget(), "Error");
  auto* charts_dock = new QDockWidget("Charts", this);
  charts_dock->setObjectName("charts");
  charts_dock->setWidget(tabs);
  tabs->setMinimumHeight(300);
  addDockWidget(Qt::BottomDockWidgetArea, charts_dock);

  // Study.
  auto* study = new QWidget;
  auto* sl = new QVBoxLayout(study);
  auto* sb = new QHBoxLayout;
  study_button_ = new QPushButton("Run 12-core study");
  cancel_button_ = new QPushButton("Cancel");
  cancel_button_->setEnabled(false);
  study_task_combo_ = new QComboBox;
  study_task_combo_->addItem("point stabilisation", "point");
  study_task_combo_->addItem("path following", "path");
  study_progress_ = new QProgressBar;
  sb->addWidget(study_button_);
  sb->addWidget(cancel_button_);
  sb->addWidget(new QLabel("show"));
  sb->addWidget(study_task_combo_);
  sb->addWidget(study_progress_);
  sl->addLayout(sb);
  study_table_ = new QTableWidget(0, 0);
  study_table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  study_table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  sl->addWidget(study_table_);
  connect(study_button_, &QPushButton::clicked, this, &MainWindow::startStudy);
  connect(cancel_button_, &QPushButton::clicked, this, &MainWindow::cancelStudy);
  connect(study_table_, &QTableWidget::cellClicked, this, [this](int row, int) { showStudyRow(row); });
  connect(study_task_combo_, &QComboBox::currentIndexChanged, this, [this] { fillStudyTable(); });
  auto* study_dock = new QDockWidget("Study", this);
  study_dock->setObjectName("study");
  study_dock->setWidget(study);
  addDockWidget(Qt::BottomDockWidgetArea, study_dock);
  tabifyDockWidget(charts_dock, study_dock);
  charts_dock->raise();
  targets_dock->setMinimumWidth(330);
  resize(1600, 1000);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("Open &phantom…", this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open phantom", {}, "Phantom (*.json)");
    QString err;
    if (!f.isEmpty() && !loadPhantomFile(f, &err)) QMessageBox::warning(this, "Open phantom", err);
  });
  file->addAction("&Open session…", QKeySequence::Open, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open session", {}, "NeedleLab session (*.nlsession *.json)");
    QString err;
    if (!f.isEmpty() && !openSession(f, &err)) QMessageBox::warning(this, "Open session", err);
  });
  recent_menu_ = file->addMenu("Open &recent");
  auto save_as = [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Save session", session_file_, "NeedleLab session (*.nlsession)");
    QString err;
    if (!f.isEmpty() && !saveSessionTo(f, &err)) QMessageBox::warning(this, "Save session", err);
  };
  file->addAction("&Save session", QKeySequence::Save, this, [this, save_as] {
    QString err;
    if (session_file_.isEmpty()) {
      save_as();
    } else if (!saveSessionTo(session_file_, &err)) {
      QMessageBox::warning(this, "Save session", err);
    }
  });
  file->addAction("Save session &as…", QKeySequence::SaveAs, this, save_as);
  file->addSeparator();
  file->addAction("Export &charts (PNG, SVG, PDF)…", this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Export charts to");
    QString err;
    if (!d.isEmpty() && !exportCharts(d, "needlelab", {"png", "svg", "pdf"}, &err)) QMessageBox::warning(this, "Export", err);
  });
  file->addAction("Export run &data (CSV)…", this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Export run", {}, "CSV (*.csv)");
    QString err;
    if (!f.isEmpty() && !exportRunCsv(f, &err)) QMessageBox::warning(this, "Export", err);
  });
  file->addAction("Export s&lice view (PNG, SVG)…", this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Export slice", {}, "PNG (*.png);;SVG (*.svg)");
    QString err;
    if (!f.isEmpty() && !exportSlice(f, &err)) QMessageBox::warning(this, "Export", err);
  });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  QMenu* view = menuBar()->addMenu("&View");
  view->addAction("&Fit to view", this, [this] { view_->fitAll(); });
  view->addAction("Zoom &in", QKeySequence::ZoomIn, this, [this] { view_->scale(1.25, 1.25); });
  view->addAction("Zoom &out", QKeySequence::ZoomOut, this, [this] { view_->scale(0.8, 0.8); });
  QMenu* tools = menuBar()->addMenu("&Tools");
  tools->addAction("&Calibrate phantom to measurements…", this, [this] { calibrateDialog()->show(); });
  QSettings settings("NeedleLab", "NeedleLab");
  for (const QString& f : settings.value("recentFiles").toStringList()) {
    recent_menu_->addAction(f, this, [this, f] {
      QString err;
      const bool ok = f.endsWith(".nlsession") ? openSession(f, &err) : loadPhantomFile(f, &err);
      if (!ok) QMessageBox::warning(this, "Open", err);
    });
  }
}

void MainWindow::addRecentFile(const QString& file) {
  QSettings settings("NeedleLab", "NeedleLab");
  QStringList files = settings.value("recentFiles").toStringList();
  files.removeAll(file);
  files.prepend(file);
  while (files.size() > 8) files.removeLast();
  settings.setValue("recentFiles", files);
}

void MainWindow::setMessage(const QString& m) {
  last_message_ = m;
  statusBar()->showMessage(m, 10000);
}

void MainWindow::updateTitle() {
  const QString name = session_file_.isEmpty() ? QString::fromStdString(phantom_.name)
                                               : QFileInfo(session_file_).fileName();
  setWindowTitle(QString("NeedleLab — %1[*]").arg(name));
  setWindowModified(!undo_->isClean());
}

// ---------------------------------------------------------------------------------------
// Files

bool MainWindow::loadPhantomFile(const QString& file, QString* error) {
  try {
    Phantom p = loadPhantom(file.toStdString());
    undo_->clear();
    session_file_.clear();
    kept_runs_.clear();
    applyPhantom(p, p.targets.empty() ? -1 : p.targets.back().id);
    addRecentFile(file);
    updateTitle();
    view_->fitAll();
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    setMessage(e.what());
    return false;
  }
}

Session MainWindow::session() const {
  Session s;
  s.phantom = phantom_;
  s.selected_target = selected_;
  s.task = task_combo_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  s.controller = settingsFromPanel();
  s.runs = kept_runs_;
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
  session_file_ = file;
  undo_->setClean();
  addRecentFile(file);
  updateTitle();
  setMessage("saved " + file);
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
  undo_->clear();
  session_file_ = file;
  kept_runs_ = s.runs;
  // Controller panel from the session (without reconfiguring per widget).
  for (QWidget* w : std::initializer_list<QWidget*>{task_combo_, controller_combo_, jacobian_combo_}) w->blockSignals(true);
  task_combo_->setCurrentIndex(s.task == Task::kPathFollowing ? 1 : 0);
  const bool data_driven = s.controller.jacobian == JacobianSource::kBroyden;
  controller_combo_->setCurrentIndex(data_driven ? (s.controller.regulate ? 0 : 1) : 2);
  jacobian_combo_->setCurrentIndex(s.controller.jacobian == JacobianSource::kModelExact ? 1 : 0);
  scale_spin_->setValue(s.controller.model_modulus_scale);
  for (int i = 0; i < 3; ++i) kp_spin_[i]->setValue(s.controller.kp[i]);
  regulation_spin_->setValue(s.controller.regulation_bound_mm);
  insertion_spin_->setValue(s.controller.max_insertion_step_mm);
  lateral_spin_->setValue(s.controller.lateral_limit_mm);
  for (QWidget* w : std::initializer_list<QWidget*>{task_combo_, controller_combo_, jacobian_combo_}) w->blockSignals(false);
  applyPhantom(s.phantom, s.selected_target);
  addRecentFile(file);
  updateTitle();
  view_->fitAll();
  return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (isWindowModified() && qEnvironmentVariableIsEmpty("NEEDLELAB_NO_PROMPT")) {
    const auto answer = QMessageBox::question(this, "NeedleLab", "Save changes to the session before quitting?",
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel) {
      e->ignore();
      return;
    }
    if (answer == QMessageBox::Save) {
      QString err;
      const QString f = session_file_.isEmpty()
                            ? QFileDialog::getSaveFileName(this, "Save session", {}, "NeedleLab session (*.nlsession)")
                            : session_file_;
      if (f.isEmpty() || !saveSessionTo(f, &err)) {
        e->ignore();
        return;
      }
    }
  }
  QSettings settings("NeedleLab", "NeedleLab");
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  e->accept();
}

// ---------------------------------------------------------------------------------------
// Edits

void MainWindow::applyPhantom(const Phantom& p, int selected) {
  phantom_ = p;
  selected_ = p.findTarget(selected) ? selected : -1;
  view_->setPhantom(phantom_);
  view_->setSelectedTarget(selected_);
  refreshTables();
  refreshTargets();
  updateTitle();
  reconfigure();
}

bool MainWindow::editPhantom(const Phantom& edited, const QString& what, int select_after) {
  std::string err = validateScene(edited.scene);
  if (err.empty()) err = validateTargets(edited.scene, edited.targets);
  if (!err.empty()) {
    setMessage(what + " refused: " + QString::fromStdString(err));
    refreshTables();  // show the values actually in force
    return false;
  }
  int sel = select_after == kKeepSelection ? selected_ : select_after;
  if (!edited.findTarget(sel)) sel = edited.targets.empty() ? -1 : edited.targets.back().id;
  undo_->push(new PhantomCommand(this, phantom_, selected_, edited, sel, what));
  return true;
}

bool MainWindow::addTarget(double x_mm, double y_mm) {
  if (phantom_.scene.tissue.layerAt(x_mm) < 0 || x_mm <= 0.0) {
    setMessage(QString("no target added: x = %1 mm is outside the tissue (refused)").arg(x_mm, 0, 'f', 1));
    return false;
  }
  Phantom p = phantom_;
  int id = 1;
  for (const Target& t : p.targets) id = std::max(id, t.id + 1);
  Target t;
  t.id = id;
  t.depth_mm = x_mm;
  t.y_mm = y_mm;
  p.targets.push_back(t);
  return editPhantom(p, QString("add target %1").arg(id), id);
}

bool MainWindow::moveTarget(int id, double x_mm, double y_mm) {
  Phantom p = phantom_;
  for (Target& t : p.targets) {
    if (t.id == id) {
      t.depth_mm = x_mm;
      t.y_mm = y_mm;
      t.has_slope = false;
    }
  }
  if (phantom_.scene.tissue.layerAt(x_mm) < 0) {
    setMessage(QString("target %1 not moved: x = %2 mm is outside the tissue").arg(id).arg(x_mm, 0, 'f', 1));
    view_->setPhantom(phantom_);
    return false;
  }
  return editPhantom(p, QString("move target %1").arg(id));
}

bool MainWindow::deleteTarget(int id) {
  Phantom p = phantom_;
  const auto it = std::find_if(p.targets.begin(), p.targets.end(), [id](const Target& t) { return t.id == id; });
  if (it == p.targets.end()) {
    setMessage("no target selected");
    return false;
  }
  p.targets.erase(it);
  return editPhantom(p, QString("delete target %1").arg(id));
}

bool MainWindow::renameTarget(int id, const QString& name) {
  Phantom p = phantom_;
  for (Target& t : p.targets) {
    if (t.id == id) {
      if (t.name == name.toStdString()) return true;
      t.name = name.toStdString();
    }
  }
  return editPhantom(p, QString("rename target %1").arg(id));
}

void MainWindow::selectTarget(int id) {
  if (id == selected_ || !phantom_.findTarget(id)) return;
  selected_ = id;
  view_->setSelectedTarget(id);
  refreshTargets();
  reconfigure();
}

void MainWindow::refreshTargets() {
  target_list_->blockSignals(true);
  target_list_->clear();
  QMap<int, TargetInfo> info;
  for (const Target& t : phantom_.targets) {
    QString line = QString("Target %1%2: depth %3 mm, y %4 mm")
                       .arg(t.id)
                       .arg(t.name.empty() ? QString() : " " + QString::fromStdString(t.name))
                       .arg(t.depth_mm, 0, 'f', 2)
                       .arg(t.y_mm, 0, 'f', 2);
    const auto entry = snapshot_.entry_offsets_mm.find(t.id);
    if (entry != snapshot_.entry_offsets_mm.end()) {
      const double hole = std::round(entry->second / kHolePitchMm) * kHolePitchMm;
      line += QString(", entry %1 mm (hole %2 mm)").arg(entry->second, 0, 'f', 2).arg(hole, 0, 'f', 0);
      info[t.id] = {entry->second, hole};
    }
    auto* item = new QListWidgetItem(line, target_list_);
    item->setData(Qt::UserRole, t.id);
    item->setFlags(item->flags() | Qt::ItemIsEditable);
    if (t.id == selected_) target_list_->setCurrentItem(item);
  }
  target_list_->blockSignals(false);
  view_->setTargetInfo(info);
}

void MainWindow::refreshTables() {
  layer_table_->blockSignals(true);
  const auto& layers = phantom_.scene.tissue.layers;
  layer_table_->setRowCount(static_cast<int>(layers.size()));
  for (int r = 0; r < static_cast<int>(layers.size()); ++r) {
    const Layer& l = layers[r];
    const QString cells[6] = {QString::fromStdString(l.name), QString::number(l.x_start_mm),
                              QString::number(l.x_end_mm), QString::number(l.mu_pa),
                              QString::number(l.alpha), QString::number(l.t_ref_mm)};
    for (int c = 0; c < 6; ++c) layer_table_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  layer_table_->blockSignals(false);

  param_table_->blockSignals(true);
  const Scene& s = phantom_.scene;
  const std::pair<QString, double> rows[] = {
      {"needle length [mm]", s.needle.length_mm},
      {"outer diameter [mm]", s.needle.outer_diameter_mm},
      {"inner diameter [mm]", s.needle.inner_diameter_mm},
      {"Young's modulus [MPa]", s.needle.youngs_modulus_mpa},
      {"element length [mm]", s.needle.element_length_mm},
      {"template x [mm]", s.needle_template.x_mm},
      {"template enabled (1/0)", s.needle_template.enabled ? 1.0 : 0.0},
      {"bevel offset b [mm]", s.bevel.offset_mm},
      {"contact interval Δc [mm]", s.bevel.contact_interval_mm},
      {"smoothing w", s.bevel.smoothing}};
  param_table_->setRowCount(10);
  QStringList labels;
  for (int r = 0; r < 10; ++r) {
    labels << rows[r].first;
    param_table_->setItem(r, 0, new QTableWidgetItem(QString::number(rows[r].second)));
  }
  param_table_->setVerticalHeaderLabels(labels);
  param_table_->blockSignals(false);
}

void MainWindow::onLayerCellChanged(int row, int col) {
  Phantom p = phantom_;
  Layer& l = p.scene.tissue.layers[row];
  const QString text = layer_table_->item(row, col)->text();
  if (col == 0) {
    l.name = text.toStdString();
  } else {
    bool ok = false;
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v)) {
      setMessage(QString("layer '%1': '%2' is not a number").arg(QString::fromStdString(l.name), text));
      refreshTables();
      return;
    }
    double* fields[6] = {nullptr, &l.x_start_mm, &l.x_end_mm, &l.mu_pa, &l.alpha, &l.t_ref_mm};
    *fields[col] = v;
  }
  editPhantom(p, QString("edit layer %1").arg(QString::fromStdString(l.name)));
}

void MainWindow::onParamCellChanged(int row, int) {
  bool ok = false;
  const QString text = param_table_->item(row, 0)->text();
  const double v = text.toDouble(&ok);
  if (!ok || !std::isfinite(v)) {
    setMessage(QString("'%1' is not a number").arg(text));
    refreshTables();
    return;
  }
  Phantom p = phantom_;
  Scene& s = p.scene;
  double* fields[10] = {&s.needle.length_mm, &s.needle.outer_diameter_mm, &s.needle.inner_diameter_mm,
                        &s.needle.youngs_modulus_mpa, &s.needle.element_length_mm, &s.needle_template.x_mm,
                        nullptr, &s.bevel.offset_mm, &s.bevel.contact_interval_mm, &s.bevel.smoothing};
  if (row == 6) {
    s.needle_template.enabled = v != 0.0;
  } else {
    *fields[row] = v;
  }
  editPhantom(p, "edit " + param_table_->verticalHeaderItem(row)->text());
}

// ---------------------------------------------------------------------------------------
// Simulation

ControllerSettings MainWindow::settingsFromPanel() const {
  const QString kind = controller_combo_->currentData().toString();
  ControllerSettings s = controllerByName(kind == "mech" ? "mech" : kind.toStdString());
  if (kind == "mech") {
    s.model_modulus_scale = scale_spin_->value();
    s.jacobian = jacobian_combo_->currentData().toString() == "exact" ? JacobianSource::kModelExact
                                                                     : JacobianSource::kModelCentralDifference;
    std::ostringstream name;
    name << "mech*" << s.model_modulus_scale << (s.jacobian == JacobianSource::kModelExact ? "-exact" : "");
    s.name = name.str();
  }
  for (int i = 0; i < 3; ++i) s.kp[i] = kp_spin_[i]->value();
  s.regulation_bound_mm = regulation_spin_->value();
  s.max_insertion_step_mm = insertion_spin_->value();
  s.lateral_limit_mm = lateral_spin_->value();
  return s;
}

void MainWindow::reconfigure() {
  const bool mech = controller_combo_->currentData().toString() == "mech";
  scale_spin_->setEnabled(mech);
  jacobian_combo_->setEnabled(mech);
  regulation_spin_->setEnabled(controller_combo_->currentData().toString() == "data");
  keepLiveRun();
  live_ = ChartRun{};
  accepted_generation_ = snapshot_.generation + 1;
  const Task task = task_combo_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  emit configureRequested(phantom_, selected_, task, settingsFromPanel());
}

std::optional<RunTrace> MainWindow::liveTrace() const {
  if (live_.steps.empty() || !snapshot_.has_plan) return std::nullopt;
  RunTrace t;
  t.label = live_.label.toStdString();
  t.target_id = snapshot_.plan.target.id;
  t.task = task_combo_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  t.controller = settingsFromPanel().name;
  t.stop = snapshot_.stop;
  t.initial_inputs = live_.initial_inputs;
  t.steps = live_.steps;
  return t;
}

void MainWindow::keepLiveRun() {
  // A run with steps is kept for overlaying (the newest kMaxKeptRuns).
  std::optional<RunTrace> t = liveTrace();
  if (!t) return;
  kept_runs_.push_back(std::move(*t));
  if (kept_runs_.size() > kMaxKeptRuns) kept_runs_.erase(kept_runs_.begin());
}

void MainWindow::onSnapshot(const SimSnapshot& s) {
  if (s.generation < accepted_generation_) return;  // from a scene already replaced
  if (s.generation != snapshot_.generation) {
    // A reset or a new scene: a run that moved joins the overlays.
    keepLiveRun();
    live_ = ChartRun{};
  }
  snapshot_ = s;
  live_.steps.insert(live_.steps.end(), s.new_steps.begin(), s.new_steps.end());
  live_.start = s.start;
  live_.initial_inputs = s.initial_inputs;
  live_.label = QString("T%1 %2").arg(s.plan.target.id).arg(QString::fromStdString(settingsFromPanel().name));
  live_.desired_path.clear();
  if (s.has_plan) {
    live_.desired_path = s.plan.waypoints;
    live_.desired_path.push_back(s.plan.goal);
  }
  if (s.new_steps.empty()) refreshTargets();  // a new plan: entry offsets changed
  if (!s.message.isEmpty()) setMessage(s.message);
  frame_dirty_ = true;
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
  o.lambda_warn = phantom_.scene.tissue.lambda_warn;
  for (const TipState& d : live_.desired_path) o.desired_path.append({d[0], d[1]});
  o.tip_trace.append({live_.start[0], live_.start[1]});
  for (const StepRecord& r : live_.steps) o.tip_trace.append({r.y_after[0], r.y_after[1]});
  view_->setOverlay(o);
  // Charts: kept runs of the same target, then the live one.
  std::vector<ChartRun> runs;
  for (const RunTrace& t : kept_runs_) {
    if (!snapshot_.has_plan || t.target_id != snapshot_.plan.target.id) continue;
    ChartRun c;
    c.label = QString::fromStdString(t.label);
    c.initial_inputs = t.initial_inputs;
    c.steps = t.steps;
    c.start = t.steps.empty() ? TipState::Zero() : t.steps.front().y;
    runs.push_back(std::move(c));
  }
  runs.push_back(live_);
  charts_->show(runs);
  live_label_->setText(liveValuesText());
}

QString MainWindow::liveValuesText() const {
  if (!snapshot_.has_plan) return "Select or add a target to plan and steer.";
  QString t;
  t += QString("target %1: goal %2\n").arg(snapshot_.plan.target.id).arg(vecText(snapshot_.plan.goal));
  t += QString("entry offset %1 mm\n").arg(snapshot_.plan.y_entry_mm, 0, 'f', 3);
  t += QString("step %1  %2\n").arg(live_.steps.size()).arg(stopReasonName(snapshot_.stop));
  if (!live_.steps.empty()) {
    const StepRecord& r = live_.steps.back();
    t += "y    " + vecText(r.y_after) + "\n";
    t += "y_d  " + vecText(r.y_desired) + "\n";
    t += QString("err  %1 mm   cond(J) %2%3\n").arg(r.err_mm, 0, 'f', 3).arg(r.condition, 0, 'g', 4).arg(r.damped ? " (damped)" : "");
    QStringList sat;
    if (r.regulated) sat << "regulated";
    if (r.insertion_clipped) sat << "insertion clipped";
    if (r.lateral_limited) sat << "workspace limit";
    if (!sat.isEmpty()) t += "saturation: " + sat.join(", ") + "\n";
    t += "J used by the controller:\n" + matrixText(r.jacobian);
  }
  if (snapshot_.broyden.cwiseAbs().maxCoeff() > 0.0) t += "data-driven J (Broyden):\n" + matrixText(snapshot_.broyden);
  t += "mechanics J (nominal model):\n" + matrixText(snapshot_.model_j);
  return t;
}

// ---------------------------------------------------------------------------------------
// Export

bool MainWindow::exportCharts(const QString& directory, const QString& stem, const QStringList& formats,
                              QString* error) {
  renderFrame();
  return charts_->exportAll(directory, stem, formats, error);
}

bool MainWindow::exportSlice(const QString& file, QString* error) {
  renderFrame();
  return exportWidget(view_, file, view_->size().expandedTo(QSize(800, 500)), error);
}

bool MainWindow::exportRunCsv(const QString& file, QString* error) {
  if (!snapshot_.has_plan) {
    if (error) *error = "no run to export: select a target first";
    return false;
  }
  RunResult r;
  r.plan = snapshot_.plan;
  r.initial_inputs = live_.initial_inputs;
  r.history = live_.steps;
  try {
    writeFileAtomically(file.toStdString(), runStepsCsv(r));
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
              Phantom p = phantom_;
              p.scene = calibrated.scene;
              editPhantom(p, what);
            });
  }
  calibrate_dialog_->setPhantom(phantom_);
  return calibrate_dialog_;
}

// ---------------------------------------------------------------------------------------
// Study

void MainWindow::startStudy() {
  if (studyRunning()) return;
  if (study_thread_.joinable()) study_thread_.join();
  study_cancel_ = false;
  study_done_ = false;
  study_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  study_progress_->setValue(0);
  const Phantom phantom = phantom_;
  study_thread_ = std::thread([this, phantom] {
    std::vector<RunResult> results;
    QString error;
    try {
      results = runStudy(phantom, StudySpec{}, [this](int done, int total) {
        QMetaObject::invokeMethod(this, [this, done, total] {
          study_progress_->setMaximum(total);
          study_progress_->setValue(done);
        }, Qt::QueuedConnection);
      }, &study_cancel_);
    } catch (const std::exception& e) {
      error = e.what();
    }
    QMetaObject::invokeMethod(this, [this, results = std::move(results), error]() mutable {
      study_done_ = true;
      study_button_->setEnabled(true);
      cancel_button_->setEnabled(false);
      if (!error.isEmpty()) {
        setMessage("study failed: " + error);
        return;
      }
      study_results_ = std::move(results);
      fillStudyTable();
      int ok = 0;
      for (const RunResult& r : study_results_) ok += r.success();
      setMessage(study_cancel_ ? QString("study cancelled: %1 runs finished").arg(study_results_.size())
                               : QString("study: %1 of %2 runs reached the goal").arg(ok).arg(study_results_.size()));
    }, Qt::QueuedConnection);
  });
}

void MainWindow::cancelStudy() { study_cancel_ = true; }

void MainWindow::fillStudyTable() {
  const Task task = study_task_combo_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  QStringList controllers;
  QList<int> targets;
  for (const RunResult& r : study_results_) {
    if (!controllers.contains(QString::fromStdString(r.controller))) controllers << QString::fromStdString(r.controller);
    if (!targets.contains(r.plan.target.id)) targets << r.plan.target.id;
  }
  study_table_->clear();
  study_table_->setColumnCount(3 + static_cast<int>(controllers.size()));
  QStringList headers = {"Target", "Depth [mm]", "Deflection [mm]"};
  for (const QString& c : controllers) headers << c + "  P base / template [%]";
  study_table_->setHorizontalHeaderLabels(headers);
  study_table_->setRowCount(static_cast<int>(targets.size()));
  for (int row = 0; row < targets.size(); ++row) {
    for (const RunResult& r : study_results_) {
      if (r.plan.target.id != targets[row] || r.task != task) continue;
      study_table_->setItem(row, 0, new QTableWidgetItem(QString::number(r.plan.target.id)));
      study_table_->setItem(row, 1, new QTableWidgetItem(QString::number(r.plan.target.depth_mm, 'f', 2)));
      study_table_->setItem(row, 2, new QTableWidgetItem(QString::number(r.plan.target.y_mm, 'f', 2)));
      const int col = 3 + static_cast<int>(controllers.indexOf(QString::fromStdString(r.controller)));
      auto* item = new QTableWidgetItem(QString("%1 / %2%3")
                                            .arg(r.effort.p_base, 0, 'f', 2)
                                            .arg(r.effort.p_template, 0, 'f', 2)
                                            .arg(r.success() ? "" : QString(" ✗ ") + stopReasonName(r.stop)));
      if (!r.success()) item->setForeground(Qt::red);
      study_table_->setItem(row, col, item);
    }
  }
  study_table_->resizeColumnsToContents();
}

void MainWindow::showStudyRow(int row) {
  if (row < 0 || !study_table_->item(row, 0)) return;
  const int id = study_table_->item(row, 0)->text().toInt();
  const Task task = study_task_combo_->currentData().toString() == "path" ? Task::kPathFollowing : Task::kPointStabilization;
  std::vector<ChartRun> runs;
  for (const RunResult& r : study_results_) {
    if (r.plan.target.id != id || r.task != task) continue;
    ChartRun c;
    c.label = QString::fromStdString(r.controller);
    c.initial_inputs = r.initial_inputs;
    c.steps = r.history;
    c.start = r.history.empty() ? TipState::Zero() : r.history.front().y;
    if (runs.empty()) {
      c.desired_path = r.plan.waypoints;
      c.desired_path.push_back(r.plan.goal);
    }
    runs.push_back(std::move(c));
  }
  charts_->show(runs);
  setMessage(QString("study runs of target %1 (%2)").arg(id).arg(taskName(task)));
}

}  // namespace needlelab::ui
