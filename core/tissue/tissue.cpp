#include "tissue/tissue.h"

#include <cmath>

namespace needlelab {

int TissueParams::layerAt(double x_mm) const {
  for (int i = 0; i < static_cast<int>(layers.size()); ++i) {
    if (x_mm >= layers[i].x_start_mm && x_mm < layers[i].x_end_mm) return i;
  }
  return -1;
}

double ogdenStiffness(double mu, double alpha, double lambda) {
  const detail::OgdenPowers p = detail::ogdenPowers(alpha, lambda);
  return 2.0 * mu * (p.p1 + 0.5 * p.p2);
}

double ogdenStiffnessSlope(double mu, double alpha, double lambda) {
  const detail::OgdenPowers p = detail::ogdenPowers(alpha, lambda);
  return 2.0 * mu * ((alpha - 1.0) * p.p1 / lambda + 0.5 * (-0.5 * alpha - 1.0) * p.p2 / lambda);
}

}  // namespace needlelab
