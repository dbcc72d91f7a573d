#pragma once

#include <Eigen/Core>
#include <bitset>

namespace needlelab {

/// A convex quadratic programme in at most 4 variables with at most kMaxRows inequalities:
///   minimise ½·xᵀ·H·x + fᵀ·x   subject to   A·x ≤ b,
/// H symmetric positive definite. The size of one resolved-rate step (one variable per
/// controlled input); every matrix lives on the stack.
struct SmallQp {
  static constexpr int kMaxVars = 4;   ///< insert, base, template and the bevel.
  static constexpr int kMaxRows = 10;  ///< Two bounds per variable and the stretch.
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxVars>;
  using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

  Matrix h;
  Vector f;
  RowMatrix a;  ///< One row per inequality.
  RowVector b;
};

struct SmallQpResult {
  SmallQp::Vector x;
  std::bitset<SmallQp::kMaxRows> active;  ///< The constraints binding at x (the working set).
  SmallQp::RowVector multipliers;         ///< μ ≥ 0 of the active rows, 0 elsewhere.
  int iterations = 0;
  bool converged = false;  ///< False only if the iteration limit was reached.
};

/// Primal active-set method (Nocedal & Wright, Numerical Optimization, 2nd ed., Alg. 16.3)
/// from a feasible start x0 (A·x0 ≤ b within `tolerance`): each iteration solves the
/// equality-constrained problem of the working set through its KKT system, then either
/// steps to the nearest blocking constraint (added to the set) or, at a stationary point,
/// drops the constraint of the most negative multiplier. Constraints added by blocking stay
/// linearly independent of the set, so the KKT matrix stays regular.
[[nodiscard]] SmallQpResult solveSmallQp(const SmallQp& qp, const SmallQp::Vector& x0,
                                         double tolerance = 1e-12, int max_iterations = 50);

/// ½·xᵀ·H·x + fᵀ·x.
[[nodiscard]] double smallQpObjective(const SmallQp& qp, const SmallQp::Vector& x);

}  // namespace needlelab
