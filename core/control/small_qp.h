#pragma once

#include <Eigen/Core>
#include <bitset>
#include <vector>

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

/// The same primal active-set method for the predictive controller's QP of a whole horizon
/// (tens of variables, up to a few hundred inequalities): minimise ½·xᵀ·H·x + fᵀ·x subject
/// to A·x ≤ b, H symmetric positive definite. Its storage is sized once, for n variables and
/// m rows (the horizon's, fixed for a run), and solve() allocates nothing.
///
/// Sizes differ from SmallQp's by an order of magnitude, so the equality-constrained step of
/// each iteration is solved in the range space of H instead of through a full KKT
/// factorisation: with H = L·Lᵀ factored once per solve and V = L⁻¹·A_Wᵀ (one column per
/// working row, computed when the row enters),
///   (VᵀV)·μ = −Vᵀ·L⁻¹·g,   p = −L⁻ᵀ·(L⁻¹·g + V·μ),
/// which costs O(n²) per iteration plus O(k²·n) for the k × k Schur complement VᵀV.
class DenseQp {
 public:
  DenseQp() = default;
  DenseQp(int variables, int rows);

  [[nodiscard]] int variables() const { return n_; }
  [[nodiscard]] int rows() const { return m_; }

  Eigen::MatrixXd h;  ///< n × n.
  Eigen::VectorXd f;  ///< n.
  Eigen::MatrixXd a;  ///< m × n, one row per inequality.
  Eigen::VectorXd b;  ///< m.

  /// From a feasible x0 (A·x0 ≤ b within `tolerance`); the solution in x(). False if H is
  /// not positive definite or the iteration limit was reached.
  bool solve(const Eigen::VectorXd& x0, double tolerance = 1e-10, int max_iterations = 400);

  [[nodiscard]] const Eigen::VectorXd& x() const { return x_; }
  /// Whether row r binds at the solution (is in the final working set).
  [[nodiscard]] bool active(int r) const { return in_set_[static_cast<std::size_t>(r)] != 0; }
  [[nodiscard]] double objective() const { return 0.5 * x_.dot(h * x_) + f.dot(x_); }
  [[nodiscard]] int iterations() const { return iterations_; }

 private:
  /// Cholesky of the top-left k × k of schur_ into itself; false if not positive definite.
  bool factorSchur(int k);

  int n_ = 0, m_ = 0, iterations_ = 0;
  Eigen::MatrixXd l_;      ///< Cholesky factor of h (lower).
  Eigen::MatrixXd v_;      ///< n × n: the working rows' L⁻¹·aᵀ.
  Eigen::MatrixXd schur_;  ///< n × n: VᵀV, then its Cholesky factor.
  Eigen::VectorXd x_, g_, gt_, p_, mu_, rhs_;
  std::vector<int> set_;         ///< The working set, at most n rows.
  std::vector<char> in_set_;     ///< Per row.
};

}  // namespace needlelab
