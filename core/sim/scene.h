#pragma once

#include <cstddef>

#include "needle/needle_params.h"
#include "tissue/tissue.h"
#include "tissue/tissue_motion.h"

namespace needlelab {

/// The roller template (MODEL.md §3): fixed at x_mm, moves the needle in y, slope free.
struct TemplateParams {
  double x_mm = -22.0;
  bool enabled = true;
  /// The constraint is active only while the template lies on the needle at least this far
  /// from the base clamp (the base hub cannot pass through the template).
  double min_arclength_from_base_mm = 1.0;
  /// The physical template's grid (brachytherapy/biopsy templates: 5 mm): holes at
  /// reference_row_y_mm + k·hole_pitch_mm, row k named by its offset from the reference row.
  double hole_pitch_mm = 5.0;
  double reference_row_y_mm = 0.0;

  bool operator==(const TemplateParams&) const = default;
};

/// The bevel model of offset contact points (MODEL.md §5).
struct BevelParams {
  double offset_mm = -0.3;            ///< b; the sign gives the bevel direction (−y by default).
  double contact_interval_mm = 0.5;   ///< Δc; also the largest tip advance per equilibrium solve.
  double smoothing = 0.2;             ///< w, weight of the tip deflection in a new point.
  /// The cost of one 180° turn of the bevel (issue 28: each twists the tissue), in the unit
  /// of the effort columns (% of the target depth, as P): a run's bevel effort is
  /// flips × flip_cost.
  double flip_cost = 0.1;

  bool operator==(const BevelParams&) const = default;
};

/// Settings of the Newton equilibrium solver (MODEL.md §6).
struct SolverParams {
  double residual_tol = 1e-8;        ///< Converged when ‖R‖∞ (N, N·mm) is at most this.
  double constraint_tol_mm = 1e-9;   ///< ... and the template constraint holds to this.
  /// On fine meshes rounding in K·d (entries up to 24·EI/h³) keeps ‖R‖ above residual_tol;
  /// the tolerance is raised to factor·ε·max|K|·max(1, ‖d‖∞) there...
  double rounding_floor_factor = 16.0;
  /// ... but a residual below that floor counts as converged only where the floor is at most
  /// this fraction of the load (‖K·d‖∞ on the free dofs)...
  double rounding_floor_load_fraction = 1e-3;
  /// ... or once a Newton correction was at most this (‖Δd‖∞, mm) or no longer shrank (rounding
  /// noise): where the floor exceeds the whole load (stiff needles, fine meshes), the start is
  /// not a solution.
  double rounding_step_tol_mm = 1e-6;
  int max_newton_iterations = 25;    ///< Per attempt.
  int max_halvings = 10;             ///< Input-increment halvings before giving up.
  int gauss_points = 3;              ///< Gauss–Legendre points per integration segment (1–5).
  /// Also split integration segments at contact points (kinks of the rest path). MODEL.md §6
  /// splits only at the skin, layer boundaries and x_c,max; splitting here too is ~3× the
  /// work for a tip deflection that differs by about 1e-4 mm (see the mesh test).
  bool split_at_contact_points = false;
  double contact_tolerance_mm = 1e-9;  ///< Slack when comparing x_tip with x_last + Δc.
  /// MODEL.md §5's sub-stepping, solved again after every new contact point. Off: a point
  /// added within a move is taken in by the next sub-step's solve and only the move's end is
  /// solved again (three solves per 1 mm in tissue instead of four): every state a move ends
  /// in is the same equilibrium, with every point, within the solver's tolerance; the Newton
  /// path differs, and with it the answers' last digits (tests/golden/README.md).
  bool solve_each_new_point = false;
  /// Where the mechanics-based controllers' central-difference probes start: from the plant's
  /// state (true: MODEL.md §7 read literally, each probe first moving the needle to the
  /// model's moduli) or, by default, from the model's own equilibrium at the plant's
  /// configuration, solved once per Jacobian. The same equilibria within the tolerance; the
  /// default takes about a third fewer Newton iterations per step.
  bool probes_from_plant_state = false;
  /// Newton's tangent: refreshed at every iteration (true: MODEL.md §6 read literally) or, by
  /// default, modified Newton within a solve: after a step with a fresh tangent that left
  /// ‖R‖∞ at most tangent_reuse_residual_factor × residual_tol, the next step reuses its
  /// factorisation, and so on while each such step shrinks ‖R‖∞ by tangent_reuse_contraction
  /// or more. The same tolerance, so the same equilibria within it; about a quarter fewer
  /// factorisations for as many iterations (BENCHMARKS.md, issue 26).
  bool tangent_every_iteration = false;
  double tangent_reuse_residual_factor = 1000.0;
  double tangent_reuse_contraction = 0.1;
  /// Newton's unknowns: every node's dofs (true: MODEL.md §6 read literally) or, by default,
  /// the bare needle's interior nodes (no tissue, between the base, the template's element
  /// and the first element in tissue) condensed out. Unloaded, the beam between two kept
  /// nodes is one cubic, which the Hermite elements hold exactly: the same discrete system,
  /// solved on about half the unknowns at mid depth; only rounding differs. Not with
  /// supported layers.
  bool every_node_unknown = false;

