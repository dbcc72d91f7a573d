#pragma once

#include "control/jacobian_estimator.h"
#include "control/settings.h"

namespace needlelab {

/// The data-driven estimate (MODEL.md §7): J⁽⁰⁾ from one exploratory move per chosen input on
/// the plant, then Broyden's rank-one update after every move,
///   J ← J + (Δy − J·Δx)·Δxᵀ / ‖Δx‖²   (skipped when ‖Δx‖ < broyden_min_step_mm).
/// With the bevel input (issue 28) the bevel's column j_F joins J: its start from two
/// exploratory insertions of one step (all new points turned, then none, each undone), and
/// the update runs on [Δx; F] with the residual Δy − J·Δx − j_F·F.
class BroydenEstimator final : public JacobianEstimator {
 public:
  explicit BroydenEstimator(const ControllerSettings& s)
      : probe_mm_(s.probe_step_mm), min_step_mm_(s.broyden_min_step_mm) {
    std::string why;
    inputs_ = parseInputSelection(s.inputs, why).value_or(AxisMask{true, true, true});
    bevel_ = selectsBevel(s.inputs);
    bevel_probe_mm_ = s.max_insertion_step_mm;
  }

  bool reset(Plant& plant, const MeasureTip& measure, bool& moved, std::string& why) override;
  bool jacobian(const Plant&, Eigen::Matrix3d& j, std::string&) override {
    j = j_;
    return true;
  }
  void update(const Eigen::Vector3d& dx, const Eigen::Vector3d& dy) override;
  bool bevelColumn(const Plant&, double, Eigen::Vector3d& column, std::string&) override {
    column = j_bevel_;
    return true;
  }
  void updateWithBevel(const Eigen::Vector3d& dx, double fraction, const Eigen::Vector3d& dy) override;
  [[nodiscard]] const Eigen::Matrix3d* estimate() const override { return &j_; }

 private:
  /// The bevel column's exploratory moves (reset() with the bevel input).
  bool probeBevel(Plant& plant, const MeasureTip& measure, std::string& why);

  double probe_mm_;
  double min_step_mm_;
  AxisMask inputs_{true, true, true};  ///< Only these are probed; the other columns stay 0.
  Eigen::Matrix3d j_ = Eigen::Matrix3d::Zero();
  bool bevel_ = false;                                  ///< The bevel is an input.
  double bevel_probe_mm_ = 1.0;                         ///< Insertion of its exploratory moves.
  Eigen::Vector3d j_bevel_ = Eigen::Vector3d::Zero();  ///< ∂y/∂F.
};

}  // namespace needlelab
