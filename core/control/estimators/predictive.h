#pragma once

#include <vector>

#include "control/estimators/model_based.h"
#include "control/horizon.h"

namespace needlelab {

/// The predictive controller's model (MODEL.md §7, "predictive"): the mechanics-based
/// controller's model (the nominal scene with its moduli scaled), run forward over the
/// horizon from the plant's configuration. Each jacobian() call:
///   1. solves the model's equilibrium at the plant's inputs, needle shape and rest path and
///      linearises it there (J_0, NeedleModel::tipJacobian, as ExactJacobianEstimator);
///   2. rolls the model forward H insertion steps with the lateral inputs held and the base
///      advanced toward the target's depth by at most the insertion step bound, with the
///      tissue memory tracked (contact points cut as the plant would: the bevel's drift; with
///      the bevel among the inputs, every new point on the phantom's side, F = 0);
///   3. linearises the model's equilibrium at every predicted step (J_k, and the stretch's
///      sensitivity when the minimum stretch is asked for), rest path frozen.
/// The exact linearisation rather than central differences: one factorisation for all three
/// columns at each of the H states, which is what makes the horizon affordable per step.
/// J_0 is the step's Jacobian (the record's and the tip filter's).
class PredictiveEstimator final : public ModelBasedEstimator {
 public:
  PredictiveEstimator(const ControllerSettings& s, const Scene& nominal);

  void setPlan(const TargetPlan& plan, Task task) override;
  bool jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) override;
  [[nodiscard]] const HorizonPrediction* horizon() const override { return &h_; }

  /// H: the horizon in insertion steps, ⌈horizon_mm / max_insertion_step_mm⌉ (1 at least).
  [[nodiscard]] static int horizonSteps(const ControllerSettings& s);

 private:
  /// The model's straight insertion at `depth_mm` (y, slope), interpolated in its profile.
  [[nodiscard]] Eigen::Vector2d straightAt(double depth_mm) const;

  int steps_;
  double step_mm_;
  /// The bevel is an input (issue 28): the nominal rollout places its new points unturned
  /// (F = 0), the law adds each move's fraction times the bevel's column.
  bool bevel_input_ = false;
  HorizonPrediction h_;
  Eigen::Matrix3d probe_jacobian_ = Eigen::Matrix3d::Zero();  ///< J past the last step (unused).
  /// The model's own straight insertion from y = 0, every kProfileSpacingMm of depth from
  /// the skin: (y, slope).
  std::vector<Eigen::Vector2d> profile_;
  static constexpr double kProfileSpacingMm = 0.5;
};

}  // namespace needlelab
