#include "sim/scene_fields.h"

namespace needlelab {

namespace {

using F = InFile;

// The tables. A row's range is the one validateScene checks; nullptr: checked there against
// other fields (the inner diameter below the outer, the bevel offset within the diameter,
// ...). Keys are the phantom file's (phantoms/README.md lists them).

using L = Layer;
const RecordField<L> kLayer[] = {
    {"name", "name", "", "The layer's label", &L::name, F::kOptional, nullptr},
    {"x_start_mm", "start", "mm", "Layer begins at this depth from the skin", &L::x_start_mm,
     F::kRequired, nullptr},
    {"x_end_mm", "end", "mm", "Layer ends at this depth", &L::x_end_mm, F::kRequired,
     &kRanges.tissue_depth_mm},
    {"mu_pa", "μ", "Pa", "Ogden shear modulus (stiffness)", &L::mu_pa, F::kRequired,
     &kRanges.mu_pa},
    {"alpha", "α", "", "Ogden exponent (strain hardening)", &L::alpha, F::kRequired,
     &kRanges.alpha},
    {"t_ref_mm", "t_ref", "mm", "Undeformed tissue extent in the compression direction",
     &L::t_ref_mm, F::kOptional, &kRanges.t_ref_mm},
};

using N = NeedleParams;
const RecordField<N> kNeedle[] = {
    {"length_mm", "needle length", "mm", "Free length from the base clamp to the tip",
     &N::length_mm, F::kRequired, &kRanges.needle_length_mm},
    {"outer_diameter_mm", "outer diameter", "mm", "18 G is 1.27 mm", &N::outer_diameter_mm,
     F::kRequired, &kRanges.outer_diameter_mm},
    {"inner_diameter_mm", "inner diameter", "mm", "0 for a solid needle", &N::inner_diameter_mm,
     F::kOptional, nullptr},
    {"youngs_modulus_mpa", "Young's modulus", "MPa", "Steel: 200 000 MPa", &N::youngs_modulus_mpa,
     F::kRequired, &kRanges.youngs_modulus_mpa},
    {"element_length_mm", "element length", "mm",
     "Target length of one beam element (smaller: finer mesh, slower)", &N::element_length_mm,
     F::kOptional, &kRanges.element_length_mm},
};

using T = TemplateParams;
const RecordField<T> kTemplate[] = {
    {"x_mm", "template x", "mm", "Position of the template before the skin (≤ 0)", &T::x_mm,
     F::kRequired, &kRanges.template_x_mm},
    {"enabled", "template enabled", "", "1: the template holds the needle; 0: no template",
     &T::enabled, F::kOptional, nullptr},
    {"min_arclength_from_base_mm", "template clearance", "mm",
     "The template is inactive while it is closer than this to the base clamp",
     &T::min_arclength_from_base_mm, F::kOptional, nullptr},
    {"hole_pitch_mm", "template hole pitch", "mm",
     "Distance between the template's rows of holes (5 mm is usual)", &T::hole_pitch_mm,
     F::kWhenSet, &kRanges.hole_pitch_mm},
    {"reference_row_y_mm", "template row 0 y", "mm",
     "Lateral position of the template's reference row (row 0)", &T::reference_row_y_mm,
     F::kWhenSet, &kRanges.reference_row_y_mm},
};

using B = BevelParams;
const RecordField<B> kBevel[] = {
    {"offset_mm", "bevel offset b", "mm",
     "Offset of each new contact point; its sign is the bevel's direction", &B::offset_mm,
     F::kOptional, nullptr},
    {"contact_interval_mm", "contact interval Δc", "mm",
     "Distance between contact points as the tip advances", &B::contact_interval_mm,
     F::kOptional, &kRanges.contact_interval_mm},
    {"smoothing", "smoothing w", "", "Weight of the tip's deflection in a new contact point (0–1)",
     &B::smoothing, F::kOptional, nullptr},
    // Written only when set: phantoms written before bevel rotation (issue 28) stay as they were.
    {"flip_cost", "bevel flip cost", "%",
     "Effort counted per 180° turn of the bevel, in % of the target depth (as P)", &B::flip_cost,
     F::kWhenSet, &kRanges.flip_cost},
};

using M = TissueParams;
const RecordField<M> kTissueModel[] = {
    {"lambda_min", "stretch clamp λ_min", "", "Lower clamp of the tissue stretch in the force law",
     &M::lambda_min, F::kOptional, nullptr},
    {"lambda_warn", "over-compression λ_warn", "",
     "Stretch below which the shaft is flagged over-compressed", &M::lambda_warn, F::kOptional,
     nullptr},
};

using S = SolverParams;
const RecordField<S> kSolver[] = {
    {"residual_tol", "residual tolerance", "N", "Converged when ‖R‖∞ is at most this",
     &S::residual_tol, F::kOptional, &kRanges.residual_tol},
    {"constraint_tol_mm", "constraint tolerance", "mm",
     "... and the template constraint holds to this", &S::constraint_tol_mm, F::kOptional,
     &kRanges.constraint_tol_mm},
    {"rounding_floor_factor", "rounding floor factor", "",
     "On fine meshes the tolerance is raised to this × ε × max|K| × max(1, ‖d‖∞)",
     &S::rounding_floor_factor, F::kOptional, &kRanges.rounding_floor_factor},
    {"rounding_floor_load_fraction", "rounding floor load fraction", "",
     "A residual below the floor counts only where the floor is at most this fraction of the load",
     &S::rounding_floor_load_fraction, F::kWhenSet, &kRanges.rounding_floor_load_fraction},
    {"rounding_step_tol_mm", "rounding step tolerance", "mm",
     "... or once a Newton correction was at most this", &S::rounding_step_tol_mm, F::kWhenSet,
     &kRanges.rounding_step_tol_mm},
    {"max_newton_iterations", "Newton iterations", "", "Newton iterations per attempt",
     &S::max_newton_iterations, F::kOptional, &kRanges.max_newton_iterations},
    {"max_halvings", "halvings", "", "Input-increment halvings before giving up",
     &S::max_halvings, F::kOptional, &kRanges.max_halvings},
    {"gauss_points", "Gauss points", "", "Gauss–Legendre points per integration segment (1–5)",
     &S::gauss_points, F::kOptional, nullptr},
    {"split_at_contact_points", "split at contact points", "",
     "Also split integration segments at contact points (about 3× the work)",
     &S::split_at_contact_points, F::kOptional, nullptr},
    {"contact_tolerance_mm", "contact tolerance", "mm",
     "Slack when comparing x_tip with x_last + Δc", &S::contact_tolerance_mm, F::kOptional,
     &kRanges.contact_tolerance_mm},
    {"solve_each_new_point", "solve each new point", "",
     "Solve every sub-step again after its new contact point (MODEL.md §5; ~25 % slower, the "
     "same equilibria within the tolerance)",
     &S::solve_each_new_point, F::kWhenSet, nullptr},
    {"probes_from_plant_state", "probes from the plant's state", "",
     "Start the mechanics-based controllers' central-difference probes from the plant's state "
     "instead of the model's own equilibrium there (slower, the same equilibria within the "
     "tolerance)",
     &S::probes_from_plant_state, F::kWhenSet, nullptr},
    {"tangent_every_iteration", "tangent every iteration", "",
     "Refresh Newton's tangent at every iteration (MODEL.md §6) instead of reusing a fresh one "
     "for the next step near convergence (more factorisations, the same equilibria within the "
     "tolerance)",
     &S::tangent_every_iteration, F::kWhenSet, nullptr},
    {"tangent_reuse_residual_factor", "tangent reuse below", "× tolerance",
     "A fresh tangent is reused for the next step when its step left ‖R‖∞ at most this × the "
     "residual tolerance",
     &S::tangent_reuse_residual_factor, F::kWhenSet, &kRanges.tangent_reuse_residual_factor},
    {"tangent_reuse_contraction", "tangent reuse contraction", "",
     "... and kept while each step with it shrinks ‖R‖∞ by this factor or more",
     &S::tangent_reuse_contraction, F::kWhenSet, &kRanges.tangent_reuse_contraction},
    {"every_node_unknown", "every node an unknown", "",
     "Solve for every node of the needle (MODEL.md §6) instead of condensing out the bare "
     "needle's interior nodes, whose cubic is exact (more unknowns, the same discrete system)",
     &S::every_node_unknown, F::kWhenSet, nullptr},
};

}  // namespace

std::span<const RecordField<Layer>> layerFields() { return kLayer; }
std::span<const RecordField<NeedleParams>> needleFields() { return kNeedle; }
std::span<const RecordField<TemplateParams>> templateFields() { return kTemplate; }
std::span<const RecordField<BevelParams>> bevelFields() { return kBevel; }
std::span<const RecordField<TissueParams>> tissueModelFields() { return kTissueModel; }
std::span<const RecordField<SolverParams>> solverFields() { return kSolver; }

}  // namespace needlelab
