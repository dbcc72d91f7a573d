#include "control/law.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/small_qp.h"

namespace needlelab {

namespace {

// GCC 12 takes JacobiSVD's fixed-size singular values for uninitialised when it inlines the
// copy below (a known false positive with Eigen); they are set by the decomposition. (Clang
// has no such warning, and would warn about the unknown name.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

/// Δx = −J⁺·v through the SVD J = U·Σ·Vᵀ, damped past the condition bound: one formula for
/// the fixed 3 × 3 J of the square controllers (whose results the study keeps to the last
/// bit) and the m × n J of any other.
template <class Matrix, class Vector>
Eigen::Matrix<double, Matrix::ColsAtCompileTime, 1, 0, Matrix::MaxColsAtCompileTime, 1>
pseudoInverseStep(const Matrix& j, const Vector& v, double condition_bound, double& condition,
                  bool& damped) {
  const Eigen::JacobiSVD<Matrix> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const typename Eigen::JacobiSVD<Matrix>::SingularValuesType sigma = svd.singularValues();
  const Eigen::Index k = sigma.size();
  condition = sigma[k - 1] > 0.0 ? sigma[0] / sigma[k - 1] : std::numeric_limits<double>::infinity();
  const Vector utv = svd.matrixU().transpose() * v;
  const double lambda = condition > condition_bound ? sigma[0] / condition_bound : 0.0;
  damped = lambda > 0.0;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> coeff(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double denom = sigma[i] * sigma[i] + lambda * lambda;
    coeff[i] = denom > 0.0 ? sigma[i] / denom * utv[i] : 0.0;
  }
  if constexpr (Matrix::ColsAtCompileTime == 3 && Matrix::RowsAtCompileTime == 3) {
    return -(svd.matrixV() * Eigen::Vector3d(coeff));
  } else {
    return -(svd.matrixV().leftCols(k) * coeff);
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// The constrained step stops the run as infeasible when, with a budget or the stretch
/// limit binding, it achieves less than this fraction of the resolved-rate step's output
/// change (the constraints hold the tip away from the target).
constexpr double kStallFraction = 0.01;

/// The column of the bevel input (issue 28) among the law's input indices 0–2 (x_base,
/// y_base, y_template).
constexpr int kBevelAxis = 3;

/// The projector onto the null space of J (m × n): V's columns past J's numerical rank
/// (singular values above σ_max / condition_bound).
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4> nullSpaceProjector(
    const JacobianMxN& j, double condition_bound) {
  const Eigen::JacobiSVD<JacobianMxN> svd(j, Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();
  const Eigen::Index n = j.cols();
  Eigen::Index rank = 0;
  while (rank < sigma.size() && sigma[rank] > 0.0 && sigma[rank] * condition_bound > sigma[0]) ++rank;
  const auto v_null = svd.matrixV().rightCols(n - rank);
  return v_null * v_null.transpose();
}

/// Regulation of the lateral step ("thresholding"): both lateral components scaled by one
/// factor so that the larger is at most the bound.
void regulateLateral(const ControllerSettings& s, Eigen::Vector3d& dx, LawStep& out) {
  if (!s.regulate) return;
  const double m = std::max(std::abs(dx[1]), std::abs(dx[2]));
  if (m > s.regulation_bound_mm) {
    dx.tail<2>() *= s.regulation_bound_mm / m;
    out.regulated = true;
  }
}

/// The per-axis bounds on the inputs that move: the insertion step, the lateral workspace.
/// Sets the applied step, the move the inputs make ((u + Δx) − u, as the paper's law).
void boundStep(const ControllerSettings& s, const AxisMask& moves, const Inputs& u,
               Eigen::Vector3d dx, LawStep& out) {
  if (moves[0] && std::abs(dx[0]) > s.max_insertion_step_mm) {
    dx[0] = std::copysign(s.max_insertion_step_mm, dx[0]);
    out.insertion_clipped = true;
  }
  for (int a = 0; a < 3; ++a) {
    if (!moves[a]) continue;
    double target = u[a] + dx[a];
    if (a > 0) {
      const double clamped = std::clamp(target, -s.lateral_limit_mm, s.lateral_limit_mm);
      if (clamped != target) out.lateral_limited = true;
      target = clamped;
    }
    dx[a] = target - u[a];
  }
  out.dx_applied = dx;
}

}  // namespace

AxisMask lawInputs(const ControllerSettings& s) {
  std::string why;
  const std::optional<AxisMask> in = parseInputSelection(s.inputs, why);
  if (!in) throw std::invalid_argument("controller.inputs: " + why);
  return *in;
}

AxisMask lawOutputs(const ControllerSettings& s) {
  std::string why;
  const std::optional<AxisMask> out = parseOutputSelection(s.outputs, why);
  if (!out) throw std::invalid_argument("controller.outputs: " + why);
  return *out;
}

ResolvedRateLaw::ResolvedRateLaw(const ControllerSettings& s)
    : s_(s), general_(usesGeneralLaw(s)), bevel_(selectsBevel(s.inputs)),
      inputs_(lawInputs(s)), outputs_(lawOutputs(s)) {}

LawStep ResolvedRateLaw::step(const LawInput& in) const {
  return general_ ? generalStep(in) : step(in.jacobian, in.error, in.inputs);
}

LawStep ResolvedRateLaw::generalStep(const LawInput& in) const {
  LawStep out;
  const Inputs& u = in.inputs;
  const Inputs& u0 = in.start_inputs;
  int cols[4], rows[3];
  int n = 0, m = 0;
  for (int a = 0; a < 3; ++a) {
    if (inputs_[a]) cols[n++] = a;
    if (outputs_[a]) rows[m++] = a;
  }
  if (bevel_) cols[n++] = kBevelAxis;
  const Eigen::Vector3d no_column = Eigen::Vector3d::Zero();
  const Eigen::Vector3d& bevel_column = in.bevel_column ? *in.bevel_column : no_column;
  // The chosen block of J, the weighted error and the weights.
  const Eigen::Vector3d weights = s_.output_weights.isZero() ? s_.kp : s_.output_weights;
  JacobianMxN js(m, n);
  VectorUpTo3 v(m), sqrt_w(m);
  for (int i = 0; i < m; ++i) {
    v[i] = s_.kp[rows[i]] * in.error[rows[i]];
    sqrt_w[i] = std::sqrt(weights[rows[i]]);
    for (int k = 0; k < n; ++k) {
      js(i, k) = cols[k] == kBevelAxis ? bevel_column[rows[i]] : in.jacobian(rows[i], cols[k]);
    }
  }
  const JacobianMxN jw = sqrt_w.asDiagonal() * js;

  VectorUpTo4 dxs(n);
  if (n < m) {
    // Weighted least squares: what the inputs cannot do is left in the residual.
    const VectorUpTo3 vw = sqrt_w.cwiseProduct(v);
    dxs = pseudoInverseStep(jw, vw, s_.condition_bound, out.condition, out.damped);
    out.ls_residual = (jw * dxs + vw).norm();
  } else if (n == 3 && m == 3) {
    // All of them (constraints only): the square law's fixed-size SVD, bit for bit.
    dxs = pseudoInverseStep(Eigen::Matrix3d(js), Eigen::Vector3d(v), s_.condition_bound,
                            out.condition, out.damped);
  } else {
    dxs = pseudoInverseStep(js, v, s_.condition_bound, out.condition, out.damped);
  }
  if (n > m && s_.redundancy != "min-norm") {
    VectorUpTo4 z = VectorUpTo4::Zero(n);
    if (s_.redundancy == "min-effort") {
      for (int k = 0; k < n; ++k) {
        if (cols[k] == 1 || cols[k] == 2) z[k] = -s_.nullspace_gain * (u[cols[k]] - u0[cols[k]]);
      }
    } else if (in.stretch) {  // max-stretch
      for (int k = 0; k < n; ++k) z[k] = cols[k] == kBevelAxis ? 0.0 : in.stretch->gradient[cols[k]];
      const double norm = z.norm();
      z = norm > 0.0 ? VectorUpTo4(z * (s_.stretch_ascent_mm / norm)) : VectorUpTo4::Zero(n);
    }
    dxs += nullSpaceProjector(js, s_.condition_bound) * z;
  }
  for (int k = 0; k < n; ++k) {
    (cols[k] == kBevelAxis ? out.bevel_raw : out.dx_raw[cols[k]]) = dxs[k];
  }
  Eigen::Vector3d dx = out.dx_raw;
  // The bevel's fraction lies in [0, 1]: the phantom's side (0) to all turned (1).
  out.bevel = std::clamp(out.bevel_raw, 0.0, 1.0);
  out.bevel_limited = out.bevel != out.bevel_raw;

  regulateLateral(s_, dx, out);

  if (!hasLawConstraints(s_)) {
    boundStep(s_, inputs_, u, dx, out);  // on the chosen inputs only
    if (in.stretch) {
      out.predicted_stretch = in.stretch->min_stretch + in.stretch->gradient.dot(out.dx_applied);
    }
    return out;
  }

  // The constrained step: a QP in the chosen inputs. Each input's interval is the
  // intersection of its bounds; which one binds is reported.
  enum Bound { kStepBound, kWorkspace, kBudget, kTrust, kBevelRange };
  SmallQp qp;
  qp.h = jw.transpose() * jw + kQpInputWeight * SmallQp::Matrix::Identity(n, n);
  SmallQp::Vector ref(n), lo(n), hi(n);
  Bound lo_by[4], hi_by[4];
  const bool with_stretch = s_.min_stretch > 0.0;
  for (int k = 0; k < n; ++k) {
    const int a = cols[k];
    if (a == kBevelAxis) {
      ref[k] = out.bevel_raw;
      lo[k] = 0.0;
      hi[k] = 1.0;
      lo_by[k] = hi_by[k] = kBevelRange;
      continue;
    }
    // The reference is the step the unconstrained law would take: the insertion clipped on
    // its own, so that the tracking does not ask the lateral inputs to make up for it.
    ref[k] = a == 0 ? std::clamp(dx[a], -s_.max_insertion_step_mm, s_.max_insertion_step_mm) : dx[a];
    auto tighten = [&](double l, double h, Bound by) {
      if (l > lo[k]) {
        lo[k] = l;
        lo_by[k] = by;
      }
      if (h < hi[k]) {
        hi[k] = h;
        hi_by[k] = by;
      }
    };
    if (a == 0) {
      lo[k] = -s_.max_insertion_step_mm;
      hi[k] = s_.max_insertion_step_mm;
      lo_by[k] = hi_by[k] = kStepBound;
      continue;
    }
    lo[k] = -s_.lateral_limit_mm - u[a];
    hi[k] = s_.lateral_limit_mm - u[a];
    lo_by[k] = hi_by[k] = kWorkspace;
    const double budget = a == 1 ? s_.base_budget_mm : s_.template_budget_mm;
    if (budget > 0.0) tighten(u0[a] - budget - u[a], u0[a] + budget - u[a], kBudget);
    if (with_stretch) tighten(-s_.stretch_trust_region_mm, s_.stretch_trust_region_mm, kTrust);
    if (lo[k] > hi[k]) {
      out.infeasible = true;
      out.infeasible_reason = "an input is already outside its workspace or budget";
      return out;
    }
  }
  qp.f = -(qp.h * ref);
  if (with_stretch && !in.stretch) {
    out.infeasible = true;
    out.infeasible_reason = "the minimum stretch needs the model's stretch prediction";
    return out;
  }
  const int rows_qp = 2 * n + (with_stretch ? 1 : 0);
  qp.a = SmallQp::RowMatrix::Zero(rows_qp, n);
  qp.b.resize(rows_qp);
  for (int k = 0; k < n; ++k) {
    qp.a(2 * k, k) = 1.0;
    qp.b[2 * k] = hi[k];
    qp.a(2 * k + 1, k) = -1.0;
    qp.b[2 * k + 1] = -lo[k];
  }
  SmallQp::Vector g(n), x0(n);
  for (int k = 0; k < n; ++k) x0[k] = std::clamp(0.0, lo[k], hi[k]);
  if (with_stretch) {
    // λ + ∇λ·Δx ≥ λ_req  ⇔  −∇λ·Δx ≤ λ − λ_req, with λ_req = min(L, λ): where the tissue is
    // already past the limit (model error, or the first step into tissue, whose gradient is
    // 0 before any tissue is loaded), the step may not compress it further.
    for (int k = 0; k < n; ++k) g[k] = cols[k] == kBevelAxis ? 0.0 : in.stretch->gradient[cols[k]];
    qp.a.row(2 * n) = -g.transpose();
    const double required = std::min(s_.min_stretch, in.stretch->min_stretch);
    const double slack = in.stretch->min_stretch - required;
    qp.b[2 * n] = slack;
    if (g.dot(x0) < -slack) {
      // x0 = 0 clamped into the box moved λ down: start where the box raises it most.
      SmallQp::Vector best(n);
      for (int k = 0; k < n; ++k) best[k] = g[k] > 0.0 ? hi[k] : lo[k];
      const double reach = g.dot(best - x0);
      if (g.dot(best) < -slack || reach <= 0.0) {
        out.infeasible = true;
        out.infeasible_reason =
            "no step within the bounds keeps the predicted tissue stretch at its minimum";
        out.predicted_stretch = in.stretch->min_stretch + g.dot(best);
        return out;
      }
      x0 += std::min(1.0, (-slack - g.dot(x0)) / reach) * (best - x0);
    }
  }
  // The unconstrained step where it is feasible (the QP's minimum then; exact and cheap).
  bool ref_feasible = true;
  for (int r = 0; r < rows_qp; ++r) ref_feasible = ref_feasible && qp.a.row(r).dot(ref) <= qp.b[r];
  const SmallQpResult sol = ref_feasible ? SmallQpResult{ref, {}, SmallQp::RowVector::Zero(rows_qp), 0, true}
                                         : solveSmallQp(qp, x0);
  if (!sol.converged) {
    out.infeasible = true;
    out.infeasible_reason = "the constrained step did not converge";
    return out;
  }
  dx.setZero();
  constexpr double kActiveTol = 1e-9;
  auto report = [&](int axis, Bound by) {
    switch (by) {
      case kStepBound: out.insertion_clipped = true; break;
      case kWorkspace: out.lateral_limited = true; break;
      case kBudget: (axis == 1 ? out.base_budget_active : out.template_budget_active) = true; break;
      case kTrust: out.regulated = true; break;
      case kBevelRange: break;  // bevel_limited says whether the resolved F left [0, 1]
    }
  };
  for (int k = 0; k < n; ++k) {
    if (cols[k] == kBevelAxis) {
      out.bevel = std::clamp(sol.x[k], 0.0, 1.0);
    } else {
      dx[cols[k]] = (u[cols[k]] + sol.x[k]) - u[cols[k]];  // as the square law
    }
    if (sol.active[2 * k] || hi[k] - sol.x[k] <= kActiveTol) report(cols[k], hi_by[k]);
    if (sol.active[2 * k + 1] || sol.x[k] - lo[k] <= kActiveTol) report(cols[k], lo_by[k]);
  }
  if (with_stretch) {
    out.predicted_stretch = in.stretch->min_stretch + g.dot(sol.x);
    out.stretch_active = sol.active[2 * n] || in.stretch->min_stretch < s_.min_stretch ||
                         out.predicted_stretch - s_.min_stretch <= kActiveTol;
  } else if (in.stretch) {
    out.predicted_stretch = in.stretch->min_stretch + in.stretch->gradient.dot(dx);
  }
  out.dx_applied = dx;
  const bool bound = out.base_budget_active || out.template_budget_active || out.stretch_active;
  const double demanded = (jw * ref).norm();
  if (bound && demanded > 0.0 && (jw * sol.x).norm() < kStallFraction * demanded) {
    out.infeasible = true;
    out.infeasible_reason = "the constraints hold the tip away from the target";
  }
  return out;
}

VectorUpTo4 ResolvedRateLaw::resolve(const JacobianMxN& j, const VectorUpTo3& v,
                                     double& condition, bool& damped) const {
  return pseudoInverseStep(j, v, s_.condition_bound, condition, damped);
}

LawStep ResolvedRateLaw::step(const Eigen::Matrix3d& j, const Eigen::Vector3d& error,
                              const Inputs& u) const {
  LawStep out;
  // Resolved rate: Δx = −J⁺·Kp·(y − y_d).
  const Eigen::Vector3d v = s_.kp.cwiseProduct(error);
  out.dx_raw = pseudoInverseStep(j, v, s_.condition_bound, out.condition, out.damped);
  Eigen::Vector3d dx = out.dx_raw;
  regulateLateral(s_, dx, out);
  boundStep(s_, AxisMask{true, true, true}, u, dx, out);
  return out;
}

LawStep StraightInsertionLaw::step(const LawInput& in) const {
  LawStep out;
  const double remaining = in.goal_base_x_mm - in.inputs[0];
  out.dx_raw = Eigen::Vector3d(remaining, 0.0, 0.0);
  out.dx_applied = out.dx_raw;
  if (std::abs(remaining) > step_mm_) {
    out.dx_applied[0] = std::copysign(step_mm_, remaining);
    out.insertion_clipped = true;
  }
  out.condition = 1.0;
  return out;
}

bool StraightInsertionLaw::done(const LawInput& in) const {
  return std::abs(in.goal_base_x_mm - in.inputs[0]) <= 1e-9;
}

ExternalLaw::ExternalLaw(const ControllerSettings& s) : s_(s) {
  if (s.min_stretch > 0.0) {
    throw std::invalid_argument(
        "min_stretch: the built-in law's constraint; a controller of its own gets the stretch "
        "in its record and the run's safety stop (safety_min_stretch)");
  }
  if (selectsBevel(s.inputs)) {
    throw std::invalid_argument(
        "controller.inputs: a controller of its own moves insert, base and template; the bevel "
        "input is the built-in law's (its column and turned fraction are not passed to it)");
  }
  inputs_ = lawInputs(s);
}

LawStep ExternalLaw::step(const LawInput& in) const {
  LawStep out;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(in.jacobian);
  const Eigen::Vector3d sigma = svd.singularValues();
  out.condition = sigma[2] > 0.0 ? sigma[0] / sigma[2] : std::numeric_limits<double>::infinity();
  Eigen::Vector3d dx = Eigen::Vector3d::Zero();
  if (!propose(in, dx, out.failure)) {
    if (out.failure.empty()) out.failure = "the controller gave no move";
    return out;
  }
  for (int a = 0; a < 3; ++a) {
    if (!inputs_[a]) dx[a] = 0.0;
  }
  out.dx_raw = dx;
  regulateLateral(s_, dx, out);
  // The budgets as a box around the start, before the workspace and insertion bounds.
  const Inputs& u = in.inputs;
  for (int a = 1; a < 3; ++a) {
    const double budget = a == 1 ? s_.base_budget_mm : s_.template_budget_mm;
    if (budget <= 0.0 || !inputs_[a]) continue;
    const double lo = in.start_inputs[a] - budget, hi = in.start_inputs[a] + budget;
    const double target = u[a] + dx[a];
    const double clamped = std::clamp(target, std::min(lo, u[a]), std::max(hi, u[a]));
    if (clamped != target) {
      dx[a] = clamped - u[a];
      (a == 1 ? out.base_budget_active : out.template_budget_active) = true;
    }
  }
  boundStep(s_, inputs_, u, dx, out);
  if (in.stretch) out.predicted_stretch = in.stretch->min_stretch + in.stretch->gradient.dot(out.dx_applied);
  return out;
}

}  // namespace needlelab
