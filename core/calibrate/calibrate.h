#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "calibrate/measurements.h"
#include "phantom/phantom.h"

namespace needlelab {

/// A parameter to identify. Moduli are fitted as θ = ln(scale) (positivity); the bevel
/// offset and α directly, within bounds.
struct FitParameter {
  enum class Kind { kBevelOffset, kModulusScale, kLayerModulusScale, kLayerAlpha };
  Kind kind = Kind::kBevelOffset;
  int layer = -1;           ///< For the per-layer kinds.
  std::string name;         ///< As given: "bevel", "mu-scale", "mu:prostate", "alpha:fat".
  double lower = 0.0, upper = 0.0;  ///< Bounds of the internal coordinate θ.
};

/// Parses "bevel,mu-scale,mu:LAYER,alpha:LAYER"; throws std::invalid_argument naming the
/// bad item (unknown kind, unknown layer, duplicate).
[[nodiscard]] std::vector<FitParameter> parseFitList(const std::string& list, const Scene& scene);

/// How residuals count (Ceres' loss functions on each measurement's residuals): squared (plain
/// least squares), Huber (quadratic within S mm, linear beyond) or Cauchy (log beyond S mm),
/// so that a gross outlier in measured data does not pull the fit.
struct CalibrationLoss {
  enum class Kind { kSquared, kHuber, kCauchy };
  Kind kind = Kind::kSquared;
  double scale_mm = 0.0;  ///< S, for Huber and Cauchy.

  bool operator==(const CalibrationLoss&) const = default;
};

/// The range of a robust loss's scale S (mm). Residuals are deflections in mm, measured to
/// about 0.01–0.1 mm and at most tens of mm for a 170 mm needle. Below 1 µm every residual
/// is an "outlier": the loss's gradient falls by S²/r² (1e-12 at S = 1e-6 mm, r = 1 mm)
/// beneath Ceres' gradient tolerance, so the fit stops where it starts. Above 1 m the loss is
/// least squares to 1e-6 for any residual a needle makes (use squared); and from about 1e8 mm
/// Cauchy's log(1 + r²/S²) rounds to 0 in double precision, so the cost vanishes.
inline constexpr double kMinLossScaleMm = 1e-3;
inline constexpr double kMaxLossScaleMm = 1e3;

/// Parses "squared", "huber:S" or "cauchy:S" (S in [kMinLossScaleMm, kMaxLossScaleMm], mm);
/// throws std::invalid_argument.
[[nodiscard]] CalibrationLoss parseCalibrationLoss(const std::string& text);
/// The text parseCalibrationLoss reads ("huber:0.2").
[[nodiscard]] std::string calibrationLossName(const CalibrationLoss& loss);

struct CalibrationOptions {
  int max_iterations = 50;
  CalibrationLoss loss;
  double slope_weight_mm = 10.0;  ///< A slope residual counts as weight × Δslope mm.
  double fd_step = 1e-4;          ///< Finite-difference step in θ (relative to 1 + |θ|).
  double tolerance = 1e-10;       ///< Stop when the cost falls by less than this fraction.
  /// Called after every iteration with (iteration, RMS residual mm); return false to cancel.
  std::function<bool(int, double)> progress;
};

struct ParameterEstimate {
  std::string name;
  std::string unit;          ///< "mm", "× nominal", "1".
  double initial = 0.0;      ///< In natural units (offset mm, scale factor, α).
  double value = 0.0;
  double std_error = 0.0;    ///< Approximate: σ²·(JᵀJ)⁻¹ at the solution (ceres::Covariance).
  bool identifiable = true;
};

/// Per-measurement outcome.
struct ResidualRow {
  int line = 0;
  double depth_mm = 0.0, x_mm = 0.0, measured_mm = 0.0;
  double simulated_before_mm = 0.0, simulated_after_mm = 0.0;
  bool has_slope = false;
  double measured_slope = 0.0, simulated_slope_after = 0.0;
};

struct CalibrationReport {
  bool converged = false;
  bool cancelled = false;
  /// The fit did not work (its cost or gradient was not a finite number, it made no step
  /// from a start that is not a minimum, or the residual after it is not finite): the
  /// parameters are not a fit, and nothing should be written or applied. stop_reason says why.
  bool failed = false;
  std::string stop_reason;
  std::string loss = "squared";   ///< calibrationLossName of the options' loss.
  int iterations = 0;
  int evaluations = 0;            ///< Simulated data sets (each: every insertion once).
  double rms_before_mm = 0.0, max_before_mm = 0.0;
  double rms_after_mm = 0.0, max_after_mm = 0.0;
  std::vector<ParameterEstimate> parameters;
  std::vector<std::string> warnings;
  std::vector<ResidualRow> rows;
  Phantom calibrated;
};

/// Fits the parameters with Ceres Solver (Levenberg–Marquardt, bounds, the loss of the options)
/// on residuals of whole simulated straight insertions, the Jacobian by forward differences
/// (stepping inward at a bound); standard errors from ceres::Covariance. The phantom's other
/// parameters stay as they are. Throws std::runtime_error if the initial simulation fails.
[[nodiscard]] CalibrationReport calibrate(const Phantom& phantom, const MeasurementSet& data,
                                          const std::vector<FitParameter>& fit,
                                          const CalibrationOptions& options = {});

/// Deflection residuals (simulated − measured, mm; slope rows weighted) of a phantom
/// against the data. Throws std::runtime_error if a simulation fails.
[[nodiscard]] Eigen::VectorXd calibrationResiduals(const Phantom& phantom, const MeasurementSet& data,
                                                   double slope_weight_mm);


}  // namespace needlelab
