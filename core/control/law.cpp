#include "control/law.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace needlelab {

namespace {

// GCC 12 takes JacobiSVD's fixed-size singular values for uninitialised when it inlines the
// copy below (a known false positive with Eigen); they are set by the decomposition.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

/// Δx = −J⁺·v through the SVD J = U·Σ·Vᵀ, damped past the condition bound: one formula for
/// the fixed 3 × 3 J of the square controllers (whose results the study keeps to the last
/// bit) and the m × n J of any other.
template <class Matrix, class Vector>
Eigen::Matrix<double, Matrix::ColsAtCompileTime, 1, 0, Matrix::MaxColsAtCompileTime, 1>
pseudoInverseStep(const Matrix& j, const Vector& v, double condition_bound, double& condition,
                  bool& damped) {
  const Eigen::JacobiSVD<Matrix> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const typename Eigen::JacobiSVD<Matrix>::SingularValuesType sigma = svd.singularValues();
  const Eigen::Index k = sigma.size();
  condition = sigma[k - 1] > 0.0 ? sigma[0] / sigma[k - 1] : std::numeric_limits<double>::infinity();
  const Vector utv = svd.matrixU().transpose() * v;
  const double lambda = condition > condition_bound ? sigma[0] / condition_bound : 0.0;
  damped = lambda > 0.0;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> coeff(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double denom = sigma[i] * sigma[i] + lambda * lambda;
    coeff[i] = denom > 0.0 ? sigma[i] / denom * utv[i] : 0.0;
  }
  if constexpr (Matrix::ColsAtCompileTime == 3 && Matrix::RowsAtCompileTime == 3) {
    return -(svd.matrixV() * Eigen::Vector3d(coeff));
  } else {
    return -(svd.matrixV().leftCols(k) * coeff);
  }
}

#pragma GCC diagnostic pop

}  // namespace

VectorUpTo3 ResolvedRateLaw::resolve(const JacobianMxN& j, const VectorUpTo3& v,
                                     double& condition, bool& damped) const {
  return pseudoInverseStep(j, v, s_.condition_bound, condition, damped);
}

LawStep ResolvedRateLaw::step(const Eigen::Matrix3d& j, const Eigen::Vector3d& error,
                              const Inputs& u) const {
  LawStep out;
  // Resolved rate: Δx = −J⁺·Kp·(y − y_d).
  const Eigen::Vector3d v = s_.kp.cwiseProduct(error);
  out.dx_raw = pseudoInverseStep(j, v, s_.condition_bound, out.condition, out.damped);
  Eigen::Vector3d dx = out.dx_raw;

  // Regulation of the lateral step ("thresholding").
  if (s_.regulate) {
    const double m = std::max(std::abs(dx[1]), std::abs(dx[2]));
    if (m > s_.regulation_bound_mm) {
      dx.tail<2>() *= s_.regulation_bound_mm / m;
      out.regulated = true;
    }
  }
  // Per-axis bounds: insertion step, lateral workspace.
  if (std::abs(dx[0]) > s_.max_insertion_step_mm) {
    dx[0] = std::copysign(s_.max_insertion_step_mm, dx[0]);
    out.insertion_clipped = true;
  }
  Inputs target = u + dx;
  for (int a = 1; a <= 2; ++a) {
    const double clamped = std::clamp(target[a], -s_.lateral_limit_mm, s_.lateral_limit_mm);
    if (clamped != target[a]) out.lateral_limited = true;
    target[a] = clamped;
  }
  out.dx_applied = target - u;
  return out;
}

LawStep StraightInsertionLaw::step(const LawInput& in) const {
  LawStep out;
  const double remaining = in.goal_base_x_mm - in.inputs[0];
  out.dx_raw = Eigen::Vector3d(remaining, 0.0, 0.0);
  out.dx_applied = out.dx_raw;
  if (std::abs(remaining) > step_mm_) {
    out.dx_applied[0] = std::copysign(step_mm_, remaining);
    out.insertion_clipped = true;
  }
  out.condition = 1.0;
  return out;
}

bool StraightInsertionLaw::done(const LawInput& in) const {
  return std::abs(in.goal_base_x_mm - in.inputs[0]) <= 1e-9;
}

}  // namespace needlelab
