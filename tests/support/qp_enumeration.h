#pragma once

// The reference the QP solvers' tests compare against: every active set tried (KKT system
// solved, primal and dual feasibility checked), the best objective kept. Exponential in the
// number of rows: for small test problems only.

#include <Eigen/Dense>
#include <limits>
#include <vector>

namespace needlelab::testing {

/// The minimiser of ½xᵀhx + fᵀx subject to a·x ≤ b by enumeration (empty if none is
/// feasible); `best_objective` is its objective. Qp has members h, f, a, b (SmallQp, DenseQp).
template <class Qp>
Eigen::VectorXd enumerateActiveSets(const Qp& qp, double& best_objective) {
  const int n = static_cast<int>(qp.h.rows());
  const int m = static_cast<int>(qp.a.rows());
  best_objective = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best;
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> set;
    for (int r = 0; r < m; ++r) {
      if (mask & (1 << r)) set.push_back(r);
    }
    const int k = static_cast<int>(set.size());
    if (k > n) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k);
    kkt.topLeftCorner(n, n) = qp.h;
    rhs.head(n) = -qp.f;
    for (int i = 0; i < k; ++i) {
      kkt.block(n + i, 0, 1, n) = qp.a.row(set[i]);
      kkt.block(0, n + i, n, 1) = qp.a.row(set[i]).transpose();
      rhs[n + i] = qp.b[set[i]];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = true;
    for (int r = 0; r < m; ++r) ok = ok && qp.a.row(r).dot(x) <= qp.b[r] + 1e-9;
    for (int i = 0; i < k; ++i) ok = ok && sol[n + i] >= -1e-9;
    if (!ok) continue;
    const double obj = 0.5 * x.dot(qp.h * x) + qp.f.dot(x);
    if (obj < best_objective) {
      best_objective = obj;
      best = x;
    }
  }
  return best;
}

}  // namespace needlelab::testing
