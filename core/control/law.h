#pragma once

#include <Eigen/Core>
#include <string>

#include "control/horizon.h"
#include "control/settings.h"
#include "sim/needle_model.h"

namespace needlelab {

/// A Jacobian of m ≤ 3 outputs × n ≤ 4 inputs (the bevel a fourth), held without heap storage.
using JacobianMxN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 4>;
/// A vector of up to 3 entries (outputs), held without heap storage.
using VectorUpTo3 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
/// A vector of up to 4 entries (inputs), held without heap storage.
using VectorUpTo4 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

/// What the law decided for one step.
struct LawStep {
  Eigen::Vector3d dx_raw = Eigen::Vector3d::Zero();      ///< −J⁺·Kp·(y − y_d), all inputs.
  Eigen::Vector3d dx_applied = Eigen::Vector3d::Zero();  ///< After regulation and bounds.
  double condition = 0.0;                                ///< cond₂(J).
  /// `regulated` also when the stretch trust region bounded a lateral input.
  bool damped = false, regulated = false, insertion_clipped = false, lateral_limited = false;
  /// Fewer inputs than outputs: ‖W^½·(J·Δx_raw + Kp·e)‖, what least squares leaves undone.
  double ls_residual = 0.0;
  /// The model's λ_min predicted after the step (0 when not predicted).
  double predicted_stretch = 0.0;
  bool base_budget_active = false, template_budget_active = false, stretch_active = false;
  /// No step meets the constraints; `infeasible_reason` says which (a static string).
  bool infeasible = false;
  const char* infeasible_reason = "";
  /// The bevel input (issue 28): the fraction F of the next step's contact points placed
  /// turned, as resolved (`bevel_raw`) and within [0, 1] (`bevel`, clamped: `bevel_limited`).
  double bevel_raw = 0.0, bevel = 0.0;
  bool bevel_limited = false;
  /// The predictive law's planned tip trajectory over its horizon (count 0 for the others).
  PredictedTips predicted;
  /// A law decided outside NeedleLab could not decide (ExternalLaw): why; the run stops
  /// with StopReason::kControllerError. Empty otherwise.
  std::string failure;
};

/// What a law decides from: the Jacobian, the tip error y − y_d (as the controller sees y),
/// the inputs now and at the start, where the base stands when the tip is at the target's
/// depth, and the controller model's stretch linearisation (nullptr without a model).
struct LawInput {
  const Eigen::Matrix3d& jacobian;
  const Eigen::Vector3d& error;
  const Inputs& inputs;
  double goal_base_x_mm;
  const Inputs& start_inputs;
  const StretchSensitivity* stretch = nullptr;
  // For the predictive law: the step index n, the tip y as the controller sees it, and its
  // model's horizon (control/horizon.h); the resolved-rate laws ignore them.
  int step = 0;
  const TipState* tip = nullptr;
  const HorizonPrediction* horizon = nullptr;
  /// With the bevel input: ∂y/∂F, the tip's change over the next step with all its new
  /// contact points placed turned rather than none (nullptr without it).
  const Eigen::Vector3d* bevel_column = nullptr;
};

/// The inputs and the outputs a law steers (the settings' selections); throw
/// std::invalid_argument naming the setting if it does not parse.
[[nodiscard]] AxisMask lawInputs(const ControllerSettings& s);
[[nodiscard]] AxisMask lawOutputs(const ControllerSettings& s);

/// How a controller turns its Jacobian and the tip error into a move of the inputs.
class Law {
 public:
  virtual ~Law() = default;
  [[nodiscard]] virtual LawStep step(const LawInput& in) const = 0;
  /// The run ends after this step whatever the tip error (an open-loop insertion that has
  /// reached the target's depth); false for laws that steer to the goal.
  [[nodiscard]] virtual bool done(const LawInput& in) const {
    (void)in;
    return false;
  }
  /// An open-loop law follows the plan and does not see the tissue move: it is given the
  /// planned target's depth, the other laws the moved target's (tissue/tissue_motion.h).
  [[nodiscard]] virtual bool followsPlan() const { return false; }
};

/// Resolved-rate control (MODEL.md §7) for an m × n Jacobian (outputs × inputs):
///   Δx = −J⁺·Kp·(y − y_d),   J⁺ = V·diag(σ_i / (σ_i² + λ²))·Uᵀ,
/// with λ = σ_max / cond_bound when cond(J) exceeds the bound (damped least squares) and
/// λ = 0 otherwise (the pseudo-inverse; J⁻¹ for a square, regular J). Then, in this order:
/// regulation (both lateral components scaled by one factor so that the larger is at most
/// the bound), the insertion step bound (the x_base component clipped, the lateral ones
/// untouched) and the lateral workspace (each of y_base, y_template clamped). Every one of
/// these is reported in the LawStep.
///
/// With the settings' inputs and outputs, J is the m × n block of the chosen rows and
/// columns; the inputs left out never move. The bevel input (issue 28) adds the column
/// ∂y/∂F; its entry of the step is not an increment but the fraction F ∈ [0, 1] of the next
/// step's contact points placed turned (clamped into [0, 1]; 0 is the phantom's bevel). Fewer inputs than outputs (n < m): weighted
/// least squares, Δx = −(W^½J)⁺·W^½·Kp·e with W = diag(output_weights) (the gains when
/// zero). More (n > m): the minimum-norm step plus, by `redundancy`, a null-space step
/// (I − J⁺J)·z that leaves the outputs unchanged to first order:
///   min-effort:  z = −nullspace_gain·(u − u⁽⁰⁾) on base and template (P falls);
///   max-stretch: z = stretch_ascent_mm·∇λ/‖∇λ‖ (the model's minimum stretch rises).
/// With budgets or a minimum stretch the bounds become constraints of a QP (small_qp.h):
///   min ‖W^½·J·(Δx − Δx_r)‖² + ρ‖Δx − Δx_r‖²   (Δx_r the regulated resolved-rate step
///                                              with its insertion clipped, as unconstrained)
///   s.t. |Δx_base| ≤ insertion bound, |u_a + Δx_a| ≤ workspace, |u_a + Δx_a − u_a⁽⁰⁾| ≤ budget_a,
///        and with a minimum stretch L: λ_min + ∇λ·Δx ≥ min(L, λ_min) and |Δx_a| ≤ the
///        stretch trust region (a = base, template),
/// so that where a constraint binds the other inputs take over what they can of the tracking.
/// Where the tissue is already past L (model error; or the first step into tissue, whose
/// gradient is 0 before any tissue is loaded) the step may not compress it further. When a
/// budget or the stretch limit binds and the step achieves less than 1 % of the
/// resolved-rate step's output change, the step is infeasible: the constraints hold the tip
/// away from the target.
class ResolvedRateLaw final : public Law {
 public:
  explicit ResolvedRateLaw(const ControllerSettings& s);

