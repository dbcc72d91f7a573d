#pragma once

#include <Eigen/Core>
#include <string>

#include "control/settings.h"

namespace needlelab {

// How the controller sees the target (issue 27, setting `target_sensor`): `ideal`, where it
// is (moved with its tissue, ControlRun::goal()), or `ultrasound:S`, each step a noisy
// observation of the target's current (x, y), independent normal errors of S mm, from which
// the controller keeps a running estimate and aims at it (TargetEstimate).

/// "ideal, ultrasound:S" for messages.
[[nodiscard]] std::string targetSensorSyntaxList();
/// An empty string if `spec` is "ideal" or "ultrasound:S" with a finite S > 0 mm; otherwise
/// why not, naming the spec.
[[nodiscard]] std::string validateTargetSensorSpec(const std::string& spec);
/// S of a valid spec (0 for ideal); throws std::invalid_argument with the message otherwise.
[[nodiscard]] double targetSensorNoiseMm(const std::string& spec);
/// The values the window offers (open: other S can be typed).
[[nodiscard]] SettingChoices targetSensorChoices();

/// The controller's estimate of the target's (x, y) from noisy observations: per axis a
/// Kalman filter of a random walk,
///   prior  P⁻ = P + q²,  q = kDriftMmPerStep (the target may move with its tissue),
///   update K = P⁻ / (P⁻ + S²),  t̂ = t̂ + K(z − t̂),  P = (1 − K)P⁻,
/// started from the first observation (P = S²). The filter's own σ settles near √(qS)
/// (0.31 mm for S = 1 mm); on a still target the estimate's actual error is smaller,
/// √(K/(2 − K))·S with the steady gain K ≈ q/S (≈ 0.22 mm for S = 1 mm, against S for one
/// observation); a target drifting v mm per step is followed with a lag of about v/K.
class TargetEstimate {
 public:
  /// The random walk's standard deviation per step, mm.
  static constexpr double kDriftMmPerStep = 0.1;

  explicit TargetEstimate(double noise_mm) : r_(noise_mm * noise_mm) {}
  void reset(const Eigen::Vector2d& first) {
    t_ = first;
    p_ = r_;
  }
  void observe(const Eigen::Vector2d& z) {
    const double prior = p_ + kDriftMmPerStep * kDriftMmPerStep;
    const double k = prior / (prior + r_);
    t_ += k * (z - t_);
    p_ = (1.0 - k) * prior;
  }
  [[nodiscard]] const Eigen::Vector2d& estimate() const { return t_; }
  /// The estimate's standard deviation per axis, mm.
  [[nodiscard]] double stdMm() const;

 private:
  double r_;
  Eigen::Vector2d t_ = Eigen::Vector2d::Zero();
  double p_ = 0.0;
};

}  // namespace needlelab
