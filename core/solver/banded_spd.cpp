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

void BandedSpdMatrix::multiply(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> y) const {
  assert(!factored_);
  y.setZero();
  for (int j = 0; j < n_; ++j) {
    y[j] += band_(0, j) * x[j];
    const int kmax = std::min(kd_, n_ - 1 - j);
    for (int k = 1; k <= kmax; ++k) {
      const double a = band_(k, j);
      y[j + k] += a * x[j];
      y[j] += a * x[j + k];
    }
  }
}

bool BandedSpdMatrix::factorize() {
  // Column-by-column Cholesky restricted to the band: L(i,j) = (A(i,j) − Σ L(i,k)L(j,k)) / L(j,j).
  for (int j = 0; j < n_; ++j) {
    const int k0 = std::max(0, j - kd_);
    double d = band_(0, j);
    for (int k = k0; k < j; ++k) d -= band_(j - k, k) * band_(j - k, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    band_(0, j) = ljj;
    const int imax = std::min(n_ - 1, j + kd_);
    for (int i = j + 1; i <= imax; ++i) {
      double s = band_(i - j, j);
      for (int k = std::max(0, i - kd_); k < j; ++k) s -= band_(i - k, k) * band_(j - k, k);
      band_(i - j, j) = s / ljj;
    }
  }
  factored_ = true;
  return true;
}

void BandedSpdMatrix::solveInPlace(Eigen::Ref<Eigen::VectorXd> b) const {
  assert(factored_);
  // Forward substitution L·z = b.
  for (int j = 0; j < n_; ++j) {
    b[j] /= band_(0, j);
    const int kmax = std::min(kd_, n_ - 1 - j);
    for (int k = 1; k <= kmax; ++k) b[j + k] -= band_(k, j) * b[j];
  }
  // Back substitution Lᵀ·x = z.
  for (int j = n_ - 1; j >= 0; --j) {
    const int kmax = std::min(kd_, n_ - 1 - j);
    double s = b[j];
    for (int k = 1; k <= kmax; ++k) s -= band_(k, j) * b[j + k];
    b[j] = s / band_(0, j);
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
