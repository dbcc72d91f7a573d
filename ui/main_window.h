#pragma once

#include <QLineF>
#include <QIcon>
#include <QMainWindow>
#include <QSize>
#include <memory>
#include <optional>

#include "run_charts.h"
#include "session/session.h"
#include "sim_worker.h"
#include "study/study.h"

class QAction;
class QLockFile;
class QComboBox;
class QLabel;
class QProgressDialog;
class QPushButton;
class QTableWidget;
class QTabWidget;
class QTextBrowser;
class QThread;
class QTimer;
class QUndoStack;

class QSlider;

namespace needlelab::ui {

class BackgroundJob;
class CalibrateDialog;
class ControllerPanel;
class Dialogs;
class Document;
class PhantomEditor;
class RobustnessPanel;
class SliceView;
class StudyPanel;
class TargetsPanel;

/// The NeedleLab window: docks, menus and their wiring around one Document. The panels
/// (targets, phantom editor, controller, study) edit and observe the document; the
/// simulation runs on a worker thread and the window renders its snapshots.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Files. Each returns false with a message naming the file; the current work is kept.
  // (The menu actions ask to save unsaved changes first; these do not.)
  bool loadPhantomFile(const QString& file, QString* error);
  bool openSession(const QString& file, QString* error);
  bool saveSessionTo(const QString& file, QString* error);
  /// The document as saved, with the run in progress.
  [[nodiscard]] Session session() const;
  /// Unsaved changes: edits, kept runs or steps of the live run since the last save.
  [[nodiscard]] bool hasUnsavedChanges() const;

  /// Replaces the dialogs (tests answer them).
  void setDialogs(std::unique_ptr<Dialogs> dialogs);

  // Plan edits (each one undoable). They return false, with lastMessage() saying why.
  bool addTarget(double x_mm, double y_mm);
  bool moveTarget(int id, double x_mm, double y_mm);
  bool deleteTarget(int id);
  bool renameTarget(int id, const QString& name);
  void selectTarget(int id);

  // Exports. Chart files are <stem>_{tip,inputs,error,conditioning}.<format>; existing ones are replaced
  // only with `replace`.
  bool exportCharts(const QString& directory, const QString& stem, const QStringList& formats,
                    QString* error, bool replace = false);
  /// The slice scene rendered at `size` (PNG at two device pixels per pixel, SVG, PDF).
  bool exportSlice(const QString& file, QString* error, QSize size = kSliceExportSize);
  /// Starts the plan report: `file` (.pdf) and the same rows as CSV beside it (.csv), of the
  /// plan as it is now. Its runs go on reportJob() with a progress dialog that can cancel;
  /// when they end, the PDF and then the CSV are written (or a warning says why not). Asks
  /// before replacing an existing CSV. False with the reason if it cannot start.
  bool startPlanReport(const QString& file, QString* error);
  [[nodiscard]] BackgroundJob& reportJob() const { return *report_job_; }
  /// The slice image under the plan (PNG, JPEG, DICOM): false with the reason if it cannot
  /// be read (the plan is kept). Each change below is one undoable edit.
  bool importSliceImage(const QString& file, QString* error);
  /// The two points' true distance is asked; the first point keeps its place.
  void setImageScale(QPointF first_mm, QPointF second_mm);
  void moveImage(double dx_mm, double dy_mm);
  void setImageOpacity(double opacity);
  /// The live run's CSV and its metadata sidecar (<file>.meta.json).
  bool exportRunCsv(const QString& file, QString* error);
  /// The study's summary table (as summary.csv).
  bool exportStudyCsv(const QString& file, QString* error);
  /// Every run the charts overlay (kept runs of the shown target and the live run), one long
  /// table with the run's number and label first.
  bool exportOverlaidRunsCsv(const QString& file, QString* error);
  static constexpr QSize kSliceExportSize{1200, 700};

  // Help.
  /// The application icon: the SVG and its PNG sizes from resources/.
  [[nodiscard]] static QIcon applicationIcon();
  /// The bundled example sessions (":/examples/*.nlsession"), in order.
  [[nodiscard]] static QStringList exampleResources();
  /// An example's title: the first line of its notes.
  [[nodiscard]] static QString exampleTitle(const QString& resource);
  /// Opens a bundled example (not as a file of the user's: Save asks where).
  bool openExample(const QString& resource, QString* error);
  [[nodiscard]] static QString shortcutsText();
  [[nodiscard]] static QString aboutText();
  /// "target 9 · point · mechanics −50 %": how legends and kept runs name a run.
  [[nodiscard]] static QString runLabel(int target_id, Task task, const ControllerSettings& settings);
  [[nodiscard]] QString jacobiansText() const;
  [[nodiscard]] QTextBrowser* notesView() const { return notes_; }
  [[nodiscard]] QTabWidget* chartTabs() const { return charts_tabs_; }
  /// Keeps the window on its screen (a restored geometry from a larger screen).
  void clampToScreen();

  // Autosave and recovery. Unsaved work is written every autosaveIntervalS() seconds
  // (setting "autosave/interval_s", default 60, 0 for never) to recoveryFile(); a normal
  // quit or a save removes it. A recovery file of a process that is gone (a crash, a kill)
  // is offered at the next start.
  [[nodiscard]] static QString recoveryDirectory();
  [[nodiscard]] static QString recoveryFileOf(qint64 pid);
  [[nodiscard]] QString recoveryFile() const;
  [[nodiscard]] static int autosaveIntervalS();
  /// Writes the unsaved work now (removes the recovery file when there is none).
  void autosaveNow();
  /// Offers the work of a window that did not close normally; true if it was recovered.
  bool offerRecovery();

  /// The Calibrate dialog (created on first use), set to the current phantom.
  CalibrateDialog* calibrateDialog();

