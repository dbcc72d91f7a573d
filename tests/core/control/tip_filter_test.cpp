#include "control/tip_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace needlelab {
namespace {

// On a linear plant y⁺ = y + J·Δx + w (w ~ N(0, Q)) measured with noise of variance R, the
// Kalman filter's covariance converges to the steady state of the Riccati recursion: per
// axis, the prior P⁻ = (Q + √(Q² + 4QR)) / 2 and the posterior P = P⁻R / (P⁻ + R).
TEST(TipFilter, CovarianceConvergesToTheRiccatiSolution) {
  const Eigen::Vector3d q(0.1, 0.2, 0.01);
  const Eigen::Vector3d r(0.5, 0.3, 0.02);
  TipFilter f(TipFilter::Kind::kKalman, q);
  TipMeasurement z;
  z.covariance = r.cwiseAbs2().asDiagonal();
  f.reset(TipState::Zero(), z.covariance);
  Eigen::Matrix3d j;
  j << 1, 0, 0, 0.2, -0.4, 1.3, 0.001, -0.01, 0.01;
  for (int i = 0; i < 200; ++i) {
    f.predict(j, Eigen::Vector3d(0.5, 0.1, -0.1));
    z.y = f.estimate() + Eigen::Vector3d(0.01, -0.02, 0.001);
    f.update(z);
  }
  for (int i = 0; i < 3; ++i) {
    const double Q = q[i] * q[i], R = r[i] * r[i];
    const double prior = (Q + std::sqrt(Q * Q + 4.0 * Q * R)) / 2.0;
    EXPECT_NEAR(f.covariance()(i, i), prior * R / (prior + R), 1e-12 * (1.0 + R)) << i;
    EXPECT_NEAR(f.gain()(i, i), prior / (prior + R), 1e-10) << i;
  }
  EXPECT_NEAR(f.covariance()(0, 1), 0.0, 1e-15);
}

TEST(TipFilter, TracksALinearPlantBetterThanItsMeasurements) {
  // A random-walk-free linear plant, noisy measurements: the filtered estimate's error is
  // smaller than the measurement's.
  Rng rng(3);
  const double sigma = 0.5;
  TipFilter f(TipFilter::Kind::kKalman, Eigen::Vector3d(0.01, 0.01, 0.001));
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  TipState truth = TipState::Zero();
  TipMeasurement z;
  z.covariance = Eigen::Vector3d(sigma * sigma, sigma * sigma, 1e-4).asDiagonal();
  f.reset(truth, z.covariance);
  double err_meas = 0.0, err_est = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d dx(0.3, 0.05 * std::sin(0.1 * i), 0.0);
    truth += j * dx;
    f.predict(j, dx);
    z.y = truth + Eigen::Vector3d(sigma * standardNormal(rng), sigma * standardNormal(rng), 0.0);
    f.update(z);
    if (i > 100) {
      err_meas += std::pow(z.y[1] - truth[1], 2);
      err_est += std::pow(f.estimate()[1] - truth[1], 2);
    }
  }
  EXPECT_LT(err_est, 0.1 * err_meas);
}

TEST(TipFilter, NoneTakesTheMeasurementAndPredictsWithoutOne) {
  TipFilter f(TipFilter::Kind::kNone, Eigen::Vector3d::Constant(0.1));
  f.reset(TipState(1, 2, 0.1), Eigen::Matrix3d::Zero());
  f.predict(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(f.estimate(), TipState(2, 2, 0.1));
  TipMeasurement z;
  z.y = TipState(5, 6, 0.2);
  f.update(z);
  EXPECT_EQ(f.estimate(), z.y);
  EXPECT_EQ(tipFilterKind("kalman"), TipFilter::Kind::kKalman);
  EXPECT_FALSE(tipFilterKind("particle"));
}

}  // namespace
}  // namespace needlelab
