#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/bevel_rotation.h"
#include "sim/scene.h"
#include "solver/banded_spd.h"
#include "tissue/rest_path.h"

namespace needlelab {

/// Control inputs u = [x_base, y_base, y_template] in mm (MODEL.md §3).
using Inputs = Eigen::Vector3d;
/// Tip output y = [x_tip (mm), y_tip (mm), k_tip = dv/dx at the tip (1)] (MODEL.md §6).
using TipState = Eigen::Vector3d;

/// Mutable simulation state: the needle configuration and the tissue's memory.
/// Cheap to copy, so that a controller can evaluate its own model beside the plant.
struct SimState {
  Inputs inputs = Inputs::Zero();
  Eigen::VectorXd dofs;        ///< [v_0, θ_0, v_1, θ_1, ...], node 0 at the base (mm, 1).
  RestPath rest_path;          ///< Contact points cut so far.
  double template_force_n = 0.0;  ///< Lateral force of the template on the needle (N).
  BevelRotation bevel;         ///< The bevel's orientation, with which new points are placed.
  /// Where moving tissue is now (scene.motion): empty without motion. Advanced with the tip
  /// by moveTo (ContactUpdate::kTrack) and initialState; probes keep it as it is.
  TissueMotionState motion;
};

/// A tissue quadrature point as the assembly needs it: shape functions, weight, rest path
/// and layer stay fixed while the inputs and the rest path do (the iterations of one solve).
struct TissuePoint {
  Eigen::Vector4d n;  ///< N(ξ) of the element.
  double w = 0.0;     ///< Quadrature weight (mm).
  double r = 0.0;     ///< Rest path there (mm).
  int element = 0;
  int layer = 0;
};

/// How the rest path at a tissue quadrature point follows the supported layers' lateral
/// displacements: r(x) interpolates two contact points, each carried by the layer holding it,
/// so ∂r/∂u_j is the interpolation weight of the points held by supported layer j (1 inside
/// the layer, blending to 0 over the contact interval at its ends). At most two supports.
struct PointSupport {
  int support[2] = {-1, -1};  ///< Index into the model's supports (−1: none).
  double weight[2] = {0.0, 0.0};
};

/// Scratch buffers of the solver, sized once per model; not part of the state.
struct Workspace {
  BandedSpdMatrix tangent;
  Eigen::VectorXd residual;
  Eigen::VectorXd rhs;
  Eigen::VectorXd constraint_solve;
  Eigen::VectorXd backup;
  std::vector<TissuePoint> points;  ///< The quadrature points of the solve in progress.
  /// What `points` were found for: the model, the base x and the cut path. A solve with the
  /// same three (a lateral move, a probe of a lateral input) keeps them.
  std::uint64_t points_model = 0;
  double points_x_base = 0.0;
  std::uint64_t points_motion = 0;  ///< The motion's serial (0: none).
  std::vector<ContactPoint> points_path;
  /// w·q at each of `points` for the current iterate.
  std::vector<double> point_load;
  /// w·(−dq/dc) at each of `points` for the current iterate: its tangent, assembled only when
  /// Newton takes a step (not at the iterate that converges).
  std::vector<double> point_tangent;

  /// Supported layers (NeedleModel::supportCount(), m; all empty without): the bordered
  /// Newton system's extra unknowns and blocks, sized once.
  std::vector<PointSupport> point_support;  ///< Beside `points`.
  std::vector<int> contact_support;         ///< Per contact point, the support holding it.
  Eigen::VectorXd support_u;         ///< The iterate's lateral displacements u (mm).
  Eigen::VectorXd support_u0;        ///< The displacements the state's rest path has.
  Eigen::VectorXd support_force;     ///< F_j = Σ w·g·∂r/∂u_j, the needle's force on each (N).
  Eigen::VectorXd support_residual;  ///< R_u = K·u − F (N).
  Eigen::VectorXd support_rhs;       ///< The u part of a bordered solve's right-hand side.
  Eigen::VectorXd support_constraint;  ///< The u part of the template's bordered solve.
  Eigen::MatrixXd support_coupling;  ///< n × m: B, B_j = Σ w·g'·∂r/∂u_j·N (−∂R_d/∂u_j).
  Eigen::MatrixXd support_solved;    ///< n × m: K⁻¹B.
  Eigen::MatrixXd support_schur;     ///< m × m: C − BᵀK⁻¹B, then its Cholesky factor.

