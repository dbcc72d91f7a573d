#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>

#include "control/sensor.h"

namespace needlelab {

/// The controller's estimate ŷ of the tip y = [x_tip, y_tip, k_tip] from the measurements.
///
/// The motion model does not depend on the controller's Jacobian being right (issue 27:
/// predicting with J·Δx made a Broyden controller's estimate worse than its measurements).
/// With the move Δx = [Δx_base, Δy_base, Δy_template] and e the controller's predicted effect
/// of its lateral inputs (J's base and template columns times their moves, plus the bevel's
/// column times its fraction),
///   x⁻ = x + Δx_base                 the insertion kinematics: the needle is inextensible,
///   y⁻ = y + k·Δx_base + e_y         the tip advances along its own heading,
///   k⁻ = k + e_k,
/// that is ŷ⁻ = Fŷ + e with F = I + Δx_base·E₁₂, and
///   P⁻ = Λ^½ (F P Fᵀ + Q₀ + Q_u) Λ^½,
///   Q₀ = diag(q_x², q_y², q_k²)       the process noise per step (the settings),
///   Q_u = diag(0, σ_y², σ_k²),  σ_i = ½|e_i| + β_i‖(Δy_base, Δy_template)‖
/// with β_y = kLateralEffectMmPerMm, β_k = kLateralEffectSlopePerMm: the lateral inputs'
/// effect is a bounded term (|e_y| ≤ kMaxLateralGain·‖Δu‖, |e_k| ≤ kMaxSlopeGainPerMm·‖Δu‖,
/// ‖Δu‖ = ‖(Δy_base, Δy_template)‖: the needle's lever beyond the template amplifies a move
/// at most about twice on these geometries) whose uncertainty grows with the move (half the predicted effect
/// plus a part of the move itself, so that a Jacobian that is wrong, or learnt from noise,
/// only widens the prediction). Λ = diag(λ_x, λ_y, λ_k) is the innovation-adaptive part: per
/// axis a fading mean V_i ← ρV_i + (1 − ρ)ν_i² of the squared innovations (memory ≈ 10
/// updates); when it exceeds what the filter expects, S_ii = P⁻_ii + R_ii, beyond chance
/// (V_i > kAdaptThreshold·S_ii), the prior is widened to explain it, λ_i = (V_i − R_ii)/P⁻_ii,
/// so a prediction that keeps missing hands the estimate to the measurements.
///
/// A step without a measurement keeps the prediction. With a measurement z of error
/// covariance R, `none` takes ŷ = z; `kalman` takes
///   S = P⁻ + R,  K = P⁻S⁻¹,  ŷ = ŷ⁻ + K(z − ŷ⁻),  P = (I − K)P⁻,
/// and records the normalised innovation squared NIS = νᵀS⁻¹ν (ν = z − ŷ⁻), whose mean is
/// the measurement's dimension, 3, when the filter is consistent (a χ²₃ variable).
class TipFilter {
 public:
  enum class Kind { kNone, kKalman };
  /// Tip lateral movement allowed per mm of base and template move beyond the predicted effect.
  static constexpr double kLateralEffectMmPerMm = 0.25;
  /// The same for the tip slope, per mm of move.
  static constexpr double kLateralEffectSlopePerMm = 0.005;
  /// The bound of the predicted effect on y per mm of lateral move.
  static constexpr double kMaxLateralGain = 2.0;
  /// ... and on the slope.
  static constexpr double kMaxSlopeGainPerMm = 0.05;
  /// The fading memory ρ of the innovation test (≈ 1/(1 − ρ) = 10 updates).
  static constexpr double kAdaptMemory = 0.9;
  /// V_i / S_ii beyond this widens the prior: about two standard deviations of the fading
  /// mean of a consistent filter's ν²/S (χ²₁ averaged over (1 + ρ)/(1 − ρ) = 19 updates).
  static constexpr double kAdaptThreshold = 1.65;

  TipFilter(Kind kind, const Eigen::Vector3d& process_noise_std)
      : kind_(kind), q_(process_noise_std.cwiseAbs2().asDiagonal()) {}

  /// Starts from a first estimate with its covariance.
  void reset(const TipState& y0, const Eigen::Matrix3d& p0);
  /// The prediction over a move dx with the controller's predicted effect of its lateral
  /// inputs, `effect` (its x component is not used: x follows the insertion), bounded by the
  /// lateral move; and the bevel's predicted turn (issue 28: column × fraction), `turn`,
  /// which needs no lateral move: added unbounded, with an uncertainty of half its size.
  void predict(const Eigen::Vector3d& dx, const Eigen::Vector3d& effect,
               const Eigen::Vector3d& turn = Eigen::Vector3d::Zero());
  /// Corrects the prediction with a measurement.
  void update(const TipMeasurement& z);

  [[nodiscard]] const TipState& estimate() const { return y_; }
  [[nodiscard]] const Eigen::Matrix3d& covariance() const { return p_; }
  /// The gain of the last update (zero for `none` and before any update).
  [[nodiscard]] const Eigen::Matrix3d& gain() const { return k_; }
  /// NIS of the last update (`kalman`; 0 for `none`, before any update, or when S is
  /// singular: an ideal sensor with a prior of no uncertainty).
  [[nodiscard]] double nis() const { return nis_; }
  /// The prior's widening λ of the last update, per axis (1: none).
  [[nodiscard]] const Eigen::Vector3d& widening() const { return lambda_; }

 private:
  Kind kind_;
  Eigen::Matrix3d q_;
  TipState y_ = TipState::Zero();
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d k_ = Eigen::Matrix3d::Zero();
  double nis_ = 0.0;
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();  ///< Fading mean of ν_i² (0: no update yet).
  Eigen::Vector3d lambda_ = Eigen::Vector3d::Ones();
  bool adapt_started_ = false;
};

/// A kind of tip filter: its name and what it does. The table (control/tip_filter.cpp) is
/// the one list the command line, the window, sessions and the docs read.
struct TipFilterKindInfo {
  TipFilter::Kind kind;
  const char* id;       ///< "none", "kalman"
  const char* summary;  ///< One line for --help, tooltips and docs.
};
/// Every kind, "none" first.
[[nodiscard]] std::span<const TipFilterKindInfo> tipFilterKinds();
/// The kind named `name` ("none", "kalman"); nullopt otherwise.
[[nodiscard]] std::optional<TipFilter::Kind> tipFilterKind(const std::string& name);
/// Every kind with its summary, for the window's lists.
[[nodiscard]] SettingChoices tipFilterChoices();

}  // namespace needlelab
