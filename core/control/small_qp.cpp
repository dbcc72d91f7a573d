#include "control/small_qp.h"

#include <Eigen/LU>
#include <algorithm>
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

DenseQp::DenseQp(int variables, int rows)
    : h(Eigen::MatrixXd::Zero(variables, variables)),
      f(Eigen::VectorXd::Zero(variables)),
      a(Eigen::MatrixXd::Zero(rows, variables)),
      b(Eigen::VectorXd::Zero(rows)),
      n_(variables),
      m_(rows),
      l_(variables, variables),
      v_(variables, variables),
      schur_(variables, variables),
      x_(variables),
      g_(variables),
      gt_(variables),
      p_(variables),
      mu_(variables),
      rhs_(variables),
      set_(static_cast<std::size_t>(variables)),
      in_set_(static_cast<std::size_t>(rows)) {}

namespace {

/// In-place Cholesky of the top-left k × k of m (lower triangle); false if not positive
/// definite.
bool choleskyInPlace(Eigen::MatrixXd& m, int k) {
  for (int j = 0; j < k; ++j) {
    double d = m(j, j);
    for (int q = 0; q < j; ++q) d -= m(j, q) * m(j, q);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    m(j, j) = d;
    for (int i = j + 1; i < k; ++i) {
      double s = m(i, j);
      for (int q = 0; q < j; ++q) s -= m(i, q) * m(j, q);
      m(i, j) = s / d;
    }
  }
  return true;
}

/// y ← L⁻¹·y for the lower factor in the top-left k × k of l.
template <class V>
void forwardSolve(const Eigen::MatrixXd& l, int k, V&& y) {
  for (int i = 0; i < k; ++i) {
    double s = y[i];
    for (int q = 0; q < i; ++q) s -= l(i, q) * y[q];
    y[i] = s / l(i, i);
  }
}

/// y ← L⁻ᵀ·y likewise.
template <class V>
void backwardSolve(const Eigen::MatrixXd& l, int k, V&& y) {
  for (int i = k - 1; i >= 0; --i) {
    double s = y[i];
    for (int q = i + 1; q < k; ++q) s -= l(q, i) * y[q];
    y[i] = s / l(i, i);
  }
}

}  // namespace

bool DenseQp::factorSchur(int k) {
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j <= i; ++j) schur_(i, j) = v_.col(i).dot(v_.col(j));
  }
  return choleskyInPlace(schur_, k);
}

bool DenseQp::solve(const Eigen::VectorXd& x0, double tolerance, int max_iterations) {
  const int n = n_;
  const int m = m_;
  l_ = h;
  iterations_ = 0;
  std::fill(in_set_.begin(), in_set_.end(), 0);
  if (!choleskyInPlace(l_, n)) return false;
  x_ = x0;
  int k = 0;
  const double scale = 1.0 + h.cwiseAbs().maxCoeff();
  // After a full step with nothing blocking, x minimises the objective on the working set:
  // the next p is zero but for rounding, which an ill-conditioned H (a cost that hardly
  // depends on some variables) makes larger than any fixed tolerance.
  bool on_minimum = false;
  for (; iterations_ < max_iterations; ++iterations_) {
    // g = H·x + f, and the equality-constrained step on the working set.
    for (int i = 0; i < n; ++i) g_[i] = h.col(i).dot(x_) + f[i];  // H symmetric
    gt_ = g_;
    forwardSolve(l_, n, gt_);
    p_ = gt_;
    if (k > 0) {
      if (!factorSchur(k)) return false;
      for (int i = 0; i < k; ++i) mu_[i] = -v_.col(i).dot(gt_);
      forwardSolve(schur_, k, mu_);
      backwardSolve(schur_, k, mu_);
      for (int i = 0; i < k; ++i) p_ += mu_[i] * v_.col(i);
    }
    backwardSolve(l_, n, p_);
    p_ = -p_;
    if (on_minimum || p_.norm() <= tolerance * (1.0 + x_.norm())) {
      on_minimum = false;
      // Stationary on the working set: optimal if no multiplier is negative.
      int worst = -1;
      double most_negative = -tolerance * scale;
      for (int i = 0; i < k; ++i) {
        if (mu_[i] < most_negative) {
          most_negative = mu_[i];
          worst = i;
        }
      }
      if (worst < 0) {
        for (int i = 0; i < k; ++i) in_set_[static_cast<std::size_t>(set_[i])] = 1;
        return true;
      }
      for (int i = worst; i + 1 < k; ++i) {
        set_[i] = set_[i + 1];
        v_.col(i) = v_.col(i + 1);
      }
      --k;
      continue;
    }
    // Step along p to the first row outside the set that it would cross.
    double alpha = 1.0;
    int blocking = -1;
    const double pn = p_.norm();
    for (int r = 0; r < m; ++r) {
      bool in_set = false;
      for (int i = 0; i < k && !in_set; ++i) in_set = set_[i] == r;
      if (in_set) continue;
      const double ap = a.row(r).dot(p_);
      if (ap <= tolerance * a.row(r).norm() * pn) continue;
      const double slack = std::max(0.0, b[r] - a.row(r).dot(x_));
      if (slack / ap < alpha) {
        alpha = slack / ap;
        blocking = r;
      }
    }
    x_ += alpha * p_;
    on_minimum = blocking < 0;
    if (blocking >= 0 && k < n) {
      set_[k] = blocking;
      v_.col(k) = a.row(blocking).transpose();
      forwardSolve(l_, n, v_.col(k));
      ++k;
    }
  }
  return false;
}

}  // namespace needlelab
