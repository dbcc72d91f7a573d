#pragma once

#include <numbers>

namespace needlelab {

/// Geometry and material of the needle (MODEL.md §2). Units: mm and MPa (N/mm²).
struct NeedleParams {
  double length_mm = 170.0;           ///< Free length from the base clamp to the tip.
  double outer_diameter_mm = 1.27;    ///< 18 G.
  double inner_diameter_mm = 0.0;     ///< 0 for a solid needle.
  double youngs_modulus_mpa = 200e3;  ///< Steel, 200 GPa.
  double element_length_mm = 1.0;     ///< Target length of one Hermite beam element.

  /// Second moment of area of the annular cross-section, I = π(OD⁴ − ID⁴)/64, in mm⁴.
  [[nodiscard]] double secondMomentMm4() const {
    const double od2 = outer_diameter_mm * outer_diameter_mm;
    const double id2 = inner_diameter_mm * inner_diameter_mm;
    return std::numbers::pi * (od2 * od2 - id2 * id2) / 64.0;
  }

  /// Bending stiffness EI in N·mm².
  [[nodiscard]] double bendingStiffnessNmm2() const {
    return youngs_modulus_mpa * secondMomentMm4();
  }

  bool operator==(const NeedleParams&) const = default;
};

}  // namespace needlelab
