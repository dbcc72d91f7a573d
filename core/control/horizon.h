#pragma once

#include <Eigen/Core>
#include <array>

#include "control/task.h"
#include "sim/needle_model.h"

namespace needlelab {

struct TargetPlan;

/// The longest horizon of the predictive controller, in insertion steps (horizon_mm divided
/// by the insertion step bound, rounded up): the size of its fixed storage.
constexpr int kMaxHorizonSteps = 30;

/// A predicted tip trajectory of at most kMaxHorizonSteps steps, held without heap storage
/// (a step record carries one): tips[k] is the tip after the (k+1)-th planned move.
struct PredictedTips {
  int count = 0;
  std::array<TipState, kMaxHorizonSteps> tips{};

  bool operator==(const PredictedTips& o) const {
    if (count != o.count) return false;
    for (int k = 0; k < count; ++k) {
      if (tips[static_cast<std::size_t>(k)] != o.tips[static_cast<std::size_t>(k)]) return false;
    }
    return true;
  }
};

/// What the predictive controller's model foresees over the horizon from the plant's current
/// configuration (control/estimators/predictive.h), for its law (control/predictive_law.h):
/// the nominal rollout, inputs held but for the insertion, which advances toward the target's
/// depth by at most the insertion step bound per step, with the tissue memory tracked; and
/// its linearisation at every predicted step.
struct HorizonPrediction {
  int steps = 0;  ///< H.
  /// The model's tip at the current configuration (k = 0) and after each nominal step.
  std::array<TipState, kMaxHorizonSteps + 1> tip{};
  /// The nominal insertion move of each step (mm); the lateral inputs are held.
  std::array<double, kMaxHorizonSteps> insertion{};
  /// J_k = ∂y/∂u at predicted step k (0: now), the model's exact linearisation.
  std::array<Eigen::Matrix3d, kMaxHorizonSteps> jacobian{};
  /// The model's minimum stretch and its gradient after each nominal step (index k: after
  /// step k, k = 1..H; filled when the settings ask for the minimum stretch).
  std::array<StretchSensitivity, kMaxHorizonSteps + 1> stretch{};
  /// Where the base stands when the tip is at the target's depth (x_goal − L).
  double goal_base_x_mm = 0.0;
  /// The bend of the model's own straight insertion beyond its tangent over the depth left
  /// after the horizon (point stabilisation's terminal prediction): tip y and slope at the
  /// target's depth minus the straight continuation of the horizon's last tip.
  double tail_bend_mm = 0.0, tail_bend_slope = 0.0;
  /// The depth left between the terminal nominal tip and the target (0 within it).
  double tail_length_mm = 0.0;
  /// The terminal step (1..H): the first whose nominal base is at goal_base_x_mm, else H.
  int terminal = 0;
  const TargetPlan* plan = nullptr;
  Task task = Task::kPathFollowing;
};

}  // namespace needlelab