  /// Newton's condensed system (SolverParams::every_node_unknown false; NeedleModel::newton):
  /// the bare needle's kept nodes (the base, the template element's two, the first loaded
  /// element's first: ascending, at most four, the last the first loaded one) renumbered to
  /// the nodes just before the loaded one, so that the system is the trailing block of the
  /// full one from node `condensed_first` on and every loaded element keeps its index.
  std::array<int, 4> condensed_kept{};
  int condensed_kept_count = 0;  ///< 0: no condensed system built yet.
  std::uint64_t condensed_model = 0;  ///< The model it was built for.
  int condensed_first = 0;       ///< The node the base is in the condensed system.
  BandedSpdMatrix condensed_beam;     ///< K_beam of the condensed chain (its trailing block).
  BandedSpdMatrix condensed_tangent;  ///< Newton's tangent of it, then its factor.
  Eigen::VectorXd condensed_dofs;     ///< The iterate in the condensed numbering.

  /// The residual a converged Newton solve ended with (residual, point_load, point_tangent)
  /// and what it was computed for: the system's first row, the template force and the
  /// iterate (its rows from `converged_first`). A solve that starts at that very iterate with
  /// the same quadrature points (a template-only move) takes it instead of computing it
  /// again: the same bits. Cleared by every other writer of those arrays and by findPoints
  /// when it finds new points.
  /// (Its key is the points' own: the model, base x, motion and cut path fix the template's
  /// element, its g and the condensed layout too. Code writing `residual` directly clears it.)
  bool converged_valid = false;
  int converged_first = 0;
  double converged_force = 0.0;
  Eigen::VectorXd converged_dofs;
};

/// Result of one equilibrium solve or one sub-stepped move.
struct SolveReport {
  bool converged = false;
  int newton_iterations = 0;  ///< Summed over every attempt and sub-step.
  /// Tangents assembled and factorised, summed alike: one per iteration with
  /// solver.tangent_every_iteration, fewer under modified Newton.
  int factorisations = 0;
  /// Residuals evaluated, summed alike: a solve that starts where the last converged one
  /// ended, with the same quadrature points, takes that one's (Workspace::converged_valid).
  int residuals = 0;
  int solves = 0;             ///< Equilibrium solves performed (attempts included).
  int halvings = 0;           ///< Input-increment halvings needed.
  double residual = 0.0;      ///< Final ‖R‖∞.
  std::string message;        ///< Why it failed, empty on success.
};

/// Whether a move may change the tissue memory.
enum class ContactUpdate {
  kTrack,   ///< Add points at the tip as it advances, remove them on retraction (the plant).
  kFreeze,  ///< Keep the rest path as it is (Jacobian probing).
};

/// Support reactions on the needle at equilibrium.
struct Reactions {
  double base_force_n = 0.0;
  double base_moment_nmm = 0.0;
  double template_force_n = 0.0;
  double tissue_force_n = 0.0;  ///< ∫q dx, the resultant of the tissue on the needle.
};

/// Where the tissue is most compressed along the shaft (MODEL.md §4 safety indicator).
struct StretchSummary {
  double min_stretch = 1.0;
  double x_mm = 0.0;             ///< Location of the minimum (0 when no tissue is loaded).
  bool over_compressed = false;  ///< min_stretch < λ_warn.
};

/// The minimum tissue stretch of an equilibrium and its linearisation in the inputs,
///   λ_min(u + δu) ≈ min_stretch + gradient·δu,
/// taken at the most compressed quadrature point (λ_min is a minimum over points, so the
/// linearisation holds while that point stays the most compressed).
struct StretchSensitivity {
  double min_stretch = 1.0;
  double x_mm = 0.0;                                   ///< Where the minimum is.
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  ///< ∂λ_min/∂[x_base, y_base, y_template], 1/mm.
};

/// Needle shape sampled at the nodes, with the tissue quantities there.
struct NeedleShape {
  std::vector<double> x_mm, y_mm, slope, rest_y_mm, force_n_per_mm, stretch;
};

/// The needle-in-tissue mechanics of one scene: immutable parameters and the constants
/// derived from them (element stiffness, quadrature). All methods are const and thread-safe;
/// the state and workspace they advance are the caller's.
///
/// Equilibrium (MODEL.md §6), for the Hermite-cubic discretisation d of EI·v'''' = q:
///   R(d) = K_beam·d + ∫ N(x)ᵀ k(λ)·c(x) dx = f_supports,   c = v − r,
/// with the base clamp (v_0 = y_base, θ_0 = 0) eliminated and the template roller
/// gᵀd = y_template imposed through a multiplier (the template force).
///
/// Supported layers (a motion entry's support_n_per_mm = K_j): the layer's tissue, its contact
/// points with it, is displaced laterally by an unknown u_j, so the rest path at a quadrature
/// point is r = r₀ + Σ_j s_j·(u_j − u₀_j), s_j = ∂r/∂u_j (PointSupport), and the energy
///   Π(d, u) = ½dᵀK_beam·d + Σ_p w_p·W(v_p − r_p) + Σ_j ½K_j·u_j²   (W' = g = k(λ)c = −q)
/// is stationary in (d, u):
///   R_d = K_beam·d + Σ_p w_p·g_p·N_pᵀ − g·F_T = 0,
///   R_u,j = K_j·u_j − F_j = 0,   F_j = Σ_p w_p·g_p·s_pj  (the needle's force on layer j),
/// with the symmetric tangent [K −B; −Bᵀ C], K the needle's, B_j = Σ w·g'·s_j·N,
/// C = diag(K_j) + Σ w·g'·s·sᵀ (g' = −dq/dc). Newton solves it bordered: the banded LDLᵀ of
/// K, X = K⁻¹B (m solves) and the m × m Schur complement S = C − BᵀX (Cholesky):
///   x = K⁻¹r_d + X·y,   y = S⁻¹(r_u + BᵀK⁻¹r_d);
/// the template's multiplier is then eliminated as without supports. After convergence the
/// supported tissue is moved to u (SimState::motion, its contact points with it).
class NeedleModel {
 public:
  /// Throws std::invalid_argument if validateScene() rejects the scene.
  explicit NeedleModel(Scene scene);

  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] int elementCount() const { return elements_; }
  [[nodiscard]] int nodeCount() const { return elements_ + 1; }
  [[nodiscard]] int dofCount() const { return 2 * (elements_ + 1); }
  [[nodiscard]] double elementLengthMm() const { return h_; }
  [[nodiscard]] double lengthMm() const { return scene_.needle.length_mm; }

