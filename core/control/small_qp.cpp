#include "control/small_qp.h"

#include <Eigen/LU>
#include <cmath>

namespace needlelab {

namespace {

constexpr int kMaxKkt = SmallQp::kMaxVars + SmallQp::kMaxVars;
using KktMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxKkt, kMaxKkt>;
using KktVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxKkt, 1>;

/// The step p and multipliers μ of   min ½pᵀHp + gᵀp  s.t.  a_i·p = 0 (i in the set):
///   [H  A_Wᵀ] [p]   [−g]
///   [A_W  0 ] [μ] = [ 0].
void equalityStep(const SmallQp& qp, const SmallQp::Vector& g, const int* set, int k,
                  SmallQp::Vector& p, KktVector& mu) {
  const int n = static_cast<int>(qp.h.rows());
  KktMatrix kkt = KktMatrix::Zero(n + k, n + k);
  KktVector rhs = KktVector::Zero(n + k);
  kkt.topLeftCorner(n, n) = qp.h;
  for (int i = 0; i < k; ++i) {
    kkt.block(n + i, 0, 1, n) = qp.a.row(set[i]);
    kkt.block(0, n + i, n, 1) = qp.a.row(set[i]).transpose();
  }
  rhs.head(n) = -g;
  const KktVector sol = kkt.fullPivLu().solve(rhs);
  p = sol.head(n);
  mu = sol.tail(k);
}

}  // namespace

double smallQpObjective(const SmallQp& qp, const SmallQp::Vector& x) {
  return 0.5 * x.dot(qp.h * x) + qp.f.dot(x);
}

SmallQpResult solveSmallQp(const SmallQp& qp, const SmallQp::Vector& x0, double tolerance,
                           int max_iterations) {
  const int n = static_cast<int>(qp.h.rows());
  const int m = static_cast<int>(qp.a.rows());
  SmallQpResult out;
  out.x = x0;
  out.multipliers = SmallQp::RowVector::Zero(m);
  int set[SmallQp::kMaxVars];
  int k = 0;
  const double scale = 1.0 + qp.h.cwiseAbs().maxCoeff();
  SmallQp::Vector p(n);
  KktVector mu;
  for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
    const SmallQp::Vector g = qp.h * out.x + qp.f;
    equalityStep(qp, g, set, k, p, mu);
    if (p.norm() <= tolerance * (1.0 + out.x.norm())) {
      // Stationary on the working set: optimal if no multiplier is negative.
      int worst = -1;
      double most_negative = -tolerance * scale;
      for (int i = 0; i < k; ++i) {
        if (mu[i] < most_negative) {
          most_negative = mu[i];
          worst = i;
        }
      }
      if (worst < 0) {
        out.converged = true;
        break;
      }
      for (int i = worst; i + 1 < k; ++i) set[i] = set[i + 1];
      --k;
      continue;
    }
    // Step along p to the first constraint outside the set that it would cross.
    double alpha = 1.0;
    int blocking = -1;
    for (int r = 0; r < m; ++r) {
      bool in_set = false;
      for (int i = 0; i < k; ++i) in_set = in_set || set[i] == r;
      if (in_set) continue;
      const double ap = qp.a.row(r).dot(p);
      if (ap <= tolerance * qp.a.row(r).norm() * p.norm()) continue;
      const double slack = std::max(0.0, qp.b[r] - qp.a.row(r).dot(out.x));
      if (slack / ap < alpha) {
        alpha = slack / ap;
        blocking = r;
      }
    }
    out.x += alpha * p;
    if (blocking >= 0 && k < n) set[k++] = blocking;
  }
  for (int i = 0; i < k; ++i) {
    out.active.set(static_cast<std::size_t>(set[i]));
    out.multipliers[set[i]] = mu.size() > i ? std::max(0.0, mu[i]) : 0.0;
  }
  return out;
}

}  // namespace needlelab
