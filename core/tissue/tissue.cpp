#include "tissue/tissue.h"

#include <cmath>

namespace needlelab {

namespace {

/// λ^(α−1) and λ^(−α/2−1), with the exponents of the common α = ±1, 2 done without pow().
struct OgdenPowers {
  double p1;  // λ^(α−1)
  double p2;  // λ^(−α/2−1)
};

OgdenPowers ogdenPowers(double alpha, double lambda) {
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

}  // namespace

int TissueParams::layerAt(double x_mm) const {
  for (int i = 0; i < static_cast<int>(layers.size()); ++i) {
    if (x_mm >= layers[i].x_start_mm && x_mm < layers[i].x_end_mm) return i;
  }
  return -1;
}

double ogdenStiffness(double mu, double alpha, double lambda) {
  const OgdenPowers p = ogdenPowers(alpha, lambda);
  return 2.0 * mu * (p.p1 + 0.5 * p.p2);
}

double ogdenStiffnessSlope(double mu, double alpha, double lambda) {
  const OgdenPowers p = ogdenPowers(alpha, lambda);
  return 2.0 * mu * ((alpha - 1.0) * p.p1 / lambda + 0.5 * (-0.5 * alpha - 1.0) * p.p2 / lambda);
}

TissueResponse tissueResponse(double mu_n_per_mm2, double alpha, double t_ref_mm,
                              double lambda_min, double c_mm) {
  TissueResponse out;
  const double lambda_raw = 1.0 - std::abs(c_mm) / t_ref_mm;
  const bool clamped = lambda_raw < lambda_min;
  const double lambda = clamped ? lambda_min : lambda_raw;
  const OgdenPowers p = ogdenPowers(alpha, lambda);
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
