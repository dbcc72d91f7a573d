#include "control/predictive_law.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/estimators/predictive.h"
#include "control/plan.h"

namespace needlelab {

namespace {

/// Weight of ‖z‖², relative to H's largest diagonal entry, that keeps the QP strictly convex
/// where the tip does not depend on a move (past the terminal step of point stabilisation,
/// with zero move and rate weights): negligible against the other terms, whose curvature
/// spans several decades (the slope's J entries are ~1e-2, its weight 0.1).
constexpr double kRegularisation = 1e-12;

/// Point stabilisation weighs the tip only at the terminal step (and its depth at each), so
/// its cost alone leaves the split of the lateral moves over the horizon undetermined: the
/// rate weight is at least this there, which keeps H's condition near 1e6.
constexpr double kPointMinRateWeight = 1e-6;

/// A bound of the predictive plan is reported as binding when the plan is within this of it.
constexpr double kActiveTol = 1e-9;

/// The weight of each move's bevel fraction F_k² (issue 28): F costs no tissue compression,
/// but without a weight the split of the turns over the horizon is undetermined where only
/// the terminal tip counts; as small as the point task's least rate weight, so that the plan
/// turns no more than the tip needs and nothing else.
constexpr double kBevelWeight = kPointMinRateWeight;

int rowCount(const ControllerSettings& s, const AxisMask& inputs, bool bevel, int steps) {
  int rows = bevel ? 2 * steps : 0;
  for (int a = 0; a < 3; ++a) rows += inputs[a] ? 2 * steps : 0;
  return rows + (s.min_stretch > 0.0 ? steps : 0);
}

}  // namespace

PredictiveLaw::PredictiveLaw(const ControllerSettings& s)
    : s_(s), steps_(PredictiveEstimator::horizonSteps(s)), bevel_(selectsBevel(s.inputs)) {
  inputs_ = lawInputs(s);
  outputs_ = lawOutputs(s);
  n_in_ = 0;
  for (int a = 0; a < 3; ++a) {
    if (inputs_[a]) cols_[n_in_++] = a;
  }
  n_var_ = n_in_ + (bevel_ ? 1 : 0);
  const int n = steps_ * n_var_;
  qp_ = DenseQp(n, rowCount(s, inputs_, bevel_, steps_));
  phi_ = Eigen::MatrixXd::Zero(3, n);
  row_ = Eigen::VectorXd::Zero(n);
  z0_ = Eigen::VectorXd::Zero(n);
}

LawStep PredictiveLaw::step(const LawInput& in) const {
  LawStep out;
  if (!in.horizon || !in.tip || !in.horizon->plan || in.horizon->steps != steps_) {
    out.infeasible = true;
    out.infeasible_reason = "the predictive law needs its model's horizon";
    return out;
  }
  if (bevel_ && !in.bevel_column) {
    out.infeasible = true;
    out.infeasible_reason = "the predictive law needs the bevel's column";
    return out;
  }
  const HorizonPrediction& hp = *in.horizon;
  const TargetPlan& plan = *hp.plan;
  const TipState& y0 = *in.tip;
  const Inputs& u = in.inputs;
  const Inputs& u0 = in.start_inputs;
  const int steps = steps_, n = n_var_, vars = steps * n_var_;
  const int nb = n_in_;  // the bevel's decision within a move (with bevel_)
  const Eigen::Vector3d no_column = Eigen::Vector3d::Zero();
  const Eigen::Vector3d& b = bevel_ ? *in.bevel_column : no_column;
  const bool path = hp.task == Task::kPathFollowing;
  const Eigen::Vector3d w = s_.output_weights.isZero() ? s_.kp : s_.output_weights;
  const Eigen::Vector3d keep = Eigen::Vector3d::Ones() - s_.kp;  // (I − Kp) per step

  // The cost: ½zᵀHz + fᵀz from terms w·(φ·z + c)², φ in row_.
  DenseQp& qp = qp_;
  qp.h.setZero();
  qp.f.setZero();
  phi_.setZero();
  auto add = [&](double weight, double c) {
    if (weight <= 0.0) return;
    qp.h.selfadjointView<Eigen::Lower>().rankUpdate(row_, weight);
    qp.f += (weight * c) * row_;
  };
  Eigen::Vector3d decay = Eigen::Vector3d::Ones();
  for (int k = 0; k < steps; ++k) {
    const std::size_t ks = static_cast<std::size_t>(k);
    // Move k's deviation acts through J_k on every tip from k + 1 on.
    for (int c = 0; c < n_in_; ++c) phi_.col(k * n + c) = hp.jacobian[ks].col(cols_[c]);
    if (bevel_) {
      // A turned move k bends the tip by b, which then goes on along the slope it changed.
      phi_.col(k * n + nb) = b;
      for (int i = 0; i < k; ++i) {
        const double along = hp.tip[ks + 1][0] - hp.tip[static_cast<std::size_t>(i) + 1][0];
        phi_(1, i * n + nb) = b[1] + b[2] * along;
      }
    }
    decay = decay.cwiseProduct(keep);
    const TipState base = y0 + (hp.tip[ks + 1] - hp.tip[0]);
    if (path) {
      const TipState wd = desiredTip(plan, true, in.step + k);
      const TipState r = wd + decay.cwiseProduct(y0 - wd);
      for (int i = 0; i < 3; ++i) {
        if (!outputs_[i]) continue;
        row_ = phi_.row(i).transpose();
        add(w[i], base[i] - r[i]);
      }
    } else {
      if (outputs_[0]) {
        row_ = phi_.row(0).transpose();
        add(w[0], base[0] - (plan.goal[0] + decay[0] * (y0[0] - plan.goal[0])));
      }
      if (k + 1 == hp.terminal) {
        const double l = hp.tail_length_mm;
        if (outputs_[1]) {
          row_ = (phi_.row(1) + l * phi_.row(2)).transpose();
          add(w[1], base[1] + l * base[2] + hp.tail_bend_mm - plan.goal[1]);
        }
        if (outputs_[2]) {
          row_ = phi_.row(2).transpose();
          add(w[2], base[2] + hp.tail_bend_slope - plan.goal[2]);
        }
      }
    }
    if (bevel_) qp.h(k * n + nb, k * n + nb) += kBevelWeight;
    // Base and template: the offset from the start after the move, and the move itself.
    for (int c = 0; c < n_in_; ++c) {
      const int a = cols_[c];
      if (a == 0) continue;
      qp.h(k * n + c, k * n + c) += path ? s_.mpc_rate_weight : std::max(s_.mpc_rate_weight, kPointMinRateWeight);
      row_.setZero();
      for (int j = 0; j <= k; ++j) row_[j * n + c] = 1.0;
      add(s_.mpc_move_weight, u[a] - u0[a]);
    }
  }
  const double reg = kRegularisation * std::max(1.0, qp.h.diagonal().maxCoeff());
  for (int i = 0; i < vars; ++i) {
    qp.h(i, i) += reg;
    for (int j = i + 1; j < vars; ++j) qp.h(i, j) = qp.h(j, i);
  }

  // The constraints at every step of the horizon.
  qp.a.setZero();
  z0_.setZero();
  int r = 0;
  bool budget_bound[3][2] = {{false, false}, {false, false}, {false, false}};  // [axis][hi, lo]
  int first_row[3] = {0, 0, 0};
  for (int c = 0; c < n_in_; ++c) {
    const int a = cols_[c];
    first_row[c] = r;
    if (a == 0) {
      for (int k = 0; k < steps; ++k) {
        const double d = hp.insertion[static_cast<std::size_t>(k)];
        qp.a(r, k * n + c) = 1.0;
        qp.b[r++] = s_.max_insertion_step_mm - d;
        qp.a(r, k * n + c) = -1.0;
        qp.b[r++] = s_.max_insertion_step_mm + d;
      }
      continue;
    }
    double lo = -s_.lateral_limit_mm, hi = s_.lateral_limit_mm;
    const double budget = a == 1 ? s_.base_budget_mm : s_.template_budget_mm;
    if (budget > 0.0) {
      if (u0[a] + budget < hi) {
        hi = u0[a] + budget;
        budget_bound[a][0] = true;
      }
      if (u0[a] - budget > lo) {
        lo = u0[a] - budget;
        budget_bound[a][1] = true;
      }
    }
    if (lo > hi) {
      out.infeasible = true;
      out.infeasible_reason = "an input's workspace and budget do not overlap";
      return out;
    }
    // The start of the plan: the nominal one, but for an input outside its interval (a
    // budget set after it moved), which the first move brings back to the nearest end.
    z0_[c] = std::clamp(u[a], lo, hi) - u[a];
    for (int k = 0; k < steps; ++k) {
      for (int j = 0; j <= k; ++j) {
        qp.a(r, j * n + c) = 1.0;
        qp.a(r + 1, j * n + c) = -1.0;
      }
      qp.b[r++] = std::max(z0_[c], hi - u[a]);
      qp.b[r++] = std::max(-z0_[c], u[a] - lo);
    }
  }
  // The bevel's fraction of each move lies in [0, 1]; the nominal plan turns nothing.
  const int bevel_row = r;
  if (bevel_) {
    for (int k = 0; k < steps; ++k) {
      qp.a(r, k * n + nb) = 1.0;
      qp.b[r++] = 1.0;
      qp.a(r, k * n + nb) = -1.0;
      qp.b[r++] = 0.0;
    }
  }
  const int stretch_row = r;
  const bool with_stretch = s_.min_stretch > 0.0;
  if (with_stretch) {
    // λ̄_k + ∇λ_k·(u_k − ū_k) ≥ min(L, λ̄_k): where the model's tissue is already past the
    // limit, the plan may not compress it further.
    for (int k = 1; k <= steps; ++k) {
      const StretchSensitivity& st = hp.stretch[static_cast<std::size_t>(k)];
      for (int j = 0; j < k; ++j) {
        for (int c = 0; c < n_in_; ++c) qp.a(r, j * n + c) = -st.gradient[cols_[c]];
      }
      // The start (nominal, or inputs brought back into their intervals) is feasible:
      // where it compresses further, it is the limit.
      qp.b[r] = std::max(st.min_stretch - std::min(s_.min_stretch, st.min_stretch),
                         qp.a.row(r).dot(z0_));
      ++r;
    }
  }
  if (!qp.solve(z0_)) {
    out.infeasible = true;
    out.infeasible_reason = "the predictive plan did not converge";
    return out;
  }
  const Eigen::VectorXd& z = qp.x();

  // The first move, and what bound the plan.
  if (bevel_) {
    out.bevel_raw = z[nb];
    out.bevel = std::clamp(z[nb], 0.0, 1.0);  // the solver's rounding at the bounds
    out.bevel_limited = qp.active(bevel_row) || qp.active(bevel_row + 1);
  }
  for (int c = 0; c < n_in_; ++c) {
    const int a = cols_[c];
    const double nominal = a == 0 ? hp.insertion[0] : 0.0;
    out.dx_applied[a] = (u[a] + (nominal + z[c])) - u[a];  // the move the inputs make
    if (a == 0) {
      out.insertion_clipped = qp.active(first_row[c]) || qp.active(first_row[c] + 1) ||
                              std::abs(out.dx_applied[0]) >= s_.max_insertion_step_mm - kActiveTol;
      continue;
    }
    for (int k = 0; k < steps; ++k) {
      for (int side = 0; side < 2; ++side) {
        if (!qp.active(first_row[c] + 2 * k + side)) continue;
        if (budget_bound[a][side]) {
          (a == 1 ? out.base_budget_active : out.template_budget_active) = true;
        } else {
          out.lateral_limited = true;
        }
      }
    }
  }
  out.dx_raw = out.dx_applied;
  if (with_stretch) {
    for (int k = 0; k < steps; ++k) out.stretch_active = out.stretch_active || qp.active(stretch_row + k);
    const StretchSensitivity& st = hp.stretch[1];
    out.predicted_stretch = st.min_stretch;
    for (int c = 0; c < n_in_; ++c) out.predicted_stretch += st.gradient[cols_[c]] * z[c];
  }
  JacobianMxN js(3, n);
  for (int c = 0; c < n_in_; ++c) js.col(c) = hp.jacobian[0].col(cols_[c]);
  if (bevel_) js.col(nb) = b;
  const Eigen::JacobiSVD<JacobianMxN> svd(js);
  const auto& sigma = svd.singularValues();
  out.condition = sigma[sigma.size() - 1] > 0.0 ? sigma[0] / sigma[sigma.size() - 1]
                                                : std::numeric_limits<double>::infinity();

  // The planned tip trajectory: φ holds, after the loop, every move's effect on the last tip;
  // the bevel's part grows along the horizon and is summed tip by tip.
  out.predicted.count = steps;
  TipState dev = TipState::Zero();
  for (int k = 0; k < steps; ++k) {
    const std::size_t ks = static_cast<std::size_t>(k);
    for (int c = 0; c < n_in_; ++c) dev += hp.jacobian[ks].col(cols_[c]) * z[k * n + c];
    TipState turned = TipState::Zero();
    if (bevel_) {
      for (int i = 0; i <= k; ++i) {
        const double along = hp.tip[ks + 1][0] - hp.tip[static_cast<std::size_t>(i) + 1][0];
        turned += z[i * n + nb] * TipState(b[0], b[1] + b[2] * along, b[2]);
      }
    }
    out.predicted.tips[ks] = y0 + (hp.tip[ks + 1] - hp.tip[0]) + dev + turned;
  }
  return out;
}

}  // namespace needlelab
