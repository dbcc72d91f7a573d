#include "solver/banded_spd.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace needlelab {

void BandedSpdMatrix::resize(int n, int kd) {
  n_ = n;
  kd_ = kd;
  band_.setZero(kd + 1, n);
  factored_ = false;
  // Sized here, so that factorize() allocates nothing.
  prefix_input_.resize(kd + 1, n);
  prefix_factor_.resize(kd + 1, n);
  pivots_.resize(kd + 1, n);
  reusable_ = false;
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

// Bandwidth 3 with the four entries of y that column j adds to in registers; each y[i]
// receives the same products in the same order as in the generic kernel (bit for bit).
template <>
void multiplyKernel<3>(const double* a, int n, int, const double* x, double* y) {
  if (n < 4) {
    multiplyKernel<0>(a, n, 3, x, y);
    return;
  }
  // y0..y3 = y[j], y[j+1], y[j+2], y[j+3] with the contributions of the columns before j.
  double y0 = 0.0, y1 = 0.0, y2 = 0.0, y3 = 0.0;
  int j = 0;
  for (; j + 3 < n; ++j) {
    const double* col = a + 4 * j;
    const double xj = x[j];
    y0 += col[0] * xj;
    y1 += col[1] * xj;
    y0 += col[1] * x[j + 1];
    y2 += col[2] * xj;
    y0 += col[2] * x[j + 2];
    y3 += col[3] * xj;
    y0 += col[3] * x[j + 3];
    y[j] = y0;
    y0 = y1;
    y1 = y2;
    y2 = y3;
    y3 = 0.0;
  }
  // The last three columns.
  for (; j < n; ++j) {
    const double* col = a + 4 * j;
    const double xj = x[j];
    y0 += col[0] * xj;
    if (j + 1 < n) {
      y1 += col[1] * xj;
      y0 += col[1] * x[j + 1];
    }
    if (j + 2 < n) {
      y2 += col[2] * xj;
      y0 += col[2] * x[j + 2];
    }
    y[j] = y0;
    y0 = y1;
    y1 = y2;
    y2 = 0.0;
  }
}

// Right-looking LDLᵀ, A = L·D·Lᵀ with L unit lower: for each column j, d_j = A(j,j),
// L(j+p, j) = A(j+p, j)/d_j, then A(j+p, j+q) −= L(j+p, j)·A(j+q, j) on the trailing block.
// The column's diagonal slot then holds 1/d_j and the rest holds L, so solves need no
// division and the factorisation no square root (both sit on the critical latency path).
//
// `pivots` receives each column as it is when its turn comes (all updates of the columns
// before it in, not yet scaled): what a later factorisation needs to resume after a prefix
// it shares (BandedSpdMatrix::factorize).
template <int KD>
bool factorizeKernel(double* a, int n, int kd_runtime, double* pivots) {
  const int kd = KD > 0 ? KD : kd_runtime;
  const int ld = kd + 1;
  for (int j = 0; j < n; ++j) {
    double* c = a + j * ld;
    const double d = c[0];
    for (int k = 0; k < ld; ++k) pivots[j * ld + k] = c[k];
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
bool factorizeKernel<3>(double* a, int n, int, double* pivots) {
  if (n < 5) return factorizeKernel<0>(a, n, 3, pivots);
  // t(p, q) of column 0's trailing block, read from the band.
  double t11 = a[4 * 1 + 0], t21 = a[4 * 1 + 1], t31 = a[4 * 1 + 2];
  double t22 = a[4 * 2 + 0], t32 = a[4 * 2 + 1], t33 = a[4 * 3 + 0];
  double c1 = a[1], c2 = a[2], c3 = a[3];
  double d = a[0];
  int j = 0;
  for (; j + 4 < n; ++j) {
    double* c = a + 4 * j;
    double* pivot = pivots + 4 * j;
    pivot[0] = d;
    pivot[1] = c1;
    pivot[2] = c2;
    pivot[3] = c3;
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
  return factorizeKernel<0>(a + 4 * j, n - j, 3, pivots + 4 * j);
}

// Column j's updates of the trailing columns from `first` on (first − kd ≤ j < first), from
// its pivot column as factorizeKernel saw it: the same operations on the same values as the
// kernel's own (c_p·inv·c_q, inv = 1/d), so that resuming at `first` is bit for bit.
void replayUpdates(double* a, int n, int kd, const double* pivots, int first) {
  const int ld = kd + 1;
  for (int j = std::max(0, first - kd); j < first; ++j) {
    const double* c = pivots + j * ld;
    const double inv = 1.0 / c[0];
    const int m = std::min(kd, n - 1 - j);
    for (int q = first - j; q <= m; ++q) {
      double* cq = a + (j + q) * ld;
      const double aq = c[q];
      for (int p = q; p <= m; ++p) cq[p - q] -= c[p] * inv * aq;
    }
  }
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

// Two right-hand sides at once, bandwidth 3: each gets exactly solveKernel<3>'s operations;
// interleaved, the two dependency chains overlap.
void solveKernel3Twice(const double* a, int n, double* b, double* c) {
  if (n < 4) {
    solveKernel<0>(a, n, 3, b);
    solveKernel<0>(a, n, 3, c);
    return;
  }
  double w0 = b[0], w1 = b[1], w2 = b[2];
  double v0 = c[0], v1 = c[1], v2 = c[2];
  int j = 0;
  for (; j + 3 < n; ++j) {
    const double* col = a + 4 * j;
    const double bj = w0, cj = v0;
    w0 = w1 - col[1] * bj;
    v0 = v1 - col[1] * cj;
    w1 = w2 - col[2] * bj;
    v1 = v2 - col[2] * cj;
    w2 = b[j + 3] - col[3] * bj;
    v2 = c[j + 3] - col[3] * cj;
    b[j] = bj * col[0];
    c[j] = cj * col[0];
  }
  {
    const double* col = a + 4 * j;
    double bj = w0, cj = v0;
    w0 = w1 - col[1] * bj;
    v0 = v1 - col[1] * cj;
    w1 = w2 - col[2] * bj;
    v1 = v2 - col[2] * cj;
    b[j] = bj * col[0];
    c[j] = cj * col[0];
    ++j;
    col = a + 4 * j;
    bj = w0;
    cj = v0;
    w0 = w1 - col[1] * bj;
    v0 = v1 - col[1] * cj;
    b[j] = bj * col[0];
    c[j] = cj * col[0];
    ++j;
    col = a + 4 * j;
    b[j] = w0 * col[0];
    c[j] = v0 * col[0];
  }
  // Back substitution, as in solveKernel<3>.
  const double* last2 = a + 4 * (n - 2);
  const double* last3 = a + 4 * (n - 3);
  double bx2 = b[n - 1], cx2 = c[n - 1];
  double bx1 = b[n - 2] - last2[1] * bx2, cx1 = c[n - 2] - last2[1] * cx2;
  b[n - 2] = bx1;
  c[n - 2] = cx1;
  double bx0 = b[n - 3] - last3[1] * bx1 - last3[2] * bx2;
  double cx0 = c[n - 3] - last3[1] * cx1 - last3[2] * cx2;
  b[n - 3] = bx0;
  c[n - 3] = cx0;
  double br1 = bx0, br2 = bx1, br3 = bx2;
  double cr1 = cx0, cr2 = cx1, cr3 = cx2;
  for (int i = n - 4; i >= 0; --i) {
    const double* col = a + 4 * i;
    const double sb = b[i] - col[1] * br1 - col[2] * br2 - col[3] * br3;
    const double sc = c[i] - col[1] * cr1 - col[2] * cr2 - col[3] * cr3;
    b[i] = sb;
    c[i] = sc;
    br3 = br2;
    br2 = br1;
    br1 = sb;
    cr3 = cr2;
    cr2 = cr1;
    cr1 = sc;
  }
}

}  // namespace

void BandedSpdMatrix::assign(const BandedSpdMatrix& other, int first) {
  assert(other.n_ == n_ && other.kd_ == kd_ && first >= 0 && first <= n_);
  band_.rightCols(n_ - first) = other.band_.rightCols(n_ - first);
  factored_ = false;
}

void BandedSpdMatrix::solveInPlace(Eigen::Ref<Eigen::VectorXd> b, Eigen::Ref<Eigen::VectorXd> c,
                                   int first) const {
  assert(factored_ && first == factored_first_);
  const double* a = band_.data() + first * (kd_ + 1);
  const int n = n_ - first;
  if (kd_ == 3) {
    solveKernel3Twice(a, n, b.data() + first, c.data() + first);
  } else {
    solveKernel<0>(a, n, kd_, b.data() + first);
    solveKernel<0>(a, n, kd_, c.data() + first);
  }
}

void BandedSpdMatrix::multiply(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> y, int first) const {
  assert(!factored_ && first >= 0 && first <= n_);
  const double* a = band_.data() + first * (kd_ + 1);
  const int n = n_ - first;
  if (kd_ == 3) {
    multiplyKernel<3>(a, n, kd_, x.data() + first, y.data() + first);
  } else {
    multiplyKernel<0>(a, n, kd_, x.data() + first, y.data() + first);
  }
}

bool BandedSpdMatrix::factorize(int base) {
  assert(base >= 0 && base <= n_);
  factored_first_ = base;
  if (n_ - base == 0) return factored_ = true;
  const int ld = kd_ + 1;
  double* a = band_.data();
  // The kernel for the beam's bandwidth, or the generic one, on columns [first, n).
  const auto factorFrom = [&](int first) {
    double* rest = a + first * ld;
    double* rest_pivots = pivots_.data() + first * ld;
    return kd_ == 3 ? factorizeKernel<3>(rest, n_ - first, kd_, rest_pivots)
                    : factorizeKernel<0>(rest, n_ - first, kd_, rest_pivots);
  };
  if (!prefix_reuse_) {
    reusable_ = false;
    return factored_ = factorFrom(base);
  }
  const std::size_t column_bytes = sizeof(double) * static_cast<std::size_t>(ld);
  // The leading columns equal to the last factorised matrix's keep their factor (the beam
  // from the base to the skin, in most of a run's solves): the factorisation resumes after
  // them, with the operations it would have done, so the factor is the same bits.
  int first = base;
  if (reusable_ && reusable_first_ == base) {
    const double* old = prefix_input_.data();
    while (first < n_ && std::memcmp(a + first * ld, old + first * ld, column_bytes) == 0) ++first;
  }
  reusable_ = false;
  const std::size_t tail = column_bytes * static_cast<std::size_t>(n_ - first);
  std::memcpy(prefix_input_.data() + first * ld, a + first * ld, tail);
  std::memcpy(a + base * ld, prefix_factor_.data() + base * ld,
              column_bytes * static_cast<std::size_t>(first - base));
  replayUpdates(a + base * ld, n_ - base, kd_, pivots_.data() + base * ld, first - base);
  factored_ = factorFrom(first);
  if (factored_) {
    std::memcpy(prefix_factor_.data() + first * ld, a + first * ld, tail);
    reusable_ = true;
    reusable_first_ = base;
  }
  return factored_;
}

void BandedSpdMatrix::solveInPlace(Eigen::Ref<Eigen::VectorXd> b, int first) const {
  assert(factored_ && first == factored_first_);
  const double* a = band_.data() + first * (kd_ + 1);
  const int n = n_ - first;
  if (kd_ == 3) {
    solveKernel<3>(a, n, kd_, b.data() + first);
  } else {
    solveKernel<0>(a, n, kd_, b.data() + first);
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
