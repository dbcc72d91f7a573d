#pragma once

#include <Eigen/Core>

#include "control/settings.h"
#include "sim/needle_model.h"

namespace needlelab {

/// A Jacobian of m outputs × n inputs, m, n ≤ 3, held without heap storage.
using JacobianMxN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
/// A vector of up to 3 entries, held without heap storage.
using VectorUpTo3 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

/// What the law decided for one step.
struct LawStep {
  Eigen::Vector3d dx_raw = Eigen::Vector3d::Zero();      ///< −J⁺·Kp·(y − y_d), all inputs.
  Eigen::Vector3d dx_applied = Eigen::Vector3d::Zero();  ///< After regulation and bounds.
  double condition = 0.0;                                ///< cond₂(J).
  bool damped = false, regulated = false, insertion_clipped = false, lateral_limited = false;
};

/// What a law decides from: the Jacobian, the tip error y − y_d (as the controller sees y),
/// the inputs now, and where the base stands when the tip is at the target's depth.
struct LawInput {
  const Eigen::Matrix3d& jacobian;
  const Eigen::Vector3d& error;
  const Inputs& inputs;
  double goal_base_x_mm;
};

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
};

/// Resolved-rate control (MODEL.md §7) for an m × n Jacobian (outputs × inputs):
///   Δx = −J⁺·Kp·(y − y_d),   J⁺ = V·diag(σ_i / (σ_i² + λ²))·Uᵀ,
/// with λ = σ_max / cond_bound when cond(J) exceeds the bound (damped least squares) and
/// λ = 0 otherwise (the pseudo-inverse; J⁻¹ for a square, regular J). Then, in this order:
/// regulation (both lateral components scaled by one factor so that the larger is at most
/// the bound), the insertion step bound (the x_base component clipped, the lateral ones
/// untouched) and the lateral workspace (each of y_base, y_template clamped). Every one of
/// these is reported in the LawStep.
class ResolvedRateLaw final : public Law {
 public:
  explicit ResolvedRateLaw(const ControllerSettings& s) : s_(s) {}

  [[nodiscard]] LawStep step(const LawInput& in) const override {
    return step(in.jacobian, in.error, in.inputs);
  }
  /// The step from inputs u with Jacobian J (all three outputs and inputs) and tip error
  /// e = y − y_d.
  [[nodiscard]] LawStep step(const Eigen::Matrix3d& j, const Eigen::Vector3d& error,
                             const Inputs& u) const;

  /// Δx = −J⁺·v for an m × n J and weighted error v = Kp·e (m entries); returns n entries
  /// and sets cond(J) and whether it was damped.
  [[nodiscard]] VectorUpTo3 resolve(const JacobianMxN& j, const VectorUpTo3& v, double& condition,
                                    bool& damped) const;

 private:
  ControllerSettings s_;
};

/// No steering (the `none` controller, the open-loop baseline): the planned straight
/// insertion, the base advanced toward the target's depth by at most the insertion step
/// bound, base and template held where they started. Done at the target's depth.
class StraightInsertionLaw final : public Law {
 public:
  explicit StraightInsertionLaw(const ControllerSettings& s) : step_mm_(s.max_insertion_step_mm) {}
  [[nodiscard]] LawStep step(const LawInput& in) const override;
  [[nodiscard]] bool done(const LawInput& in) const override;

 private:
  double step_mm_;
};

}  // namespace needlelab
