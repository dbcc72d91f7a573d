#pragma once

#include <Eigen/Core>

namespace needlelab {

/// Symmetric positive-definite band matrix with in-place factorisation A = L·D·Lᵀ.
///
/// Lower band storage: entry A(i, j) with 0 <= i − j <= kd is held at band_(i − j, j).
/// Factorisation costs O(n·kd²) and allocates nothing once sized; for the beam system
/// (kd = 3) that is a few thousand flops for 170 elements, against O(n³) for a dense solve.
///
/// `first` (multiply, factorize, the solves, assign): the operation is on the trailing
/// principal block of rows and columns [first, n) alone, as if the leading ones did not exist
/// (their couplings to the block are ignored); vectors keep their full length and index, their
/// leading entries untouched. The needle's Newton solves a condensed system there (NeedleModel).
class BandedSpdMatrix {
 public:
  BandedSpdMatrix() = default;
  BandedSpdMatrix(int n, int kd) { resize(n, kd); }

  /// Sizes the matrix and sets it to zero.
  void resize(int n, int kd);
  void setZero() { band_.setZero(); factored_ = false; }

  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] int bandwidth() const { return kd_; }

  /// Adds v to A(i, j) (and so to A(j, i)); requires 0 <= i − j <= kd.
  void addLower(int i, int j, double v) { band_(i - j, j) += v; }
  /// A(i, j) itself, for assembly; requires 0 <= i − j <= kd.
  [[nodiscard]] double& lower(int i, int j) { return band_(i - j, j); }
  /// A(i, j) for |i − j| <= kd (0 outside the band).
  [[nodiscard]] double coeff(int i, int j) const;

  /// Replaces row and column i by those of the identity (an eliminated degree of freedom).
  void setIdentityRowCol(int i);

  /// Copies the values (not the factorisation flag) of another matrix of the same shape:
  /// its columns from `first` on.
  void assign(const BandedSpdMatrix& other, int first = 0);

  /// y = A·x for the (unfactored) matrix.
  void multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                int first = 0) const;

  /// Factorises in place (LDLᵀ, no pivoting). Returns false, leaving the matrix unusable, if
  /// A is not numerically positive definite (a pivot d_j <= 0). Leading columns bit-equal to
  /// those of the matrix this object last factorised keep their factor (the factorisation
  /// resumes after them: the same bits as from scratch, in less time); that needs the same
  /// `first` as last time.
  [[nodiscard]] bool factorize(int first = 0);
  /// Whether factorize() may reuse a shared prefix (default on; off: always from scratch,
  /// for tests and benchmarks that compare the two).
  void setPrefixReuse(bool on) { prefix_reuse_ = on; }

  /// Solves A·x = b in place (b becomes x). Requires a successful factorize() with the same
  /// `first`.
  void solveInPlace(Eigen::Ref<Eigen::VectorXd> b, int first = 0) const;
  /// The same for two right-hand sides at once (exactly as two calls, in less time).
  void solveInPlace(Eigen::Ref<Eigen::VectorXd> b, Eigen::Ref<Eigen::VectorXd> c, int first = 0) const;

  /// Dense copy, for tests and debugging only.
  [[nodiscard]] Eigen::MatrixXd toDense() const;

 private:
  int n_ = 0;
  int kd_ = 0;
  Eigen::MatrixXd band_;  // (kd + 1) × n
  bool factored_ = false;
  // The last successful factorisation: its matrix, its factor, and each column as the
  // kernel met it (what resuming after a shared prefix needs); `reusable_` while they agree.
  Eigen::MatrixXd prefix_input_, prefix_factor_, pivots_;
  bool reusable_ = false;
  int reusable_first_ = 0;  // the `first` of that factorisation
  int factored_first_ = 0;  // the `first` of the factor held (checked by the solves)
  bool prefix_reuse_ = true;
};

}  // namespace needlelab
