#include "solver/banded_spd.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace needlelab {

void BandedSpdMatrix::resize(int n, int kd) {
  n_ = n;
  kd_ = kd;
  band_.setZero(kd + 1, n);
  factored_ = false;
}

double BandedSpdMatrix::coeff(int i, int j) const {
  if (i < j) std::swap(i, j);
  return i - j <= kd_ ? band_(i - j, j) : 0.0;
}

void BandedSpdMatrix::setIdentityRowCol(int i) {
  for (int k = 0; k <= kd_; ++k) {
    if (i + k < n_) band_(k, i) = 0.0;   // column i below the diagonal
    if (i - k >= 0) band_(k, i - k) = 0.0;  // row i left of the diagonal
  }
  band_(0, i) = 1.0;
}

namespace {

// Kernels on the raw lower-band storage: column j starts at a + j·(kd + 1), entry k of it is
// A(j + k, j). KD > 0 fixes the bandwidth at compile time (the beam's 3); KD = 0 reads kd.

template <int KD>
void multiplyKernel(const double* a, int n, int kd_runtime, const double* x, double* y) {
  const int kd = KD > 0 ? KD : kd_runtime;
  const int ld = kd + 1;
  for (int i = 0; i < n; ++i) y[i] = 0.0;
  for (int j = 0; j < n; ++j) {
    const double* col = a + j * ld;
    y[j] += col[0] * x[j];
    const int kmax = std::min(kd, n - 1 - j);
    for (int k = 1; k <= kmax; ++k) {
      y[j + k] += col[k] * x[j];
      y[j] += col[k] * x[j + k];
    }
  }
}

// Right-looking LDLᵀ, A = L·D·Lᵀ with L unit lower: for each column j, d_j = A(j,j),
// L(j+p, j) = A(j+p, j)/d_j, then A(j+p, j+q) −= L(j+p, j)·A(j+q, j) on the trailing block.
// The column's diagonal slot then holds 1/d_j and the rest holds L, so solves need no
// division and the factorisation no square root (both sit on the critical latency path).
template <int KD>
bool factorizeKernel(double* a, int n, int kd_runtime) {
  const int kd = KD > 0 ? KD : kd_runtime;
  const int ld = kd + 1;
  for (int j = 0; j < n; ++j) {
    double* c = a + j * ld;
    const double d = c[0];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double inv = 1.0 / d;
    c[0] = inv;
    const int m = std::min(kd, n - 1 - j);
    for (int q = 1; q <= m; ++q) {
      double* cq = a + (j + q) * ld;  // column j + q: A(j + p, j + q) sits at cq[p − q]
      const double aq = c[q];
      for (int p = q; p <= m; ++p) cq[p - q] -= c[p] * inv * aq;
    }
    for (int p = 1; p <= m; ++p) c[p] *= inv;
  }
  return true;
}

// Bandwidth 3 with the trailing entries that column j updates held in registers: the same
// operations in the same order as the generic kernel, bit for bit. With column j's entries
// c1..c3 and t_pq = A(j + p, j + q) (1 ≤ q ≤ p ≤ 3) of the trailing block: t_pq −= c_p·inv·c_q,
// then column j + 1 is (t11, t21, t31, A(j + 4, j + 1)) and the new trailing block is
// (t22, t32, t33; A(j+4, j+2), A(j+4, j+3), A(j+4, j+4)).
template <>
bool factorizeKernel<3>(double* a, int n, int) {
  if (n < 5) return factorizeKernel<0>(a, n, 3);
  // t(p, q) of column 0's trailing block, read from the band.
  double t11 = a[4 * 1 + 0], t21 = a[4 * 1 + 1], t31 = a[4 * 1 + 2];
  double t22 = a[4 * 2 + 0], t32 = a[4 * 2 + 1], t33 = a[4 * 3 + 0];
  double c1 = a[1], c2 = a[2], c3 = a[3];
  double d = a[0];
  int j = 0;
  for (; j + 4 < n; ++j) {
    double* c = a + 4 * j;
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double inv = 1.0 / d;
    c[0] = inv;
    // q = 1: p = 1, 2, 3.
    t11 -= c1 * inv * c1;
    t21 -= c2 * inv * c1;
    t31 -= c3 * inv * c1;
    // q = 2: p = 2, 3.
    t22 -= c2 * inv * c2;
    t32 -= c3 * inv * c2;
    // q = 3: p = 3.
    t33 -= c3 * inv * c3;
    c[1] = c1 * inv;
    c[2] = c2 * inv;
    c[3] = c3 * inv;
    // Column j + 1 becomes the current one; its fourth entry and the new trailing row
    // (A(j + 4, ·)) come from the band, untouched so far.
    const double* next = a + 4 * (j + 1);
    d = t11;
    c1 = t21;
    c2 = t31;
    c3 = next[3];
    t11 = t22;
    t21 = t32;
    t31 = a[4 * (j + 2) + 2];
    t22 = t33;
    t32 = a[4 * (j + 3) + 1];
    t33 = a[4 * (j + 4) + 0];
  }
  // Write the registers back for the last columns and finish them generically.
  double* c = a + 4 * j;
  c[0] = d;
  c[1] = c1;
  c[2] = c2;
  c[3] = c3;
  a[4 * (j + 1) + 0] = t11;
  a[4 * (j + 1) + 1] = t21;
  a[4 * (j + 1) + 2] = t31;
  a[4 * (j + 2) + 0] = t22;
  a[4 * (j + 2) + 1] = t32;
  a[4 * (j + 3) + 0] = t33;
  return factorizeKernel<0>(a + 4 * j, n - j, 3);
}

template <int KD>
void solveKernel(const double* a, int n, int kd_runtime, double* b) {
  const int kd = KD > 0 ? KD : kd_runtime;
  const int ld = kd + 1;
  // Forward substitution L·z = b, then z ← D⁻¹z.
  for (int j = 0; j < n; ++j) {
    const double* col = a + j * ld;
    const double bj = b[j];
    const int kmax = std::min(kd, n - 1 - j);
    for (int k = 1; k <= kmax; ++k) b[j + k] -= col[k] * bj;
    b[j] = bj * col[0];
  }
  // Back substitution Lᵀ·x = z.
  for (int j = n - 1; j >= 0; --j) {
    const double* col = a + j * ld;
    const int kmax = std::min(kd, n - 1 - j);
    double s = b[j];
    for (int k = 1; k <= kmax; ++k) s -= col[k] * b[j + k];
    b[j] = s;
  }
}

// The beam's bandwidth 3 with the pending entries in registers: the same operations in the
// same order as the generic kernel (bit for bit), without the store-to-load round trip that
// otherwise sits on every step's critical path.
template <>
void solveKernel<3>(const double* a, int n, int, double* b) {
  if (n < 4) {
    solveKernel<0>(a, n, 3, b);
    return;
  }
  // Forward: w0, w1, w2 hold b[j], b[j+1], b[j+2] with the updates of the columns before j.
  double w0 = b[0], w1 = b[1], w2 = b[2];
  int j = 0;
  for (; j + 3 < n; ++j) {
    const double* col = a + 4 * j;
    const double bj = w0;
    w0 = w1 - col[1] * bj;
    w1 = w2 - col[2] * bj;
    w2 = b[j + 3] - col[3] * bj;
    b[j] = bj * col[0];
  }
  // The last three columns (j = n − 3, n − 2, n − 1).
  {
    const double* col = a + 4 * j;
    const double bj = w0;
    w0 = w1 - col[1] * bj;
    w1 = w2 - col[2] * bj;
    b[j] = bj * col[0];
    ++j;
    col = a + 4 * j;
    const double bk = w0;
    w0 = w1 - col[1] * bk;
    b[j] = bk * col[0];
    ++j;
    col = a + 4 * j;
    b[j] = w0 * col[0];
  }
  // Back: x[j] = ((z[j] − l1·x[j+1]) − l2·x[j+2]) − l3·x[j+3], the x's in registers.
  double x1 = b[n - 1];
  double x2 = b[n - 2] - a[4 * (n - 2) + 1] * x1;
  b[n - 2] = x2;
  std::swap(x1, x2);  // x1 = x[n−2], x2 = x[n−1]
  double x3 = b[n - 3] - a[4 * (n - 3) + 1] * x1 - a[4 * (n - 3) + 2] * x2;
  b[n - 3] = x3;
  // Rotate: (x1, x2, x3) = (x[j+1], x[j+2], x[j+3]).
  double r1 = x3, r2 = x1, r3 = x2;
  for (int i = n - 4; i >= 0; --i) {
    const double* col = a + 4 * i;
    const double s = b[i] - col[1] * r1 - col[2] * r2 - col[3] * r3;
    b[i] = s;
    r3 = r2;
    r2 = r1;
    r1 = s;
  }
}

}  // namespace

void BandedSpdMatrix::multiply(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> y) const {
  assert(!factored_);
  if (kd_ == 3) {
    multiplyKernel<3>(band_.data(), n_, kd_, x.data(), y.data());
  } else {
    multiplyKernel<0>(band_.data(), n_, kd_, x.data(), y.data());
  }
}

bool BandedSpdMatrix::factorize() {
  factored_ = kd_ == 3 ? factorizeKernel<3>(band_.data(), n_, kd_)
                       : factorizeKernel<0>(band_.data(), n_, kd_);
  return factored_;
}

void BandedSpdMatrix::solveInPlace(Eigen::Ref<Eigen::VectorXd> b) const {
  assert(factored_);
  if (kd_ == 3) {
    solveKernel<3>(band_.data(), n_, kd_, b.data());
  } else {
    solveKernel<0>(band_.data(), n_, kd_, b.data());
  }
}

Eigen::MatrixXd BandedSpdMatrix::toDense() const {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_, n_);
  for (int j = 0; j < n_; ++j) {
    for (int k = 0; k <= kd_ && j + k < n_; ++k) {
      a(j + k, j) = band_(k, j);
      a(j, j + k) = band_(k, j);
    }
  }
  return a;
}

}  // namespace needlelab
