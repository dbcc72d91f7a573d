#pragma once

#include "needle/needle_params.h"
#include "tissue/tissue.h"

namespace needlelab {

/// The roller template (MODEL.md §3): fixed at x_mm, moves the needle in y, slope free.
struct TemplateParams {
  double x_mm = -22.0;
  bool enabled = true;
  /// The constraint is active only while the template lies on the needle at least this far
  /// from the base clamp (the base hub cannot pass through the template).
  double min_arclength_from_base_mm = 1.0;

  bool operator==(const TemplateParams&) const = default;
};

/// The bevel model of offset contact points (MODEL.md §5).
struct BevelParams {
  double offset_mm = -0.3;            ///< b; the sign gives the bevel direction (−y by default).
  double contact_interval_mm = 0.5;   ///< Δc; also the largest tip advance per equilibrium solve.
  double smoothing = 0.2;             ///< w, weight of the tip deflection in a new point.

  bool operator==(const BevelParams&) const = default;
};

/// Settings of the Newton equilibrium solver (MODEL.md §6).
struct SolverParams {
  double residual_tol = 1e-8;        ///< Converged when ‖R‖∞ (N, N·mm) is at most this.
  double constraint_tol_mm = 1e-9;   ///< ... and the template constraint holds to this.
  /// On fine meshes rounding in K·d (entries up to 24·EI/h³) keeps ‖R‖ above residual_tol;
  /// the tolerance is raised to factor·ε·max|K|·max(1, ‖d‖∞) there.
  double rounding_floor_factor = 16.0;
  int max_newton_iterations = 25;    ///< Per attempt.
  int max_halvings = 10;             ///< Input-increment halvings before giving up.
  int gauss_points = 3;              ///< Gauss–Legendre points per integration segment (1–5).
  /// Also split integration segments at contact points (kinks of the rest path). MODEL.md §6
  /// splits only at the skin, layer boundaries and x_c,max; splitting here too is ~3× the
  /// work for a tip deflection that differs by about 1e-4 mm (see the mesh test).
  bool split_at_contact_points = false;
  double contact_tolerance_mm = 1e-9;  ///< Slack when comparing x_tip with x_last + Δc.

  bool operator==(const SolverParams&) const = default;
};

/// Everything that defines the mechanics of one scene; immutable during a simulation.
struct Scene {
  NeedleParams needle;
  TemplateParams needle_template;
  BevelParams bevel;
  TissueParams tissue;
  SolverParams solver;

  bool operator==(const Scene&) const = default;
};

/// Returns an empty string when the scene is physically valid, otherwise what is wrong,
/// naming the field as the phantom file does (e.g. "layers[2].mu_pa: must be >= 0").
[[nodiscard]] std::string validateScene(const Scene& scene);

/// The scene with every layer's shear modulus multiplied by `scale` (e.g. 1.5 for "+50 %").
[[nodiscard]] Scene withScaledModuli(const Scene& scene, double scale);

/// The scene with the bevel rotated by 180° (the sign of the offset flipped).
[[nodiscard]] Scene withFlippedBevel(const Scene& scene);

}  // namespace needlelab
