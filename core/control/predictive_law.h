#pragma once

#include "control/law.h"
#include "control/small_qp.h"

namespace needlelab {

/// Model predictive control over the horizon of the controller's model (the `mpc` kinds;
/// MODEL.md §7 "Predictive control"). The decision is the sequence of H moves' deviations
/// z_k from the nominal moves of the HorizonPrediction (insertion toward the target's depth,
/// lateral inputs held), for the chosen inputs. The tip after move k is predicted as
///   ŷ_{k+1} = y + (ȳ_{k+1} − ȳ_0) + Σ_{j≤k} J_j·z_j,
/// the measured tip plus the model's predicted change along its nominal rollout (which holds
/// the bevel's drift, its tissue memory tracked) plus the linearised effect of the deviations,
/// each through the Jacobian of the predicted state at which it is made. The cost:
///   path following:      Σ_k ‖W^½(ŷ_k − r_k)‖², r_k = y_d⁽ⁿ⁺ᵏ⁻¹⁾ + (I − Kp)ᵏ(y − y_d⁽ⁿ⁺ᵏ⁻¹⁾)
///                        (the waypoint of each step, approached at the resolved-rate gains);
///   point stabilisation: the x row likewise toward x_goal at every step, and y and slope at
///                        the target's depth only: the terminal tip continued along its
///                        slope over the depth left, plus the bend of the model's straight
///                        insertion over it;
/// plus mpc_move_weight·Σ_k ‖u_k − u⁽⁰⁾‖² on base and template (the effort P) and
/// mpc_rate_weight·Σ_k ‖Δu_k‖² on their moves. Subject to, at every step of the horizon: the
/// insertion step bound, the lateral workspace, the budgets and, with a minimum stretch L,
/// λ̄_k + ∇λ_k·(u_k − ū_k) ≥ min(L, λ̄_k). A DenseQp (small_qp.h) sized once, started from
/// the nominal plan z = 0 (an input outside its workspace or budget brought back to it by the
/// first move), which is feasible: a plan is found whenever the intervals are not empty.
/// Only the first move is applied.
///
/// With the bevel among the inputs (issue 28) each move has one more decision, the fraction
/// F_k ∈ [0, 1] of its new contact points placed turned (the nominal rollout turns none). Its
/// effect is the bevel column b of the step (∂y/∂F at the plant, LawInput::bevel_column) on
/// the tip after that move, and on every later tip the same plus the tip continuing along the
/// slope it changed: Δy_j = b_y + b_k·(x̄_j − x̄_{k+1}), Δk_j = b_k (x̄ the nominal tips'
/// depths). One column for the whole horizon (the bevel's effect per step changes slowly with
/// depth; it is re-linearised every step). F costs nothing but kBevelWeight·F_k², which keeps
/// the QP strictly convex and turns no more than the tip needs; it does not enter the
/// stretch constraint (a turned cut bends the needle, it does not push base or template).
///
/// With H = 1, zero weights on moves and rates and a drift-free prediction it is the
/// resolved-rate step (J·Δx = −Kp·e); with the model's drift it is that step less the drift.
class PredictiveLaw final : public Law {
 public:
  explicit PredictiveLaw(const ControllerSettings& s);
  [[nodiscard]] LawStep step(const LawInput& in) const override;
  /// The last step's plan: the deviations z_k of each move from the nominal one, move by move
  /// ([k·n + c] for the c-th chosen input, n = decisionsPerMove(); the bevel's F last).
  [[nodiscard]] const Eigen::VectorXd& plannedDeviations() const { return qp_.x(); }
  [[nodiscard]] int horizonSteps() const { return steps_; }
  [[nodiscard]] int decisionsPerMove() const { return n_var_; }

 private:
  ControllerSettings s_;
  AxisMask inputs_{true, true, true};
  AxisMask outputs_{true, true, true};
  int steps_ = 1;
  int cols_[3] = {0, 1, 2};
  int n_in_ = 3;  ///< Boundary inputs chosen (insert, base, template).
  bool bevel_ = false;
  int n_var_ = 3;  ///< Decisions per move: n_in_, and the bevel's fraction last.
  /// Scratch of the step, sized once (step() is const for the run, not for its scratch).
  mutable DenseQp qp_;
  mutable Eigen::MatrixXd phi_;  ///< 3 × N: the predicted tip's sensitivity to z.
  mutable Eigen::VectorXd row_, z0_;
};

}  // namespace needlelab
