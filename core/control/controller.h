#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "control/plan.h"
#include "sim/needle_model.h"

namespace needlelab {

/// What the controller is asked to do (MODEL.md §8).
enum class Task { kPathFollowing, kPointStabilization };

/// Where the controller's Jacobian comes from (MODEL.md §7).
enum class JacobianSource {
  kBroyden,                 ///< Data-driven: exploratory moves, then Broyden updates.
  kModelCentralDifference,  ///< Mechanics-based: central differences of its own model.
  kModelExact,              ///< Mechanics-based: linearised equilibrium of its own model.
};

/// Why a run stopped.
enum class StopReason { kRunning, kGoalReached, kStepLimit, kSolverFailure, kSafetyAbort };

[[nodiscard]] const char* taskName(Task t);             ///< "path" or "point"
[[nodiscard]] const char* stopReasonName(StopReason r);  ///< "goal", "step-limit", ...

/// Settings of one resolved-rate controller; defaults are MODEL.md §7–8's.
struct ControllerSettings {
  std::string name = "data";
  JacobianSource jacobian = JacobianSource::kBroyden;
  Eigen::Vector3d kp = Eigen::Vector3d(0.5, 1.0, 0.1);  ///< Gains on [x_tip, y_tip, k_tip].

  // Data-driven.
  bool regulate = true;               ///< Scale lateral steps down to regulation_bound_mm.
  double regulation_bound_mm = 0.5;   ///< Per-step bound of max(|Δy_base|, |Δy_template|).
  double probe_step_mm = 0.1;         ///< Exploratory move per input for J⁽⁰⁾.
  double broyden_min_step_mm = 1e-9;  ///< No update when ‖Δx‖ is below this.

  // Mechanics-based.
  double model_modulus_scale = 1.0;  ///< The model's moduli = plant's × this (1.5: "+50 %").
  double fd_epsilon_mm = 1e-3;       ///< Central-difference step.

  // Limits, reported when they act.
  double max_insertion_step_mm = 1.0;  ///< |Δx_base| per step.
  double lateral_limit_mm = 40.0;      ///< Workspace |y_base|, |y_template|.
  double condition_bound = 1e6;        ///< Damped least squares past this cond(J).

  // Stopping.
  double goal_tolerance_mm = 0.25;
  int max_steps = 400;
  double safety_min_stretch = 0.1;   ///< Abort when the tissue is compressed beyond this λ.
  double max_overshoot_mm = 10.0;    ///< Abort when the tip passes the goal depth by this.
};

/// Settings for the study's controller names: "data" (regulated Broyden), "data-raw"
/// (unregulated), "mech+50", "mech-50", "mech" and "mech*S" (any scale S), each
/// mechanics-based one with an "-exact" suffix for the linearised Jacobian ("mech+50-exact").
/// Throws std::invalid_argument naming the bad name and the accepted ones.
[[nodiscard]] ControllerSettings controllerByName(const std::string& name);

/// Everything one control step did, for display and for the run's CSV.
struct StepRecord {
  int step = 0;                        ///< 0-based index n of the step.
  TipState y = TipState::Zero();       ///< y⁽ⁿ⁾ measured before the move.
  TipState y_desired = TipState::Zero();
  Eigen::Vector3d error = Eigen::Vector3d::Zero();  ///< y − y_d.
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();  ///< The J used for this step.
  double condition = 0.0;              ///< cond₂(J).
  Eigen::Vector3d dx_raw = Eigen::Vector3d::Zero();     ///< −J⁻¹Kp(y − y_d).
  Eigen::Vector3d dx_applied = Eigen::Vector3d::Zero(); ///< After regulation and bounds.
  bool damped = false, regulated = false, insertion_clipped = false, lateral_limited = false;
  Inputs inputs = Inputs::Zero();      ///< After the move.
  TipState y_after = TipState::Zero();
  double err_mm = 0.0;                 ///< ‖(x, y) − goal‖ after the move.
  double min_stretch = 1.0;
  int newton_iterations = 0;
  StopReason stop = StopReason::kRunning;
  std::string message;                 ///< Why it stopped, for failures.
};

/// Effort metric of MODEL.md §8: P = max_n |y⁽ⁿ⁾ − y⁽⁰⁾| / x_goal × 100.
struct Effort {
  double p_base = 0.0;
  double p_template = 0.0;
};
[[nodiscard]] Effort effort(const Inputs& initial, const std::vector<StepRecord>& history,
                            double x_goal_mm);

/// One controlled insertion toward one target: plant (nominal phantom) and controller
/// memory. A run is a sequence of step() calls and can be stopped, inspected and reset
/// between any two; a GUI pauses it simply by not calling step().
class ControlRun {
 public:
  /// `plant` must outlive the run.
  ControlRun(const NeedleModel& plant, TargetPlan plan, Task task, ControllerSettings settings);

  /// Back to the start configuration; re-does the data-driven exploratory moves.
  void reset();
  /// Performs one control step (MODEL.md §7) and returns its record; once finished,
  /// returns the last record without moving.
  const StepRecord& step();
  /// Steps until finished; returns the stop reason.
  StopReason runToEnd();

  [[nodiscard]] bool finished() const { return stop_ != StopReason::kRunning; }
  [[nodiscard]] StopReason stopReason() const { return stop_; }
  [[nodiscard]] const std::vector<StepRecord>& history() const { return history_; }
  [[nodiscard]] const SimState& plantState() const { return plant_state_; }
  [[nodiscard]] const NeedleModel& plant() const { return plant_; }
  [[nodiscard]] const TargetPlan& plan() const { return plan_; }
  [[nodiscard]] Task task() const { return task_; }
  [[nodiscard]] const ControllerSettings& settings() const { return settings_; }
  [[nodiscard]] const Inputs& initialInputs() const { return initial_inputs_; }
  /// The data-driven estimate (zero for mechanics-based controllers).
  [[nodiscard]] const Eigen::Matrix3d& broydenJacobian() const { return broyden_; }
  /// The desired output of step n.
  [[nodiscard]] TipState desired(int n) const;
  [[nodiscard]] Effort effort() const;
  /// The model Jacobian at the plant's current state (mechanics-based controllers; for a
  /// data-driven one, of a nominal model), for side-by-side display.
  [[nodiscard]] bool modelJacobian(Eigen::Matrix3d& j) const;

 private:
  bool computeModelJacobian(Eigen::Matrix3d& j, std::string& why) const;
  void finish(StepRecord& r, StopReason why, std::string message = {});

  const NeedleModel& plant_;
  std::shared_ptr<const NeedleModel> model_;  // controller's own model (mechanics-based)
  TargetPlan plan_;
  Task task_;
  ControllerSettings settings_;
  SimState plant_state_;
  mutable Workspace plant_ws_, model_ws_;
  Inputs initial_inputs_ = Inputs::Zero();
  Eigen::Matrix3d broyden_ = Eigen::Matrix3d::Zero();
  std::vector<StepRecord> history_;
  StepRecord idle_;
  StopReason stop_ = StopReason::kRunning;
};

}  // namespace needlelab