  // Study.
  void startStudy();
  void cancelStudy();
  [[nodiscard]] bool studyRunning() const;
  [[nodiscard]] const std::vector<RunResult>& studyResults() const;

  // The parts, for tests and the screenshot command.
  [[nodiscard]] Document& document() const { return *doc_; }
  [[nodiscard]] const Phantom& phantom() const;
  [[nodiscard]] int selectedTarget() const;
  [[nodiscard]] QUndoStack* undoStack() const;
  [[nodiscard]] SliceView* sliceView() const { return view_; }
  [[nodiscard]] RunCharts& charts() { return *charts_; }
  [[nodiscard]] TargetsPanel* targetsPanel() const { return targets_; }
  [[nodiscard]] ControllerPanel* controllerPanel() const { return controller_; }
  [[nodiscard]] StudyPanel* studyPanel() const { return study_; }
  [[nodiscard]] RobustnessPanel* robustnessPanel() const { return robustness_; }
  [[nodiscard]] QTableWidget* layerTable() const;
  [[nodiscard]] QTableWidget* studyTable() const;
  [[nodiscard]] QPushButton* stepButton() const;
  [[nodiscard]] QPushButton* runButton() const;
  [[nodiscard]] QPushButton* pauseButton() const;
  [[nodiscard]] QPushButton* resetButton() const;
  [[nodiscard]] QComboBox* controllerCombo() const;
  [[nodiscard]] QComboBox* taskCombo() const;
  /// Menu actions by their object name ("open_session", "save_session_as", "export_charts",
  /// "export_slice", "export_run", "open_phantom", "quit").
  [[nodiscard]] QAction* action(const QString& name) const;
  [[nodiscard]] const SimSnapshot& lastSnapshot() const { return snapshot_; }
  [[nodiscard]] const std::vector<StepRecord>& liveSteps() const { return live_.steps; }
  [[nodiscard]] QString liveValuesText() const;
  /// Stretches of the planned path and of the live needle within the organ margin of an
  /// organ at risk: the proximity and the segment (mm), in path order.
  struct NearOrgans {
    std::vector<std::pair<OrganProximity, QLineF>> planned, needle;
  };
  [[nodiscard]] NearOrgans nearOrgans() const;
  /// The margin around organs at risk (setting plan/organ_margin_mm, default 2 mm).
  [[nodiscard]] double organMarginMm() const;
  /// Every target's entry, template hole and warnings, as the simulation last sent them.
  [[nodiscard]] const std::map<int, TargetCheck>& targetChecks() const { return target_checks_; }
  void setOrganMarginMm(double margin_mm);
  [[nodiscard]] QString lastMessage() const { return last_message_; }
  /// Why the simulation could not plan or step the current scene ("" when it could).
  [[nodiscard]] QString simulationFailure() const { return sim_failure_; }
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
  void buildDocks();
  void buildMenus();
  QAction* addAction(QMenu* menu, const QString& name, const QString& text,
                     const std::function<void()>& handler);
  /// Asks to save unsaved changes before they would be replaced; false if the user cancels.
  bool maybeSave(const QString& why);
  /// "Save as" through the dialogs; false if cancelled or failed.
  bool saveAs();
  void exportChartsInteractive();
  void reconfigure();
  void onSnapshot(const SimSnapshot& s);
  void setMessage(const QString& m);
  void updateTitle();
  void keepLiveRun();
  [[nodiscard]] std::optional<RunTrace> liveTrace() const;
  void addRecentFile(const QString& file);
  void rebuildRecentMenu();
  void showNotes();
  [[nodiscard]] RunResult liveResult() const;

  Document* doc_ = nullptr;
  BackgroundJob* report_job_ = nullptr;
  QProgressDialog* report_progress_ = nullptr;  ///< Shown while reportJob() runs (made once).
  std::unique_ptr<Dialogs> dialogs_;
  QString last_message_;
  QString sim_failure_;
  SliceView* view_ = nullptr;
  QSlider* opacity_ = nullptr;
  double organ_margin_mm_ = kDefaultOrganMarginMm;
  std::map<int, TargetCheck> target_checks_;
  NearOrgans near_;  ///< Of the last frame.
  bool editBackground(const std::optional<BackgroundImage>& background, const QString& what);
  void showImageState();
  std::unique_ptr<RunCharts> charts_;
  TargetsPanel* targets_ = nullptr;
  PhantomEditor* editor_ = nullptr;
  ControllerPanel* controller_ = nullptr;
  StudyPanel* study_ = nullptr;
  RobustnessPanel* robustness_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QString scenario_dir_;  ///< File → Open scenario's folder (scenario_menu.h), from the phantoms opened.
  QLabel* mouse_label_ = nullptr;
  CalibrateDialog* calibrate_dialog_ = nullptr;
  QString last_export_dir_;
  QAction* exaggerate_ = nullptr;
  QMenu* panels_menu_ = nullptr;
  QTextBrowser* notes_ = nullptr;
  QTabWidget* charts_tabs_ = nullptr;
  QString example_title_;
  bool charts_frozen_ = false;  // showing a study row's runs until the next live step

  QThread* sim_thread_ = nullptr;
  SimWorker* worker_ = nullptr;
  SimSnapshot snapshot_;
  int accepted_generation_ = 0;
  ChartRun live_;
  std::size_t live_saved_steps_ = 0;  // steps of the live run when last saved
  bool frame_dirty_ = false;
  QTimer* frame_timer_ = nullptr;
  QTimer* autosave_timer_ = nullptr;
  std::unique_ptr<QLockFile> recovery_lock_;
  QTimer* probe_timer_ = nullptr;
  qint64 last_probe_ms_ = 0;
  double max_stall_ms_ = 0.0;
};

}  // namespace needlelab::ui
