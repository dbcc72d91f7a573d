#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/horizon.h"
#include "control/jacobian_estimator.h"
#include "control/law.h"
#include "control/plan.h"
#include "control/plant.h"
#include "control/sensor.h"
#include "control/settings.h"
#include "control/step_record.h"
#include "control/target_sensor.h"
#include "control/tip_filter.h"

namespace needlelab {

/// One controlled insertion toward one target, in the spirit of Drake's System/Context: the
/// parts are the plant (the simulated needle), the sensor, the Jacobian estimator and the
/// resolved-rate law; the run's state is the plant's state, the estimator's memory, the
/// random generator and the history. A run is a sequence of step() calls and can be
/// stopped, inspected and reset between any two; a GUI pauses it simply by not calling
/// step(). After the first step, steps do not allocate (tested).
///
/// One step (MODEL.md §7): take the tip as the controller estimates it; stop if it is at the
/// goal; get J from the estimator; compute, regulate and bound Δx with the law; move the
/// plant; predict the tip (the insertion kinematics and J's lateral effect, bounded:
/// TipFilter) and correct it with the measurement; let the estimator learn from (Δx, Δŷ)
/// when there was a measurement; observe the target (a target sensor); stop at the goal (as
/// the controller sees tip and target), on a safety limit, at the step limit or when an
/// open-loop law is done.
class ControlRun {
 public:
  /// `plant_model` (the needle and tissue the run steers) must outlive the run. Mechanics-
  /// based controllers model `nominal` (default: the plant's scene) scaled by their setting.
  /// `law` replaces the settings' kind's law (an ExternalLaw: a controller written in
  /// Python); the kind still gives the Jacobian source, and the settings the sensor, filter,
  /// limits and stop tests. Throws std::invalid_argument if the settings are not valid.
  ControlRun(const NeedleModel& plant_model, TargetPlan plan, Task task,
             ControllerSettings settings, const Scene* nominal = nullptr,
             std::unique_ptr<Law> law = nullptr);
  ~ControlRun();
  ControlRun(const ControlRun&) = delete;
  ControlRun& operator=(const ControlRun&) = delete;

  /// Back to the start configuration: plant, estimator (exploratory moves again), random
  /// generator (reseeded) and history.
  void reset();
  /// Performs one control step and returns its record; once finished, returns the last
  /// record without moving.
  const StepRecord& step();
  /// Steps until finished; returns the stop reason.
  StopReason runToEnd();

  // Hardware in the loop: the needle is outside and the measurement comes from it. step() is
  // command() and then observe() of the run's sensor; the run's own plant is the
  // controller's model of the needle, moved to every command.
  /// The first half of a step: decides the inputs and moves the run's plant to them; the
  /// record's inputs are the command. If the step finishes the run (at the goal, a failure)
  /// no measurement is awaited. While one is awaited, returns the same record.
  const StepRecord& command();
  /// True between a command() and its observe().
  [[nodiscard]] bool awaitingMeasurement() const { return awaiting_; }
  /// The second half: the tip measured after the commanded move (nullptr: not seen).
  const StepRecord& observe(const TipMeasurement* m);
  /// The start's measurement from outside, before the first step (replaces the sensor's).
  void observeStart(const TipMeasurement& m);
  /// Stops the run from outside (a lost link, a bad measurement): a step awaiting its
  /// measurement ends without one; the last record (or the idle one) carries `why`.
  void stopExternally(StopReason why, std::string message);