  /// Straight needle with its tip at x_tip (default: at the skin), base and template at
  /// y_entry; the first contact point is placed if the tip is in tissue, with the bevel's
  /// rotation `bevel` (a flip scheduled at the start depth turns the first point). Solved.
  [[nodiscard]] SimState initialState(double y_entry_mm, double x_tip_mm = 0.0,
                                      const BevelRotation& bevel = {}) const;
  [[nodiscard]] Workspace makeWorkspace() const;

  /// Moves the inputs to `target` and solves equilibrium at every sub-step (MODEL.md §5):
  /// the tip advances at most Δc per solve; lateral inputs are interpolated alike; after
  /// each solve a due contact point is added, which the next sub-step's solve takes in; the
  /// move's end is solved again with its point (every sub-step is, with
  /// solver.solve_each_new_point). On failure the state is left at the last converged sub-step,
  /// solved again with its points and tissue, and the report says why (and if that failed too).
  SolveReport moveTo(const Inputs& target, SimState& state, Workspace& ws,
                     ContactUpdate contacts = ContactUpdate::kTrack) const;

  /// Solves equilibrium at `target` without sub-stepping for insertion, halving the input
  /// increment on failure (at most solver.max_halvings times).
  SolveReport solveAt(const Inputs& target, SimState& state, Workspace& ws) const;

  /// Tip output y = [x_tip, y_tip, slope].
  [[nodiscard]] TipState tip(const SimState& state) const;
  /// Deflection v and slope at arclength s from the base.
  [[nodiscard]] Eigen::Vector2d deflectionAt(const SimState& state, double s_mm) const;
  /// Curvature v'' (1/mm) at arclength s from the base (linear within an element).
  [[nodiscard]] double curvatureAt(const SimState& state, double s_mm) const;
  [[nodiscard]] NeedleShape shape(const SimState& state) const;
  [[nodiscard]] StretchSummary stretchSummary(const SimState& state) const;
  /// The minimum stretch with the needle's base at x_base and its dofs and the rest path
  /// as they are in `state` (the needle slid through the tissue without deforming).
  [[nodiscard]] double minStretchAt(const SimState& state, double x_base_mm) const;
  [[nodiscard]] Reactions reactions(const SimState& state, Workspace& ws) const;