  [[nodiscard]] LawStep step(const LawInput& in) const override;
  /// The paper's square step from inputs u with Jacobian J (all three outputs and inputs)
  /// and tip error e = y − y_d (no subsets, no constraints).
  [[nodiscard]] LawStep step(const Eigen::Matrix3d& j, const Eigen::Vector3d& error,
                             const Inputs& u) const;

  /// Δx = −J⁺·v for an m × n J and weighted error v = Kp·e (m entries); returns n entries
  /// and sets cond(J) and whether it was damped.
  [[nodiscard]] VectorUpTo4 resolve(const JacobianMxN& j, const VectorUpTo3& v, double& condition,
                                    bool& damped) const;

  /// The weight of ‖Δx − Δx_r‖² in the QP's objective, against ‖W^½·J·(Δx − Δx_r)‖²: small,
  /// so that tracking dominates, and positive, so that the problem is strictly convex when J
  /// has a null space (then it keeps Δx_r's null-space part).
  static constexpr double kQpInputWeight = 1e-4;

 private:
  [[nodiscard]] LawStep generalStep(const LawInput& in) const;

  ControllerSettings s_;
  bool general_ = false;
  bool bevel_ = false;  ///< The bevel is an input (issue 28).
  AxisMask inputs_{true, true, true};
  AxisMask outputs_{true, true, true};
};

/// No steering (the `none` controller, the open-loop baseline): the planned straight
/// insertion, the base advanced toward the target's depth by at most the insertion step
/// bound, base and template held where they started. Done at the target's depth.
class StraightInsertionLaw final : public Law {
 public:
  explicit StraightInsertionLaw(const ControllerSettings& s) : step_mm_(s.max_insertion_step_mm) {}
  [[nodiscard]] LawStep step(const LawInput& in) const override;
  [[nodiscard]] bool done(const LawInput& in) const override;
  [[nodiscard]] bool followsPlan() const override { return true; }

 private:
  double step_mm_;
};

/// A law whose moves are decided outside NeedleLab (a controller written in Python,
/// app/python): propose() returns the move of the inputs it wants. The run treats that move
/// as it treats the resolved-rate law's Δx_raw, so that the same safety limits hold: the
/// inputs the settings leave out do not move; the lateral step is regulated when the
/// settings regulate; the insertion step is clipped to its bound; base and template stay
/// within their budgets (a box: |u_a + Δx_a − u_a⁽⁰⁾| ≤ budget_a) and the lateral
/// workspace. Each is reported in the LawStep as for the built-in laws. The settings'
/// minimum stretch (the built-in QP's constraint) is refused: an external law sees the
/// stretch and the run's safety stop (safety_min_stretch) instead.
class ExternalLaw : public Law {
 public:
  /// Throws std::invalid_argument for a minimum stretch or a bad input selection.
  explicit ExternalLaw(const ControllerSettings& s);

  [[nodiscard]] LawStep step(const LawInput& in) const final;

 protected:
  /// The move of [x_base, y_base, y_template] wanted from `in`, in mm; false with `why` if
  /// the law cannot decide (the run then stops with `why`).
  virtual bool propose(const LawInput& in, Eigen::Vector3d& dx, std::string& why) const = 0;

 private:
  ControllerSettings s_;
  AxisMask inputs_{true, true, true};
};

}  // namespace needlelab
