#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "control/horizon.h"
#include "control/task.h"
#include "sim/needle_model.h"

namespace needlelab {

/// Everything one control step did, for display, the run's files and the session.
struct StepRecord {
  int step = 0;                        ///< 0-based index n of the step.
  TipState y = TipState::Zero();       ///< y⁽ⁿ⁾ as the controller saw it before the move.
  TipState y_true = TipState::Zero();  ///< The plant's true tip before the move.
  TipState y_desired = TipState::Zero();
  Eigen::Vector3d error = Eigen::Vector3d::Zero();     ///< y − y_d.
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();  ///< The J used for this step.
  double condition = 0.0;                              ///< cond₂(J).
  Eigen::Vector3d dx_raw = Eigen::Vector3d::Zero();     ///< −J⁺Kp(y − y_d).
  Eigen::Vector3d dx_applied = Eigen::Vector3d::Zero(); ///< After regulation and bounds.
  bool damped = false, regulated = false, insertion_clipped = false, lateral_limited = false;
  double ls_residual = 0.0;        ///< Least squares' residual (fewer inputs than outputs).
  double predicted_stretch = 0.0;  ///< The model's λ_min predicted after the move (0: none).
  bool base_budget_active = false, template_budget_active = false, stretch_active = false;
  Inputs inputs = Inputs::Zero();      ///< After the move.
  TipState y_after = TipState::Zero(); ///< The plant's true tip after the move.
  bool measured = false;               ///< The sensor saw the tip after the move.
  TipState y_meas = TipState::Zero();  ///< What it measured (when measured).
  TipState y_est = TipState::Zero();   ///< The controller's estimate after the move.
  Eigen::Matrix3d filter_gain = Eigen::Matrix3d::Zero();        ///< Kalman gain of the update.
  Eigen::Matrix3d filter_covariance = Eigen::Matrix3d::Zero();  ///< Covariance of y_est.
  /// The Kalman filter's normalised innovation squared νᵀS⁻¹ν of the update (0: none; mean 3
  /// when the filter is consistent).
  double filter_nis = 0.0;
  double err_mm = 0.0;                 ///< ‖(x, y) − goal‖ of the true tip after the move.
  /// The target the step aimed at, as the controller estimated it through its target sensor
  /// (zero with the ideal target sensor, which aims at the target where it is).
  Eigen::Vector3d target_est = Eigen::Vector3d::Zero();
  double min_stretch = 1.0;            ///< Smallest tissue stretch λ after the move.
  int newton_iterations = 0;
  // The bevel input (issue 28); defaults when the controller does not turn the bevel.
  double bevel_fraction = 0.0;  ///< F: share of this step's new contact points placed turned.
  Eigen::Vector3d bevel_column = Eigen::Vector3d::Zero();  ///< ∂y/∂F used for this step.
  int bevel_orientation = 1;    ///< The bevel after the move (+1 as the phantom, −1 turned).
  int bevel_flips = 0;          ///< Flips of the bevel so far, after the move.
  StopReason stop = StopReason::kRunning;
  std::string message;                 ///< Why it stopped, for failures.
  /// Each moving layer's displacement after the move (the scene's motion entries, in order;
  /// empty without motion).
  std::vector<LayerShift> motion;
  /// Predictive controllers: the tip trajectory planned over the horizon at this step
  /// (tips[k] after the (k+1)-th planned move; count 0 for the others). Not written to files.
  PredictedTips predicted;

  bool operator==(const StepRecord&) const = default;
};

/// Effort metric of MODEL.md §8: P = max_n |y⁽ⁿ⁾ − y⁽⁰⁾| / x_goal × 100, in %.
struct Effort {
  double p_base = 0.0;
  double p_template = 0.0;
  /// The template held the needle at some step. An input that does nothing has no effort:
  /// where it did not (disabled, or off the needle), p_template is 0 and tables say "n/a".
  bool template_held = true;
  int flips = 0;         ///< 180° turns of the bevel (issue 28).
  double p_bevel = 0.0;  ///< flips × bevel.flip_cost of the plant's scene, in % like P.
};
/// The effort of a history. With the plant's model, the template's excursion counts only at
/// the steps where it held the needle (NeedleModel::templateActive): moving a template that
/// is off the needle changes nothing.
[[nodiscard]] Effort effort(const Inputs& initial, const std::vector<StepRecord>& history,
                            double x_goal_mm, const NeedleModel* plant = nullptr);

}  // namespace needlelab
