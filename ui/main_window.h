#pragma once

#include <QMainWindow>
#include <functional>
#include <memory>

class QAction;
class QComboBox;
class QMenu;
class QPushButton;
class QTableWidget;
class QTabWidget;
class QTextBrowser;
class QTimer;
class QUndoStack;

namespace needlelab {
struct Phantom;
}

namespace needlelab::ui {

class CalibrateDialog;
class IgtlServerDialog;
class ControllerPanel;
class Dialogs;
class Document;
class ExportService;
class PhantomEditor;
class RobustnessPanel;
class RunCharts;
class SessionController;
class SimulationPresenter;
class SliceImageEditor;
class SliceView;
class StudyPanel;
class TargetsPanel;

/// The NeedleLab window: it wires, others work. Around one Document it makes a dock of each
/// registered panel (panels/panel_factories.h), the menus and the status bar, and connects
/// them to the parts that do the work: the session controller (files, autosave, recovery),
/// the simulation presenter (the worker thread, its snapshots, the frames), the export
/// service and the slice image editor.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Replaces the dialogs (tests answer them).
  void setDialogs(std::unique_ptr<Dialogs> dialogs);

  // The parts that do the work.
  [[nodiscard]] Document& document() const { return *doc_; }
  [[nodiscard]] SessionController& sessions() const { return *sessions_; }
  [[nodiscard]] SimulationPresenter& simulation() const { return *sim_; }
  [[nodiscard]] ExportService& exports() const { return *exports_; }
  [[nodiscard]] SliceImageEditor& sliceImage() const { return *image_; }
  /// The Calibrate dialog (created on first use), set to the current phantom.
  CalibrateDialog* calibrateDialog();
  /// Tools → OpenIGTLink server (created on first use).
  IgtlServerDialog* igtlServerDialog();

  // The widgets, for tests and the screenshot command.
  [[nodiscard]] const Phantom& phantom() const;
  [[nodiscard]] int selectedTarget() const;
  [[nodiscard]] QUndoStack* undoStack() const;
  [[nodiscard]] SliceView* sliceView() const { return view_; }
  [[nodiscard]] RunCharts& charts() const;
  [[nodiscard]] QTabWidget* chartTabs() const;
  [[nodiscard]] QTextBrowser* notesView() const { return notes_; }
  [[nodiscard]] TargetsPanel* targetsPanel() const { return targets_; }
  [[nodiscard]] PhantomEditor* phantomEditor() const { return editor_; }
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
  [[nodiscard]] QString lastMessage() const { return last_message_; }
  /// Keeps the window on its screen (a restored geometry from a larger screen).
  void clampToScreen();

  /// Event-loop responsiveness: between start and stop, the longest gap between the ticks
  /// of a 5 ms timer (ms), i.e. the longest time the window could not react.
  void startLatencyProbe();
  void stopLatencyProbe();
  [[nodiscard]] double maxStallMs() const { return max_stall_ms_; }

 protected:
  void closeEvent(QCloseEvent* e) override;

 private slots:
  void setMessage(const QString& m);

 private:
  void buildDocks();
  void buildMenus();
  void buildStatusBar();
  QAction* addAction(QMenu* menu, const QString& name, const QString& text,
                     const std::function<void()>& handler);
  void updateTitle();
  /// Shows the session's notes in their dock (hidden when there are none).
  void showNotes();

  Document* doc_ = nullptr;
  std::unique_ptr<Dialogs> dialogs_;
  QString last_message_;
  SliceView* view_ = nullptr;
  TargetsPanel* targets_ = nullptr;
  PhantomEditor* editor_ = nullptr;
  ControllerPanel* controller_ = nullptr;
  StudyPanel* study_ = nullptr;
  RobustnessPanel* robustness_ = nullptr;
  QString scenario_dir_;  ///< File → Open scenario's folder (scenario_menu.h), from the phantoms opened.
  QTextBrowser* notes_ = nullptr;
  QAction* exaggerate_ = nullptr;
  CalibrateDialog* calibrate_dialog_ = nullptr;
  IgtlServerDialog* igtl_dialog_ = nullptr;
  // The parts that do the work (destroyed before the docks they render into).
  std::unique_ptr<SimulationPresenter> sim_;
  std::unique_ptr<SessionController> sessions_;
  std::unique_ptr<ExportService> exports_;
  std::unique_ptr<SliceImageEditor> image_;

  QTimer* probe_timer_ = nullptr;
  qint64 last_probe_ms_ = 0;
  double max_stall_ms_ = 0.0;
};

}  // namespace needlelab::ui