  /// Residual R(d) − f_supports and tangent of the current state (for tests of the tangent).
  /// The rows of the clamped base DOFs hold the base reaction, not zero.
  void residualAndTangent(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual,
                          BandedSpdMatrix* tangent) const;

  /// Adds the tissue's nodal forces ∫ Nᵀ·k(λ)c dx to `residual` and, if given, its tangent
  /// ∫ N·Nᵀ·(−dq/dc) dx to `tangent` (the beam part is not included).
  void addTissue(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual,
                 BandedSpdMatrix* tangent) const;

  /// Adds ∂R/∂x_base to `out`: how the tissue's nodal forces change as the needle advances
  /// with its dofs and the rest path held fixed. Exact for the discretised residual
  /// (quadrature points and segment ends move, see TissueSegment); at a kink (a boundary
  /// fixed in space at a node or at the tip) the symmetric derivative.
  void addTissueInsertionDerivative(const SimState& state, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Exact input–output Jacobian J = ∂y/∂u of the tip output y = [x_tip, y_tip, k_tip] with
  /// respect to u = [x_base, y_base, y_template], by linearising the equilibrium (with the
  /// rest path frozen) and reusing one factorisation of the tangent for all three columns:
  ///   K·δd − g·δF = −(∂R/∂u − ∂g/∂u·F),   gᵀ·δd = δy_T − (∂g/∂u)ᵀd.
  /// With insertion_scale_mm = 0 the x_base column uses addTissueInsertionDerivative: the
  /// point derivative, symmetric at a kink. y(x_base) has kinks wherever a boundary fixed in
  /// space (skin, layer interface, the cut end x_c,max) meets a node or the tip, and the
  /// plant's tip often stops a hair past its newest contact point. With a scale ε > 0 the
  /// x_base column instead takes ∂R/∂x_base as the secant [R(x_base + ε) − R(x_base − ε)]/2ε,
  /// which is what central differences of step ε see; the mechanics-based controllers pass
  /// their fd_epsilon_mm, so that "-exact" and central differences steer alike.
  /// `state` must be an equilibrium of this model. Returns false (J untouched) if the
  /// tangent is not positive definite.
  ///
  /// With `stretch`, the same factorisation also gives the minimum stretch's sensitivity:
  /// at the most compressed point, λ = 1 − |c|/t_ref and c = v − r, so
  ///   ∂λ/∂u = −sign(c)/t_ref · N(ξ)·∂d/∂u   (0 where λ is clamped at λ_min),
  /// plus, for x_base, the change of λ_min as the needle slides through the tissue with its
  /// dofs frozen, as the secant over ±kStretchSecantMm. That secant is wide on purpose:
  /// λ_min is a minimum over quadrature points, and as element ends slide past a fixed
  /// boundary (the skin, a layer interface) the point derivative swings by orders of
  /// magnitude within hundredths of a millimetre (−0.4 /mm at ±1e-3 mm, −0.0001 /mm at
  /// ±0.5 mm, just inside the skin); a controller stepping 1 mm needs the latter.
  bool tipJacobian(const SimState& state, Workspace& ws, Eigen::Matrix3d& jacobian,
                   double insertion_scale_mm = 0.0, StretchSensitivity* stretch = nullptr) const;
  /// The half-width of the stretch's sliding secant: half the default insertion step.
  static constexpr double kStretchSecantMm = 0.5;
  /// With supports and insertion_scale_mm = 0, the half-width of the secant that gives the
  /// supports' force derivative ∂F/∂x_base (the needle's part keeps its point derivative).
  static constexpr double kSupportSecantMm = 1e-4;

  /// The layers where they are in `state` (moved by the tissue motion) or as planned.
  [[nodiscard]] const std::vector<Layer>& layersOf(const SimState& state) const {
    return state.motion.active() ? state.motion.layers : scene_.tissue.layers;
  }
  /// Where the tissue point planned at (x, y) is in `state` (moved with its layer).
  [[nodiscard]] std::array<double, 2> movedPoint(const SimState& state, double x_mm, double y_mm) const {
    return needlelab::movedPoint(scene_.tissue.layers, state.motion, x_mm, y_mm);
  }
  /// Each motion entry's displacement in `state` (empty without motion).
  [[nodiscard]] std::vector<LayerShift> layerShifts(const SimState& state) const {
    return needlelab::layerShifts(scene_.tissue.layers, scene_.motion, state.motion);
  }

  /// Supported layers (scene.motion entries with support_n_per_mm), in the order of the
  /// motion entries: their lateral displacements are unknowns of the equilibrium.
  [[nodiscard]] int supportCount() const { return static_cast<int>(supports_.size()); }

  /// The bordered system of a scene with supports at `state` with the supported layers'
  /// lateral displacements `support_u` (the state's own: state.motion.lateral_mm), for tests
  /// of the tangent: `residual` (n + m) = [R_d; R_u] with the base rows zero, `tangent`
  /// (n + m square, dense; base rows and columns those of the identity) its derivative, the
  /// very blocks Newton factorises. See newton() for the equations.
  void borderedResidualAndTangent(const SimState& state, const Eigen::Ref<const Eigen::VectorXd>& support_u,
                                  Workspace& ws, Eigen::VectorXd& residual, Eigen::MatrixXd* tangent) const;

  /// Is the template constraint active in this configuration, and where on the needle.
  [[nodiscard]] bool templateActive(const Inputs& inputs, double* s_mm = nullptr) const;

 private:
  /// Newton iterations at fixed inputs from the state's dofs as the initial guess.
  bool newton(SimState& state, Workspace& ws, SolveReport& report) const;
  /// The system a Newton iteration works on: the full one, or the condensed one in the
  /// workspace's trailing rows (see newton()).
  struct System;
  /// Sets up ws's condensed system for this solve: the bare needle from the base to the
  /// first loaded element, its interior nodes eliminated. False (nothing to eliminate): the
  /// full system. `template_element` is the template's element, or −1.
  bool condense(int template_element, Workspace& ws) const;
  /// Writes the condensed iterate back into state.dofs, the eliminated nodes from their
  /// span's cubic (the exact solution of the unloaded beam between its kept nodes).
  void expandCondensed(const Workspace& ws, SimState& state) const;
  /// Moves nodal loads given on every node (rows below the first loaded element's) onto ws's
  /// condensed system's rows, in place: what they do to the kept nodes, exactly.
  void condenseLoads(const Workspace& ws, Eigen::Ref<Eigen::VectorXd> loads) const;
  /// Finds the tissue quadrature points of `state` into ws.points (and their supports), unless
  /// those kept are for the same model, base x, motion and cut path.
  void findPoints(const SimState& state, Workspace& ws) const;
  /// The supports' weights ∂r/∂u at x (PointSupport), from ws.contact_support.
  [[nodiscard]] PointSupport pointSupportAt(const RestPath& path, const std::vector<int>& contact_support,
                                            double x_mm) const;
  /// Fills ws.contact_support for the state's rest path (each point's supported layer).
  void findContactSupports(const SimState& state, Workspace& ws) const;
  /// B and C (support_coupling, support_schur) at the iterate of the last residualCached.
  void supportTangentCached(Workspace& ws) const;
  /// With ws.tangent factorised and B, C assembled (base rows of B zero): K⁻¹B and the
  /// Cholesky factor of the Schur complement C − BᵀK⁻¹B. False if that is not positive definite.
  bool factorizeSupports(Workspace& ws) const;
  /// Solves [K −B; −Bᵀ C]·[x; y] = [rd; ru] in place (after factorizeSupports).
  void solveBordered(const Workspace& ws, Eigen::Ref<Eigen::VectorXd> rd, Eigen::Ref<Eigen::VectorXd> ru) const;
  /// F_j(x_base): the needle's force on each supported layer with the base at x_base, the dofs
  /// and rest path as in `state` (the insertion column of the Jacobian).
  void supportForcesAt(const SimState& state, double x_base, Workspace& ws, Eigen::Ref<Eigen::VectorXd> out) const;
  /// Moves the state's supported tissue to ws.support_u (its contact points with it) and
  /// records the forces: after a converged Newton solve.
  void commitSupports(SimState& state, Workspace& ws) const;
  /// Moves the tissue to the motion at the state's tip depth; true if it moved.
  bool updateMotion(SimState& state) const;
  /// Adds or removes contact points as the tip position requires; true if the path changed.
  bool updateContacts(SimState& state) const;

  /// A piece [a, b] (mm along x) of one element lying in one layer of cut tissue, over which
  /// the tissue force is integrated by Gauss quadrature, with how fast each end moves along
  /// x per mm of x_base: 1 at an element boundary, which moves with the needle; 0 at a
  /// boundary fixed in space (skin, layer interface, cut end x_c,max, contact point). Where
  /// the two coincide (within solver.contact_tolerance_mm) the speed depends on the
  /// direction: `fwd` as the needle advances, `back` as it retracts.
  struct TissueSegment {
    int element = 0;
    double xa = 0.0;  ///< x of the element's first node.
    double a = 0.0, b = 0.0;
    double va_fwd = 0.0, va_back = 0.0, vb_fwd = 0.0, vb_back = 0.0;
    int layer = 0;
  };
  /// Calls f(segment) for every integration segment of the cut tissue, in increasing x, with
  /// the needle's base at x_base (state.inputs[0] but for probes of ∂R/∂x_base); the end
  /// speeds are filled only with kSpeeds (the insertion derivative needs them).
  template <bool kSpeeds, class F>
  void forEachTissueSegment(const SimState& state, double x_base, F&& f) const;
  /// Calls f(element, ξ, weight_mm, x_mm, r_mm, layer) for every tissue quadrature point,
  /// r being the rest path there.
  template <class F>
  void forEachTissuePoint(const SimState& state, double x_base, F&& f) const;
  /// addTissue with the base at x_base instead of state.inputs[0].
  void addTissueAt(const SimState& state, double x_base, Eigen::Ref<Eigen::VectorXd> residual,
                   BandedSpdMatrix* tangent) const;
  /// Adds the tissue's forces and tangent at points(f) (f visits TissuePoints), element by
  /// element, behind addTissueAt (residualCached adds the same terms in the same order from
  /// the kept points).
  template <class Points>
  void accumulateTissue(const SimState& state, Points&& points, Eigen::Ref<Eigen::VectorXd> residual,
                        BandedSpdMatrix* tangent) const;
  /// Subtracts the template's support g·F_T (state.template_force_n) from the residual of the
  /// element that holds the template, when it holds the needle.
  void subtractTemplateForce(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual) const;
  /// Residual of `state` with the quadrature points in ws.points (ws.point_load and
  /// ws.point_tangent filled).
  void residualCached(const SimState& state, Workspace& ws) const;
  /// The same for the system `sys` (its dofs, beam and rows; the template force on its
  /// template element), into ws.residual's rows of it.
  void residualCached(const SimState& state, const System& sys, Workspace& ws) const;
  /// The tangent at the iterate of the last residualCached, into ws.tangent: the same
  /// additions in the same order as residualAndTangent's (bit for bit).
  void tangentCached(Workspace& ws) const;
  /// The same for the system `sys`, into its tangent.
  void tangentCached(const System& sys, Workspace& ws) const;

  Scene scene_;
  std::uint64_t id_ = 0;  // unique per constructed model (copies share it with the scene)
  int elements_ = 0;
  double h_ = 0.0;
  double ei_ = 0.0;
  double beam_max_entry_ = 0.0;        // largest entry of K_beam, N/mm
  Eigen::Matrix4d element_stiffness_;  // one element's K_beam
  BandedSpdMatrix beam_stiffness_;     // K_beam, full dof set, unconstrained
  std::vector<double> layer_mu_;       // per layer, N/mm²
  std::vector<double> gauss_xi_, gauss_w_;  // on [0, 1]
  struct Support {
    int layer = 0;
    double k_n_per_mm = 0.0;
  };
  std::vector<Support> supports_;  // the supported layers, in motion order
  std::vector<int> layer_support_;  // per layer, its support index or −1
};

/// Hermite-cubic shape functions of an element of length h at ξ ∈ [0, 1]:
/// v(ξ) = N1·v_a + N2·θ_a + N3·v_b + N4·θ_b.
[[nodiscard]] Eigen::Vector4d hermiteShape(double xi, double h);
/// dv/dx of the same, in 1/mm (for the v dofs) and 1 (for the θ dofs).
[[nodiscard]] Eigen::Vector4d hermiteShapeSlope(double xi, double h);
/// d²v/dx² of the same, in 1/mm² (v dofs) and 1/mm (θ dofs).
[[nodiscard]] Eigen::Vector4d hermiteShapeCurvature(double xi, double h);

}  // namespace needlelab
