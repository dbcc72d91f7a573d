#pragma once

#include <QObject>
#include <QString>
#include <atomic>
#include <map>
#include <memory>
#include <optional>

#include "control/control_run.h"
#include "metatypes.h"
#include "phantom/phantom.h"

class QTimer;

namespace needlelab::ui {

/// What the simulation thread hands the window after each change: a copy, so that the
/// window renders without holding any lock.
struct SimSnapshot {
  int generation = 0;                 ///< Bumped on every new scene or reset.
  bool has_plan = false;
  Task task = Task::kPointStabilization;  ///< The run's own task and controller (a kept run
  ControllerSettings settings;            ///< is saved under these, whatever the panel says now).
  TargetPlan plan;
  NeedleShape needle;
  std::vector<ContactPoint> rest_path;
  TissueMotionState motion;  ///< Where moving tissue is now (inactive without motion).
  TipState start = TipState::Zero();
  Inputs initial_inputs = Inputs::Zero();
  std::vector<StepRecord> new_steps;  ///< Steps since the previous snapshot.
  int total_steps = 0;
  StopReason stop = StopReason::kRunning;
  QString message;                    ///< Stop reason or error, human-readable.
  Eigen::Matrix3d broyden = Eigen::Matrix3d::Zero();  ///< Data-driven estimate (if any).
  Eigen::Matrix3d model_j = Eigen::Matrix3d::Zero();  ///< The nominal model's J here.
  bool running = false;
  /// Entry, template hole and warnings per target: sent when they change (a new phantom or
  /// margin), not with every step.
  bool has_target_checks = false;
  std::map<int, TargetCheck> target_checks;
};

/// Owns the plant and the controller of the current plan and advances them on its own
/// thread. Requests arrive as queued slot calls and are applied between steps. A new
/// configuration redoes only what it changes: the model when the scene changed, the targets'
/// checks when the phantom did, the plan when the phantom or the target did; a controller or
/// task alone only starts a new run on the plan it has.
class SimWorker : public QObject {
  Q_OBJECT

 public:
  SimWorker();
  ~SimWorker() override;

  /// What the worker has built since it was made (readable from any thread).
  struct Work {
    int model_builds = 0;   ///< NeedleModels made (one per new scene).
    int target_checks = 0;  ///< checkTargets of every target (one per new phantom or margin).
    int plans = 0;          ///< planTarget of the selected target.
  };
  [[nodiscard]] Work workDone() const {
    return {model_builds_.load(), target_checks_made_.load(), plans_made_.load()};
  }

 public slots:
  /// New phantom, target, task or controller: plans the target and resets the run.
  void configure(const needlelab::Phantom& phantom, int target_id, needlelab::Task task,
                 const needlelab::ControllerSettings& settings);
  /// The margin around organs at risk for the targets' warnings: checks them again (the run
  /// goes on) and sends them.
  void setOrganMargin(double margin_mm);
  void step();
  void run(int interval_ms);
  void pause();
  void reset();

 signals:
  void snapshot(const needlelab::ui::SimSnapshot& s);
  void failed(const QString& message);

 private:
  void tick();
  void publish(std::vector<StepRecord> new_steps);

  std::unique_ptr<NeedleModel> plant_;  ///< Of phantom_.scene.
  std::optional<TargetPlan> plan_;      ///< Of planned_target_ in phantom_.
  int planned_target_ = -1;
  std::unique_ptr<ControlRun> run_;
  std::map<int, TargetCheck> target_checks_;
  bool checks_pending_ = false;  ///< Send target_checks_ with the next snapshot.
  Phantom phantom_;
  double organ_margin_mm_ = kDefaultOrganMarginMm;
  QTimer* timer_ = nullptr;
  int generation_ = 0;
  bool running_ = false;
  std::atomic<int> model_builds_{0}, target_checks_made_{0}, plans_made_{0};
};

}  // namespace needlelab::ui

Q_DECLARE_METATYPE(needlelab::ui::SimSnapshot)
