#pragma once

#include <QMainWindow>
#include <QMap>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "io/session.h"
#include "run_charts.h"
#include "sim_worker.h"
#include "study/study.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QThread;
class QTimer;
class QUndoStack;

namespace needlelab::ui {

class SliceView;
class CalibrateDialog;

/// The NeedleLab window: slice view, targets, layer editor, controller panel, live charts,
/// study. All simulation runs on a worker thread; the window only renders snapshots.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Files. Each returns false with a message naming the file; the current work is kept.
  bool loadPhantomFile(const QString& file, QString* error);
  bool openSession(const QString& file, QString* error);
  bool saveSessionTo(const QString& file, QString* error);
  [[nodiscard]] Session session() const;

  // Plan edits (each one undoable). They return false, with lastMessage() saying why.
  bool addTarget(double x_mm, double y_mm);
  bool moveTarget(int id, double x_mm, double y_mm);
  bool deleteTarget(int id);
  bool renameTarget(int id, const QString& name);
  void selectTarget(int id);
  /// Replaces the phantom through the undo stack (validated first), then selects
  /// `select_after` (a target id) or keeps the selection.
  static constexpr int kKeepSelection = -2;
  bool editPhantom(const Phantom& edited, const QString& what, int select_after = kKeepSelection);

  // Exports.
  bool exportCharts(const QString& directory, const QString& stem, const QStringList& formats,
                    QString* error);
  bool exportSlice(const QString& file, QString* error);
  bool exportRunCsv(const QString& file, QString* error);

  /// The Calibrate dialog (created on first use), set to the current phantom.
  CalibrateDialog* calibrateDialog();

  // Study.
  void startStudy();
  void cancelStudy();
  [[nodiscard]] bool studyRunning() const { return study_thread_.joinable() && !study_done_; }

  // State for tests and the screenshot command.
  [[nodiscard]] const Phantom& phantom() const { return phantom_; }
  [[nodiscard]] int selectedTarget() const { return selected_; }
  [[nodiscard]] QUndoStack* undoStack() const { return undo_; }
  [[nodiscard]] SliceView* sliceView() const { return view_; }
  [[nodiscard]] RunCharts& charts() { return *charts_; }
  [[nodiscard]] QTableWidget* layerTable() const { return layer_table_; }
  [[nodiscard]] QTableWidget* studyTable() const { return study_table_; }
  [[nodiscard]] QPushButton* stepButton() const { return step_button_; }
  [[nodiscard]] QPushButton* runButton() const { return run_button_; }
  [[nodiscard]] QPushButton* pauseButton() const { return pause_button_; }
  [[nodiscard]] QPushButton* resetButton() const { return reset_button_; }
  [[nodiscard]] QComboBox* controllerCombo() const { return controller_combo_; }
  [[nodiscard]] QComboBox* taskCombo() const { return task_combo_; }
  [[nodiscard]] const SimSnapshot& lastSnapshot() const { return snapshot_; }
  [[nodiscard]] const std::vector<StepRecord>& liveSteps() const { return live_.steps; }
  [[nodiscard]] QString liveValuesText() const;
  [[nodiscard]] QString lastMessage() const { return last_message_; }
  [[nodiscard]] const std::vector<RunResult>& studyResults() const { return study_results_; }
  /// Renders pending snapshots now (the frame timer does it every 30 ms).
  void renderFrame();
  /// Event-loop responsiveness: between start and stop, the longest gap between the ticks
  /// of a 5 ms timer (ms), i.e. the longest time the window could not react.
  void startLatencyProbe();
  void stopLatencyProbe();
  [[nodiscard]] double maxStallMs() const { return max_stall_ms_; }

 signals:
  void configureRequested(const needlelab::Phantom& phantom, int target_id, needlelab::Task task,
                          const needlelab::ControllerSettings& settings);
  void stepRequested();
  void runRequested(int interval_ms);
  void pauseRequested();
  void resetRequested();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  friend class PhantomCommand;
  void buildUi();
  void buildMenus();
  void applyPhantom(const Phantom& p, int selected);
  void refreshTables();
  void refreshTargets();
  void reconfigure();
  void onSnapshot(const SimSnapshot& s);
  void onLayerCellChanged(int row, int col);
  void onParamCellChanged(int row, int col);
  ControllerSettings settingsFromPanel() const;
  void setMessage(const QString& m);
  void updateTitle();
  void showStudyRow(int row);
  void fillStudyTable();
  void keepLiveRun();
  [[nodiscard]] std::optional<RunTrace> liveTrace() const;
  void addRecentFile(const QString& file);

  Phantom phantom_;
  int selected_ = -1;
  QString session_file_;
  QString last_message_;
  QUndoStack* undo_ = nullptr;
  SliceView* view_ = nullptr;
  std::unique_ptr<RunCharts> charts_;
  QTableWidget* layer_table_ = nullptr;
  QTableWidget* param_table_ = nullptr;
  QListWidget* target_list_ = nullptr;
  QComboBox* task_combo_ = nullptr;
  QComboBox* controller_combo_ = nullptr;
  QDoubleSpinBox* scale_spin_ = nullptr;
  QComboBox* jacobian_combo_ = nullptr;
  QDoubleSpinBox* kp_spin_[3] = {};
  QDoubleSpinBox* regulation_spin_ = nullptr;
  QDoubleSpinBox* insertion_spin_ = nullptr;
  QDoubleSpinBox* lateral_spin_ = nullptr;
  QSpinBox* speed_spin_ = nullptr;
  QDoubleSpinBox* exaggeration_spin_ = nullptr;
  QPushButton *step_button_ = nullptr, *run_button_ = nullptr, *pause_button_ = nullptr,
              *reset_button_ = nullptr;
  QLabel* live_label_ = nullptr;
  QLabel* mouse_label_ = nullptr;
  QProgressBar* study_progress_ = nullptr;
  QPushButton *study_button_ = nullptr, *cancel_button_ = nullptr;
  QTableWidget* study_table_ = nullptr;
  QComboBox* study_task_combo_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  CalibrateDialog* calibrate_dialog_ = nullptr;

  QThread* sim_thread_ = nullptr;
  SimWorker* worker_ = nullptr;
  SimSnapshot snapshot_;
  int accepted_generation_ = 0;
  ChartRun live_;
  std::vector<RunTrace> kept_runs_;
  bool frame_dirty_ = false;
  QTimer* frame_timer_ = nullptr;
  QTimer* probe_timer_ = nullptr;
  qint64 last_probe_ms_ = 0;
  double max_stall_ms_ = 0.0;

  std::thread study_thread_;
  std::atomic<bool> study_cancel_{false};
  std::atomic<bool> study_done_{true};
  std::vector<RunResult> study_results_;
};

}  // namespace needlelab::ui
