#include "control/tip_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace needlelab {

namespace {

// The filters. A new filter: its Kind, its update below and a row here.
const TipFilterKindInfo kFilters[] = {
    {TipFilter::Kind::kNone, "none", "the controller uses each measurement as it is"},
    {TipFilter::Kind::kKalman, "kalman",
     "a Kalman filter predicting with the controller's Jacobian (process noise "
     "process_noise_mm, process_noise_slope)"},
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
}

void TipFilter::predict(const Eigen::Matrix3d& j, const Eigen::Vector3d& dx) {
  y_.noalias() += j * dx;
  p_ += q_;
}

void TipFilter::update(const TipMeasurement& z) {
  if (kind_ == Kind::kNone) {
    y_ = z.y;
    p_ = z.covariance;
    return;
  }
  // K = P⁻(P⁻ + R)⁻¹ through a solve with the symmetric S = P⁻ + R: K = (S⁻¹P⁻)ᵀ.
  const Eigen::Matrix3d s = p_ + z.covariance;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(s);
  if (!lu.isInvertible()) {  // no uncertainty on either side: the measurement is exact
    y_ = z.y;
    p_.setZero();
    k_.setIdentity();
    return;
  }
  k_ = lu.solve(p_).transpose();
  y_ += k_ * (z.y - y_);
  p_ = (Eigen::Matrix3d::Identity() - k_) * p_;
  p_ = 0.5 * (p_ + p_.transpose());  // keep it symmetric against rounding
}

}  // namespace needlelab
