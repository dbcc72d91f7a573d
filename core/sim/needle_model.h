#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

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
};

/// Scratch buffers of the solver, sized once per model; not part of the state.
struct Workspace {
  BandedSpdMatrix tangent;
  Eigen::VectorXd residual;
  Eigen::VectorXd rhs;
  Eigen::VectorXd constraint_solve;
  Eigen::VectorXd backup;
};

/// Result of one equilibrium solve or one sub-stepped move.
struct SolveReport {
  bool converged = false;
  int newton_iterations = 0;  ///< Summed over every attempt and sub-step.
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
  /// y_entry; the first contact point is placed if the tip is in tissue. Solved.
  [[nodiscard]] SimState initialState(double y_entry_mm, double x_tip_mm = 0.0) const;
  [[nodiscard]] Workspace makeWorkspace() const;

  /// Moves the inputs to `target` and solves equilibrium at every sub-step (MODEL.md §5):
  /// the tip advances at most Δc per solve; lateral inputs are interpolated alike; after
  /// each solve a due contact point is added and the state solved again. On failure the
  /// state is left at the last converged sub-step and the report says why.
  SolveReport moveTo(const Inputs& target, SimState& state, Workspace& ws,
                     ContactUpdate contacts = ContactUpdate::kTrack) const;

  /// Solves equilibrium at `target` without sub-stepping for insertion, halving the input
  /// increment on failure (at most solver.max_halvings times).
  SolveReport solveAt(const Inputs& target, SimState& state, Workspace& ws) const;

  /// Tip output y = [x_tip, y_tip, slope].
  [[nodiscard]] TipState tip(const SimState& state) const;
  /// Deflection v and slope at arclength s from the base.
  [[nodiscard]] Eigen::Vector2d deflectionAt(const SimState& state, double s_mm) const;
  [[nodiscard]] NeedleShape shape(const SimState& state) const;
  [[nodiscard]] StretchSummary stretchSummary(const SimState& state) const;
  [[nodiscard]] Reactions reactions(const SimState& state, Workspace& ws) const;

  /// Residual R(d) − f_supports and tangent of the current state (for tests of the tangent).
  /// The rows of the clamped base DOFs hold the base reaction, not zero.
  void residualAndTangent(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual,
                          BandedSpdMatrix* tangent) const;

  /// Adds the tissue's nodal forces ∫ Nᵀ·k(λ)c dx to `residual` and, if given, its tangent
  /// ∫ N·Nᵀ·(−dq/dc) dx to `tangent` (the beam part is not included).
  void addTissue(const SimState& state, Eigen::Ref<Eigen::VectorXd> residual,
                 BandedSpdMatrix* tangent) const;

  /// Exact input–output Jacobian J = ∂y/∂u of the tip output y = [x_tip, y_tip, k_tip] with
  /// respect to u = [x_base, y_base, y_template], by linearising the equilibrium (with the
  /// rest path frozen) and reusing one factorisation of the tangent for all three columns:
  ///   K·δd − g·δF = −(∂R/∂u − ∂g/∂u·F),   gᵀ·δd = δy_T − (∂g/∂u)ᵀd.
  /// The x_base column includes the boundary terms of the layer interfaces, the skin and
  /// x_c,max moving along the needle. `state` must be an equilibrium of this model.
  /// Returns false (J untouched) if the tangent is not positive definite.
  bool tipJacobian(const SimState& state, Workspace& ws, Eigen::Matrix3d& jacobian) const;

  /// Is the template constraint active in this configuration, and where on the needle.
  [[nodiscard]] bool templateActive(const Inputs& inputs, double* s_mm = nullptr) const;

 private:
  /// Newton iterations at fixed inputs from the state's dofs as the initial guess.
  bool newton(SimState& state, Workspace& ws, SolveReport& report) const;
  /// Adds or removes contact points as the tip position requires; true if the path changed.
  bool updateContacts(SimState& state) const;

  /// Calls f(element, ξ, weight_mm, x_mm, r_mm, layer) for every tissue quadrature point,
  /// r being the rest path there.
  template <class F>
  void forEachTissuePoint(const SimState& state, F&& f) const;

  Scene scene_;
  int elements_ = 0;
  double h_ = 0.0;
  double ei_ = 0.0;
  double beam_max_entry_ = 0.0;        // largest entry of K_beam, N/mm
  BandedSpdMatrix beam_stiffness_;     // K_beam, full dof set, unconstrained
  std::vector<double> layer_mu_;       // per layer, N/mm²
  std::vector<double> gauss_xi_, gauss_w_;  // on [0, 1]
};

/// Hermite-cubic shape functions of an element of length h at ξ ∈ [0, 1]:
/// v(ξ) = N1·v_a + N2·θ_a + N3·v_b + N4·θ_b.
[[nodiscard]] Eigen::Vector4d hermiteShape(double xi, double h);
/// dv/dx of the same, in 1/mm (for the v dofs) and 1 (for the θ dofs).
[[nodiscard]] Eigen::Vector4d hermiteShapeSlope(double xi, double h);

}  // namespace needlelab
