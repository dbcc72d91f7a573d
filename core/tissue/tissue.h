#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace needlelab {

/// Conversion of shear moduli given in pascal to the core's N/mm² (MODEL.md §1).
inline constexpr double kPascalToNPerMm2 = 1e-6;

/// One tissue layer, an interval [x_start, x_end) along the insertion axis (MODEL.md §4).
struct Layer {
  std::string name;
  double x_start_mm = 0.0;
  double x_end_mm = 0.0;
  double mu_pa = 0.0;      ///< Ogden shear modulus, pascal (as in files and the UI).
  double alpha = 1.0;      ///< Ogden exponent.
  double t_ref_mm = 50.0;  ///< Undeformed extent in the compression direction (not along x).

  bool operator==(const Layer&) const = default;
};

/// The layered tissue and the constants of its force law.
struct TissueParams {
  std::vector<Layer> layers;    ///< Ordered by x, non-overlapping (gaps are air).
  double lambda_min = 0.05;     ///< Lower clamp of the stretch λ.
  double lambda_warn = 0.5;     ///< Stretch below which the shaft is flagged over-compressed.

  /// Index of the layer containing x, or -1 for air.
  [[nodiscard]] int layerAt(double x_mm) const;

  bool operator==(const TissueParams&) const = default;
};

/// Ogden tangent stiffness k(λ) = 2μ(λ^(α−1) + ½·λ^(−α/2−1)), in the unit of `mu`.
/// k(1) = 3μ, the small-strain Young's modulus of an incompressible solid.
[[nodiscard]] double ogdenStiffness(double mu, double alpha, double lambda);

/// Derivative dk/dλ of ogdenStiffness.
[[nodiscard]] double ogdenStiffnessSlope(double mu, double alpha, double lambda);

/// Force law of one layer evaluated at compression c = v − r (mm).
struct TissueResponse {
  double force_n_per_mm = 0.0;  ///< q = −k(λ)·c, force on the needle per unit length.
  double tangent = 0.0;         ///< −dq/dc = k + c·dk/dλ·dλ/dc (N/mm²), Newton's tangent.
  double stretch = 1.0;         ///< λ after the clamp.
};

namespace detail {

/// λ^(α−1) and λ^(−α/2−1), with the exponents of the common α = ±1, 2 done without pow().
struct OgdenPowers {
  double p1;  // λ^(α−1)
  double p2;  // λ^(−α/2−1)
};

inline OgdenPowers ogdenPowers(double alpha, double lambda) {
  if (alpha == 1.0) {
    return {1.0, 1.0 / (lambda * std::sqrt(lambda))};
  }
  if (alpha == -1.0) {
    return {1.0 / (lambda * lambda), 1.0 / std::sqrt(lambda)};
  }
  if (alpha == 2.0) {
    return {lambda, 1.0 / (lambda * lambda)};
  }
  return {std::pow(lambda, alpha - 1.0), std::pow(lambda, -0.5 * alpha - 1.0)};
}

}  // namespace detail

/// Evaluates q(c) and its consistent tangent (MODEL.md §4):
///   λ = max(1 − |c|/t, λ_min),  q = −k(λ)·c,
///   −dq/dc = k + c·k'(λ)·dλ/dc,  dλ/dc = −sign(c)/t  (0 where the clamp is active).
/// `mu_n_per_mm2` is the shear modulus already converted to N/mm². Inline: it runs at every
/// quadrature point of every Newton iteration.
inline TissueResponse tissueResponse(double mu_n_per_mm2, double alpha, double t_ref_mm,
                                     double lambda_min, double c_mm) {
  TissueResponse out;
  const double lambda_raw = 1.0 - std::abs(c_mm) / t_ref_mm;
  const bool clamped = lambda_raw < lambda_min;
  const double lambda = clamped ? lambda_min : lambda_raw;
  const detail::OgdenPowers p = detail::ogdenPowers(alpha, lambda);
  const double k = 2.0 * mu_n_per_mm2 * (p.p1 + 0.5 * p.p2);
  out.stretch = lambda;
  out.force_n_per_mm = -k * c_mm;
  if (clamped) {
    out.tangent = k;
  } else {
    // c·dk/dλ·dλ/dc = −|c|/t·dk/dλ.
    const double dk_dlambda =
        2.0 * mu_n_per_mm2 * ((alpha - 1.0) * p.p1 + 0.5 * (-0.5 * alpha - 1.0) * p.p2) / lambda;
    out.tangent = k - std::abs(c_mm) / t_ref_mm * dk_dlambda;
  }
  return out;
}

}  // namespace needlelab
