#pragma once

#include <QLineF>
#include <QObject>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "run_charts.h"
#include "session/session.h"
#include "sim_worker.h"
#include "study/study.h"

class QThread;
class QTimer;

namespace needlelab::ui {

class ControllerPanel;
class Document;
class SliceView;
class TargetsPanel;

/// The simulation beside the window: owns the worker (SimWorker, on its own thread), the
/// snapshots it sends and the live run they make, and renders them once a frame: the slice
/// overlay, the charts (the target's kept runs and the live one), the controller dock's live
/// values, Jacobians and run state, and the targets' checks. The document's plan drives it:
/// a changed phantom, selection or controller keeps the live run and starts a new one.
class SimulationPresenter : public QObject {
  Q_OBJECT

 public:
  /// Where it renders (owned by the window).
  struct Views {
    SliceView* slice = nullptr;
    RunCharts* charts = nullptr;
    ControllerPanel* controller = nullptr;
    TargetsPanel* targets = nullptr;
  };
  SimulationPresenter(Document& doc, Views views, QObject* parent = nullptr);
  /// Stops the simulation thread.
  ~SimulationPresenter() override;

  // Requests to the worker (queued; applied between steps).
  void step();
  void run(int interval_ms);
  void pause();
  void reset();

  /// Forgets the live run (a new document replaces the old one: the run belongs to the old).
  void discardLiveRun();
  /// The live run, as a session keeps it (none before its first step).
  [[nodiscard]] std::optional<RunTrace> liveTrace() const;
  /// The live run as the exports write it.
  [[nodiscard]] RunResult liveResult() const;
  /// Steps of the live run since the last save.
  [[nodiscard]] bool hasUnsavedSteps() const { return live_.steps.size() != live_saved_steps_; }
  /// The session was saved with the live run as it is now.
  void markSaved() { live_saved_steps_ = live_.steps.size(); }
  /// Shows a study row's runs on the charts until the next live step.
  void showStudyRuns(const std::vector<RunResult>& runs);

  /// Renders pending snapshots now (the frame timer does it every 30 ms).
  void renderFrame();
  [[nodiscard]] const SimSnapshot& lastSnapshot() const { return snapshot_; }
  [[nodiscard]] const ChartRun& liveRun() const { return live_; }
  [[nodiscard]] const std::vector<StepRecord>& liveSteps() const { return live_.steps; }
  [[nodiscard]] QString liveValuesText() const;
  [[nodiscard]] QString jacobiansText() const;
  /// Why the simulation could not plan or step the current scene ("" when it could).
  [[nodiscard]] QString simulationFailure() const { return failure_; }
  /// Every target's entry, template hole and warnings, as the simulation last sent them.
  [[nodiscard]] const std::map<int, TargetCheck>& targetChecks() const { return target_checks_; }
  /// What the worker has built and planned so far (for tests: an edit redoes only what it changed).
  [[nodiscard]] SimWorker::Work workDone() const { return worker_->workDone(); }

  /// Stretches of the planned path and of the live needle within the organ margin of an
  /// organ at risk: the proximity and the segment (mm), in path order.
  struct NearOrgans {
    std::vector<std::pair<OrganProximity, QLineF>> planned, needle;
  };
  [[nodiscard]] NearOrgans nearOrgans() const;
  /// The margin around organs at risk (setting plan/organ_margin_mm, default 2 mm).
  [[nodiscard]] double organMarginMm() const { return organ_margin_mm_; }
  void setOrganMarginMm(double margin_mm);

  /// "target 9 · point · mechanics −50 %": how legends and kept runs name a run.
  [[nodiscard]] static QString runLabel(int target_id, Task task, const ControllerSettings& settings);

 signals:
  void message(const QString& text);
  /// Which overlaid kept runs were made with another phantom (`text`, short) and how it
  /// differed (`details`, a line per run and difference); both empty when none was.
  void keptRunsNote(const QString& text, const QString& details);
  /// The live run changed (its unsaved steps, for the window's title).
  void liveRunChanged();
  // To the worker.
  void configureRequested(const needlelab::Phantom& phantom, int target_id, needlelab::Task task,
                          const needlelab::ControllerSettings& settings);
  void stepRequested();
  void runRequested(int interval_ms);
  void pauseRequested();
  void resetRequested();

 private:
  /// The document's plan changed: the live run is kept and a new one configured.
  void reconfigure();
  void onSnapshot(const SimSnapshot& s);
  void keepLiveRun();

  Document& doc_;
  Views views_;
  QThread* thread_ = nullptr;
  SimWorker* worker_ = nullptr;
  SimSnapshot snapshot_;
  int accepted_generation_ = 0;
  ChartRun live_;
  std::size_t live_saved_steps_ = 0;  ///< Steps of the live run when last saved.
  bool frame_dirty_ = false;
  bool charts_frozen_ = false;  ///< Showing a study row's runs until the next live step.
  QTimer* frame_timer_ = nullptr;
  QString failure_;
  double organ_margin_mm_ = kDefaultOrganMarginMm;
  std::map<int, TargetCheck> target_checks_;
  NearOrgans near_;  ///< Of the last frame.
  QString kept_note_, kept_details_;  ///< The last keptRunsNote.
};

}  // namespace needlelab::ui