  [[nodiscard]] bool finished() const { return stop_ != StopReason::kRunning; }
  [[nodiscard]] StopReason stopReason() const { return stop_; }
  /// Why the run could not start or stopped (empty while running or on success).
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] const std::vector<StepRecord>& history() const { return history_; }
  [[nodiscard]] const Plant& plant() const { return plant_; }
  [[nodiscard]] const SimState& plantState() const { return plant_.state(); }
  [[nodiscard]] const TargetPlan& plan() const { return plan_; }
  [[nodiscard]] Task task() const { return task_; }
  [[nodiscard]] const ControllerSettings& settings() const { return settings_; }
  [[nodiscard]] const Inputs& initialInputs() const { return initial_inputs_; }
  /// The start as a record (step() returns it when the run could not start): the start
  /// inputs and tip, and the first measurement (measured, y_meas) and estimate (y_est).
  [[nodiscard]] const StepRecord& startRecord() const { return idle_; }
  /// The tip as the controller estimates it now.
  [[nodiscard]] const TipState& estimatedTip() const { return filter_.estimate(); }
  /// The data-driven estimate, or nullptr for model-based controllers.
  [[nodiscard]] const Eigen::Matrix3d* estimatedJacobian() const { return estimator_->estimate(); }
  /// The Jacobian the controller would use at the plant's current configuration (no side
  /// effects on the run); false with `why` if its model fails there.
  bool currentJacobian(Eigen::Matrix3d& j, std::string* why = nullptr);
  /// The desired output of step n, carried by the tissue it lies in (moved with its layer).
  [[nodiscard]] TipState desired(int n) const;
  /// The target where it is now: the plan's goal moved with its layer's tissue (the plan's
  /// goal without motion). Its slope is the plan's.
  [[nodiscard]] TipState goal() const;
  /// The target as the controller sees it and aims at: goal() with the ideal target sensor,
  /// otherwise the running estimate from its noisy observations (TargetEstimate), with the
  /// plan's slope.
  [[nodiscard]] TipState aimedGoal() const;
  /// The exploratory move of a data-driven controller: the setting, or with 0 the one its
  /// sensor's noise gives (exploratoryMoveMm).
  [[nodiscard]] double exploratoryMove() const { return exploratory_move_mm_; }
  [[nodiscard]] Effort effort() const;

 private:
  /// The goal distance ‖(x, y) − (x_goal, y_goal)‖ to the true target (the metric).
  [[nodiscard]] double goalError(const TipState& y) const;
  /// The same to the target the controller aims at (its stop test).
  [[nodiscard]] double aimedGoalError(const TipState& y) const;
  /// The target sensor's observation of the target where it is now, into its estimate.
  void observeTarget(bool first);
  const StepRecord& finish(StepRecord& r, StopReason why, std::string message = {});
  /// Stops a step before its move: the tip stays where it is (as the controller saw it).
  const StepRecord& stopUnmoved(StepRecord& r, StopReason why, std::string message);

  TargetPlan plan_;
  Task task_;
  ControllerSettings settings_;
  bool bevel_input_ = false;  ///< The bevel is an input (selectsBevel).
  Plant plant_;
  std::unique_ptr<Sensor> sensor_;
  double exploratory_move_mm_ = 0.0;
  std::unique_ptr<JacobianEstimator> estimator_;
  std::unique_ptr<Law> law_;
  MeasureTip measure_;
  // The run's state besides the plant's and the estimator's.
  Rng rng_;
  TipFilter filter_;
  // The target sensor (issue 27): its noise (0: ideal), its own random stream (so that the tip
  // sensor's draws do not depend on it) and the controller's estimate of the target.
  double target_noise_mm_ = 0.0;
  Rng target_rng_;
  TargetEstimate target_{0.0};
  Inputs initial_inputs_ = Inputs::Zero();
  std::vector<StepRecord> history_;
  StepRecord idle_;
  StopReason stop_ = StopReason::kRunning;
  std::string message_;
  // In a moving tissue, the predictive law's horizon aims at the plan carried by the tissue:
  // a copy of the estimator's prediction whose plan is moved_plan_ (goal and waypoints where
  // the tissue has them now). Sized at reset, updated in place each step.
  TargetPlan moved_plan_;
  HorizonPrediction moved_horizon_;
  // Between command() and observe(): the inputs before the move and the law's base goal.
  bool awaiting_ = false;
  Inputs pending_before_ = Inputs::Zero();
  double pending_goal_base_x_ = 0.0;
};

}  // namespace needlelab
