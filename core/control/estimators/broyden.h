#pragma once

#include "control/jacobian_estimator.h"
#include "control/settings.h"

namespace needlelab {

/// The data-driven estimate (MODEL.md §7): J⁽⁰⁾ from one exploratory move per chosen input on
/// the plant, then Broyden's rank-one update after every move,
///   J ← J + (Δy − J·Δx)·Δxᵀ / ‖Δx‖²   (skipped when ‖Δx‖ < broyden_min_step_mm).
class BroydenEstimator final : public JacobianEstimator {
 public:
  explicit BroydenEstimator(const ControllerSettings& s)
      : probe_mm_(s.probe_step_mm), min_step_mm_(s.broyden_min_step_mm) {
    std::string why;
    inputs_ = parseInputSelection(s.inputs, why).value_or(AxisMask{true, true, true});
  }

  bool reset(Plant& plant, const MeasureTip& measure, bool& moved, std::string& why) override;
  bool jacobian(const Plant&, Eigen::Matrix3d& j, std::string&) override {
    j = j_;
    return true;
  }
  void update(const Eigen::Vector3d& dx, const Eigen::Vector3d& dy) override;
  [[nodiscard]] const Eigen::Matrix3d* estimate() const override { return &j_; }

 private:
  double probe_mm_;
  double min_step_mm_;
  AxisMask inputs_{true, true, true};  ///< Only these are probed; the other columns stay 0.
  Eigen::Matrix3d j_ = Eigen::Matrix3d::Zero();
};

}  // namespace needlelab
