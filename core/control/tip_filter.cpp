#include "control/tip_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace needlelab {

namespace {

// The filters. A new filter: its Kind, its update below and a row here.
const TipFilterKindInfo kFilters[] = {
    {TipFilter::Kind::kNone, "none", "the controller uses each measurement as it is"},
    {TipFilter::Kind::kKalman, "kalman",
     "a Kalman filter: the tip advances along its heading as the needle is inserted, the "
     "lateral inputs' predicted effect with an uncertainty growing with the move, the prior "
     "widened when the innovations say it is too confident (process noise process_noise_mm, "
     "process_noise_slope)"},
};

}  // namespace

std::span<const TipFilterKindInfo> tipFilterKinds() { return kFilters; }

std::optional<TipFilter::Kind> tipFilterKind(const std::string& name) {
  for (const TipFilterKindInfo& f : kFilters) {
    if (name == f.id) return f.kind;
  }
  return std::nullopt;
}

SettingChoices tipFilterChoices() {
  SettingChoices out;
  for (const TipFilterKindInfo& f : kFilters) out.values.push_back({f.id, f.summary});
  return out;
}

void TipFilter::reset(const TipState& y0, const Eigen::Matrix3d& p0) {
  y_ = y0;
  p_ = p0;
  k_.setZero();
  nis_ = 0.0;
  v_.setZero();
  lambda_.setOnes();
  adapt_started_ = false;
}

void TipFilter::predict(const Eigen::Vector3d& dx, const Eigen::Vector3d& effect,
                        const Eigen::Vector3d& turn) {
  // ŷ⁻ = Fŷ + e, F = I + Δx_base·E₁₂ (the tip advances along its heading).
  const double insert = dx[0];
  const double lateral = std::hypot(dx[1], dx[2]);
  // The effect, bounded by what a lateral move can do to the tip (tip_filter.h).
  const double ey = std::clamp(effect[1], -kMaxLateralGain * lateral, kMaxLateralGain * lateral);
  const double ek = std::clamp(effect[2], -kMaxSlopeGainPerMm * lateral, kMaxSlopeGainPerMm * lateral);
  y_[0] += insert;
  y_[1] += y_[2] * insert + ey + turn[1];
  y_[2] += ek + turn[2];
  // F P Fᵀ: row and column 1 gain Δx_base times row and column 2.
  p_.row(1) += insert * p_.row(2);
  p_.col(1) += insert * p_.col(2);
  p_ += q_;
  const double sy = 0.5 * (std::abs(ey) + std::abs(turn[1])) + kLateralEffectMmPerMm * lateral;
  const double sk = 0.5 * (std::abs(ek) + std::abs(turn[2])) + kLateralEffectSlopePerMm * lateral;
  p_(1, 1) += sy * sy;
  p_(2, 2) += sk * sk;
}

void TipFilter::update(const TipMeasurement& z) {
  if (kind_ == Kind::kNone) {
    y_ = z.y;
    p_ = z.covariance;
    return;
  }
  const Eigen::Vector3d nu = z.y - y_;
  // The innovation test: widen the prior on the axes whose innovations have kept exceeding
  // what the filter expects (Λ of tip_filter.h).
  lambda_.setOnes();
  for (int i = 0; i < 3; ++i) {
    const double r = z.covariance(i, i);
    const double expected = p_(i, i) + r;
    v_[i] = adapt_started_ ? kAdaptMemory * v_[i] + (1.0 - kAdaptMemory) * nu[i] * nu[i] : expected;
    if (p_(i, i) > 0.0 && v_[i] > kAdaptThreshold * expected) lambda_[i] = (v_[i] - r) / p_(i, i);
  }
  adapt_started_ = true;
  const Eigen::Vector3d root = lambda_.cwiseSqrt();
  p_ = root.asDiagonal() * p_ * root.asDiagonal();
  // K = P⁻(P⁻ + R)⁻¹ through a solve with the symmetric S = P⁻ + R: K = (S⁻¹P⁻)ᵀ.
  const Eigen::Matrix3d s = p_ + z.covariance;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(s);
  if (!lu.isInvertible()) {  // no uncertainty on either side: the measurement is exact
    y_ = z.y;
    p_.setZero();
    k_.setIdentity();
    nis_ = 0.0;
    return;
  }
  nis_ = nu.dot(lu.solve(nu));
  k_ = lu.solve(p_).transpose();
  y_ += k_ * nu;
  p_ = (Eigen::Matrix3d::Identity() - k_) * p_;
  p_ = 0.5 * (p_ + p_.transpose());  // keep it symmetric against rounding
}

}  // namespace needlelab