  bool operator==(const SolverParams&) const = default;
};

/// Everything that defines the mechanics of one scene; immutable during a simulation.
struct Scene {
  NeedleParams needle;
  TemplateParams needle_template;
  BevelParams bevel;
  TissueParams tissue;
  SolverParams solver;
  /// Prescribed tissue motion (tissue/tissue_motion.h); empty: the tissue stays where planned.
  std::vector<LayerMotion> motion;

  bool operator==(const Scene&) const = default;
};

/// A number's accepted range, and why (phantoms/README.md, "Ranges").
struct ScalarRange {
  double min, max;
  const char* unit;
  const char* why = "";
  bool positive = false;  ///< Also > 0 when min is 0.
};

/// The ranges of the scene's numbers: outside them the model computes something that does
/// not describe a needle in tissue. Each is a named, documented choice.
struct SceneRanges {
  ScalarRange needle_length_mm{10.0, 1000.0, " mm", "a free needle length from 1 cm to 1 m"};
  ScalarRange outer_diameter_mm{0.1, 10.0, " mm", "needles from 38 G to 4 mm"};
  ScalarRange youngs_modulus_mpa{100.0, 1.0e6, " MPa", "from polymers to tungsten"};
  ScalarRange element_length_mm{
      0.1, 20.0, " mm",
      "below 0.1 mm the beam's stiffness (1/h³) buries the tissue load under rounding; above "
      "20 mm the bevel's contact points are not resolved"};
  ScalarRange template_x_mm{-500.0, 0.0, " mm", "the template stands before the skin"};
  ScalarRange hole_pitch_mm{1.0, 20.0, " mm", "templates have holes 1 to 20 mm apart (5 mm is usual)"};
  ScalarRange reference_row_y_mm{-100.0, 100.0, " mm", "on the template's face"};
  /// Lateral positions: the entry offset, base and template (the command line, the Python
  /// module, the controller's workspace) and the targets' y.
  ScalarRange lateral_mm{
      -100.0, 100.0, " mm",
      "within 100 mm of the insertion axis: a biopsy template's grid is about 60 mm across; "
      "the small-deflection model adds millimetre deflections to these positions, which far "
      "off the axis rounding swallows"};
  ScalarRange contact_interval_mm{
      0.05, 10.0, " mm",
      "a contact point at least every 0.05 mm: finer spacing only multiplies the work"};
  ScalarRange flip_cost{0.0, 100.0, "", "% of the target depth per flip of the bevel"};
  ScalarRange tissue_depth_mm{0.0, 1000.0, " mm", "layers end within 1 m of the skin"};
  ScalarRange mu_pa{0.0, 1.0e7, " Pa", "soft tissue and gels: 0 to 10 MPa"};
  ScalarRange alpha{-30.0, 30.0, "", "Ogden exponents of soft tissue lie well inside ±30"};
  ScalarRange t_ref_mm{1.0, 1.0e12, " mm",
                       "an undeformed tissue extent of at least 1 mm; very large values make "
                       "the tissue linear (a Winkler foundation)",
                       true};
  ScalarRange residual_tol{1.0e-14, 1.0e-2, " N", ""};
  ScalarRange constraint_tol_mm{1.0e-14, 1.0e-3, " mm", ""};
  ScalarRange rounding_floor_factor{1.0, 1.0e6, "", ""};
  ScalarRange rounding_floor_load_fraction{1.0e-12, 1.0, "", ""};
  ScalarRange rounding_step_tol_mm{1.0e-12, 1.0e-3, " mm", ""};
  ScalarRange contact_tolerance_mm{0.0, 0.01, " mm", ""};
  ScalarRange max_newton_iterations{1.0, 1000.0, "", "bounded work per solve"};
  ScalarRange tangent_reuse_residual_factor{1.0, 1.0e6, "", ""};
  ScalarRange tangent_reuse_contraction{1.0e-6, 0.9, "", "a reused tangent must still shrink the residual"};
  ScalarRange max_halvings{0.0, 60.0, "", "bounded work per solve"};
};
inline constexpr SceneRanges kRanges{};
/// The largest slope |dv/dx| the small-deflection Euler–Bernoulli beam of MODEL.md §2
/// describes. It takes the curvature as v'' (not v''/(1 + v'²)^{3/2}) and arclength as x
/// (x_i = x_base + s_i): at a slope of 0.2 the curvature it neglects is 6 % and the
/// foreshortening √(1 + v'²) − 1 is 2 %, beyond that its answers are no longer the needle's.
/// A result steeper than this is reported (modelValidityWarnings); base and template move
/// at most this × the needle length from the entry offset (the offset spread over the
/// needle is a slope).
inline constexpr double kSmallDeflectionMaxSlope = 0.2;
/// At most this many tissue layers (bounded work per solve).
inline constexpr std::size_t kMaxLayers = 1000;

/// Returns an empty string when the scene is physically valid, otherwise what is wrong,
/// naming the field as the phantom file does (e.g. "layers[2].mu_pa: must be >= 0").
[[nodiscard]] std::string validateScene(const Scene& scene);

/// The scene with every layer's shear modulus multiplied by `scale` (e.g. 1.5 for "+50 %").
[[nodiscard]] Scene withScaledModuli(const Scene& scene, double scale);

/// The scene without its tissue motion (the tissue as planned: what plans are made on).
[[nodiscard]] Scene withoutMotion(const Scene& scene);

/// The scene with the bevel rotated by 180° (the sign of the offset flipped).
[[nodiscard]] Scene withFlippedBevel(const Scene& scene);

}  // namespace needlelab
