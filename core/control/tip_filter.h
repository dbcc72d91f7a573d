#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>

#include "control/sensor.h"

namespace needlelab {

/// The controller's estimate ŷ of the tip y = [x_tip, y_tip, k_tip] from the measurements.
///
/// Both filters predict with the controller's own Jacobian as the motion model,
///   ŷ⁻ = ŷ + J·Δx,   P⁻ = P + Q,   Q = diag(q_x², q_y², q_k²) (process noise per step),
/// and a step without a measurement keeps the prediction. With a measurement z of error
/// covariance R, `none` takes ŷ = z; `kalman` takes
///   K = P⁻(P⁻ + R)⁻¹,   ŷ = ŷ⁻ + K(z − ŷ⁻),   P = (I − K)P⁻.
class TipFilter {
 public:
  enum class Kind { kNone, kKalman };
  TipFilter(Kind kind, const Eigen::Vector3d& process_noise_std)
      : kind_(kind), q_(process_noise_std.cwiseAbs2().asDiagonal()) {}

  /// Starts from a first estimate with its covariance.
  void reset(const TipState& y0, const Eigen::Matrix3d& p0);
  /// ŷ⁻ = ŷ + J·Δx, P⁻ = P + Q.
  void predict(const Eigen::Matrix3d& j, const Eigen::Vector3d& dx);
  /// ŷ⁻ = ŷ + Δy, P⁻ = P + Q, for a predicted change that is not J·Δx alone (the bevel's
  /// column times its fraction added, issue 28).
  void predictChange(const Eigen::Vector3d& dy) {
    y_ += dy;
    p_ += q_;
  }
  /// Corrects the prediction with a measurement.
  void update(const TipMeasurement& z);

  [[nodiscard]] const TipState& estimate() const { return y_; }
  [[nodiscard]] const Eigen::Matrix3d& covariance() const { return p_; }
  /// The gain of the last update (zero for `none` and before any update).
  [[nodiscard]] const Eigen::Matrix3d& gain() const { return k_; }

 private:
  Kind kind_;
  Eigen::Matrix3d q_;
  TipState y_ = TipState::Zero();
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d k_ = Eigen::Matrix3d::Zero();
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
