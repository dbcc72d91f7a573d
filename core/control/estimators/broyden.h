#pragma once

#include "control/jacobian_estimator.h"
#include "control/settings.h"

namespace needlelab {

/// The exploratory move of the data-driven controllers (issue 27). A move set by the user
/// (probe_step_mm > 0) is kept; 0, the default, follows the sensor's lateral noise σ (mm):
///   probe = clamp(kExploratoryMovePerSigma·σ, kExploratoryMoveMinMm, kExploratoryMoveMaxMm),
/// 0.1 mm with the ideal sensor (the paper's), 2 mm with a 0.5 mm tracker. A column of J⁽⁰⁾
/// is a difference of two measurements over the move, so its error is √2·σ/probe: at 4σ
/// about a third of a unit response, against seven times it with 0.1 mm under a 0.5 mm
/// tracker (the robustness campaigns: 2 mm moves repair the Broyden controllers there). The
/// bound keeps the moves, made in the tissue and undone, where J is still a linearisation.
inline constexpr double kExploratoryMoveMinMm = 0.1;
inline constexpr double kExploratoryMoveMaxMm = 2.0;
inline constexpr double kExploratoryMovePerSigma = 4.0;
[[nodiscard]] inline double exploratoryMoveMm(double setting_mm, double lateral_sigma_mm) {
  if (setting_mm > 0.0) return setting_mm;
  const double follow = kExploratoryMovePerSigma * lateral_sigma_mm;
  return follow < kExploratoryMoveMinMm ? kExploratoryMoveMinMm
                                        : (follow > kExploratoryMoveMaxMm ? kExploratoryMoveMaxMm : follow);
}

/// The data-driven estimate (MODEL.md §7): J⁽⁰⁾ from one exploratory move per chosen input on
/// the plant, then Broyden's rank-one update after every move,
///   J ← J + (Δy − J·Δx)·Δxᵀ / ‖Δx‖²   (skipped when ‖Δx‖ < broyden_min_step_mm).
/// With the bevel input (issue 28) the bevel's column j_F joins J: its start from two
/// exploratory insertions of one step (all new points turned, then none, each undone), and
/// the update runs on [Δx; F] with the residual Δy − J·Δx − j_F·F.
class BroydenEstimator final : public JacobianEstimator {
 public:
  explicit BroydenEstimator(const ControllerSettings& s)
      : probe_mm_(exploratoryMoveMm(s.probe_step_mm, 0.0)), min_step_mm_(s.broyden_min_step_mm) {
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
