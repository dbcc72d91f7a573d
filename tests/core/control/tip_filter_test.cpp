#include "control/tip_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace needlelab {
namespace {

// On a linear plant y⁺ = y + J·Δx + w (w ~ N(0, Q)) measured with noise of variance R, the
// Kalman filter's covariance converges to the steady state of the Riccati recursion: per
// axis, the prior P⁻ = (Q + √(Q² + 4QR)) / 2 and the posterior P = P⁻R / (P⁻ + R).
TEST(TipFilter, CovarianceConvergesToTheRiccatiSolution) {
  // Without a move the prediction is ŷ⁻ = ŷ, P⁻ = P + Q: per axis the Riccati recursion.
  const Eigen::Vector3d q(0.1, 0.2, 0.01);
  const Eigen::Vector3d r(0.5, 0.3, 0.02);
  TipFilter f(TipFilter::Kind::kKalman, q);
  TipMeasurement z;
  z.covariance = r.cwiseAbs2().asDiagonal();
  f.reset(TipState::Zero(), z.covariance);
  for (int i = 0; i < 200; ++i) {
    f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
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

TEST(TipFilter, PredictsWithTheInsertionKinematicsAndTheInputsEffect) {
  TipFilter f(TipFilter::Kind::kKalman, Eigen::Vector3d(0.1, 0.1, 0.01));
  Eigen::Matrix3d p0 = Eigen::Matrix3d::Zero();
  p0(2, 2) = 0.04;
  f.reset(TipState(10, 1, 0.05), p0);
  // x follows the insertion, y the heading over it plus the predicted effect; the x part
  // of the effect is not used.
  f.predict(Eigen::Vector3d(2.0, 0.3, -0.4), Eigen::Vector3d(7.0, 0.2, 0.01));
  EXPECT_DOUBLE_EQ(f.estimate()[0], 12.0);
  EXPECT_DOUBLE_EQ(f.estimate()[1], 1.0 + 0.05 * 2.0 + 0.2);
  EXPECT_DOUBLE_EQ(f.estimate()[2], 0.06);
  // The slope's uncertainty carried into y over the insertion (F P Fᵀ), and the effect's.
  const double lateral = 0.5;  // ‖(0.3, −0.4)‖
  const double sy = 0.5 * 0.2 + TipFilter::kLateralEffectMmPerMm * lateral;
  const double sk = 0.5 * 0.01 + TipFilter::kLateralEffectSlopePerMm * lateral;
  EXPECT_NEAR(f.covariance()(1, 1), 4.0 * 0.04 + 0.01 + sy * sy, 1e-15);
  EXPECT_NEAR(f.covariance()(1, 2), 2.0 * 0.04, 1e-15);
  EXPECT_NEAR(f.covariance()(2, 2), 0.04 + 1e-4 + sk * sk, 1e-15);
  EXPECT_NEAR(f.covariance()(0, 0), 0.01, 1e-15);
}

TEST(TipFilter, TheBevelsTurnIsPredictedWithoutALateralMove) {
  // Bevel steering moves neither base nor template: the turn (column × fraction) is not
  // bounded by a lateral move, and its uncertainty is half its size.
  TipFilter f(TipFilter::Kind::kKalman, Eigen::Vector3d(0.1, 0.1, 0.01));
  f.reset(TipState(10, 1, 0.05), Eigen::Matrix3d::Zero());
  f.predict(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.2, 0.004));
  EXPECT_DOUBLE_EQ(f.estimate()[1], 1.0 + 0.05 + 0.2);
  EXPECT_DOUBLE_EQ(f.estimate()[2], 0.054);
  EXPECT_NEAR(f.covariance()(1, 1), 0.01 + 0.1 * 0.1, 1e-15);
  EXPECT_NEAR(f.covariance()(2, 2), 1e-4 + 0.002 * 0.002, 1e-15);
  // Passed as a lateral inputs' effect instead, the bound of a zero lateral move drops it.
  TipFilter g(TipFilter::Kind::kKalman, Eigen::Vector3d(0.1, 0.1, 0.01));
  g.reset(TipState(10, 1, 0.05), Eigen::Matrix3d::Zero());
  g.predict(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.2, 0.004));
  EXPECT_DOUBLE_EQ(g.estimate()[1], 1.0 + 0.05);
}

/// A needle-like truth: the tip advances along its heading, lateral inputs move it by
/// G·Δu (and `drift` mm a step that no model explains); the filter is told `told`·G·Δu.
/// Returns the RMS of the filtered and the measured
/// lateral error over the steps after the first 50, and the mean NIS.
struct Tracked {
  double est_rms = 0.0, meas_rms = 0.0, mean_nis = 0.0, widened_share = 0.0;
};
Tracked track(double told, double sigma, int n, std::uint64_t seed, double drift = 0.0) {
  Rng rng(seed);
  TipFilter f(TipFilter::Kind::kKalman, Eigen::Vector3d(0.1, 0.1, 0.005));
  TipState truth(0.0, 0.0, 0.0);
  TipMeasurement z;
  z.covariance = Eigen::Vector3d(sigma, sigma, sigma / 20.0).cwiseAbs2().asDiagonal();
  f.reset(truth, z.covariance);
  double se = 0.0, sm = 0.0, nis = 0.0;
  int count = 0, widened = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d dx(0.5, 0.4 * std::sin(0.2 * i), -0.3 * std::cos(0.13 * i));
    const Eigen::Vector3d effect(0.0, 0.6 * dx[1] + 1.2 * dx[2], 0.004 * dx[1] - 0.01 * dx[2]);
    truth[0] += dx[0];
    truth[1] += truth[2] * dx[0] + effect[1] + drift;
    truth[2] += effect[2];
    f.predict(dx, told * effect);
    for (int k = 0; k < 3; ++k) z.y[k] = truth[k] + std::sqrt(z.covariance(k, k)) * standardNormal(rng);
    f.update(z);
    if (i >= 50) {
      se += std::pow(f.estimate()[1] - truth[1], 2);
      sm += std::pow(z.y[1] - truth[1], 2);
      nis += f.nis();
      widened += f.widening()[1] > 1.0;
      ++count;
    }
  }
  return {std::sqrt(se / count), std::sqrt(sm / count), nis / count,
          static_cast<double>(widened) / count};
}

TEST(TipFilter, TracksTheTipBetterThanItsMeasurements) {
  const Tracked t = track(1.0, 0.5, 3000, 3);
  EXPECT_NEAR(t.meas_rms, 0.5, 0.02);
  EXPECT_LT(t.est_rms, 0.6 * t.meas_rms);
}

TEST(TipFilter, AWrongInputEffectDoesNotMakeTheEstimateWorseThanTheMeasurement) {
  // The controller's Jacobian wrong by a factor 3, or of the wrong sign (a Broyden estimate
  // learnt from noise): the estimate stays better than the measurements.
  for (const double told : {3.0, -1.0, 0.0}) {
    const Tracked t = track(told, 0.5, 3000, 5);
    EXPECT_LT(t.est_rms, 0.9 * t.meas_rms) << told;
  }
}

TEST(TipFilter, TheNormalisedInnovationOfAConsistentFilterAveragesTheMeasurementDimension) {
  // Truth a random walk of exactly the filter's process noise, measured with exactly its R:
  // νᵀS⁻¹ν is χ²₃, mean 3 (standard error of the mean over 20 000 updates ≈ 0.02).
  Rng rng(11);
  const Eigen::Vector3d q(0.1, 0.1, 0.005), r(0.5, 0.5, 0.025);
  TipFilter f(TipFilter::Kind::kKalman, q);
  TipState truth = TipState::Zero();
  TipMeasurement z;
  z.covariance = r.cwiseAbs2().asDiagonal();
  f.reset(truth, z.covariance);
  double sum = 0.0;
  int widened = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) truth[k] += q[k] * standardNormal(rng);
    f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    for (int k = 0; k < 3; ++k) z.y[k] = truth[k] + r[k] * standardNormal(rng);
    f.update(z);
    sum += f.nis();
    widened += f.widening().maxCoeff() > 1.0;
  }
  // Near 3; a little below, as the innovation test widens the prior now and then by chance
  // (about 5 % of the steps), which makes S larger than the truth needs.
  EXPECT_NEAR(sum / n, 3.0, 0.3);
  EXPECT_GT(sum / n, 2.7);
  EXPECT_LT(widened, n / 10);
  // The wrong-sign effect is within the prediction's widened uncertainty: still consistent.
  EXPECT_NEAR(track(-1.0, 0.5, 4000, 13).mean_nis, 3.0, 0.3);
}

TEST(TipFilter, AnUnexplainedDriftWidensThePriorAndTheEstimateFollowsTheMeasurements) {
  // 0.3 mm a step that nothing predicts: the innovation test fires in a third of the steps (against
  // a few per cent without the drift), the widened prior brings NIS back near 3, and the
  // estimate stays better than the measurements.
  const Tracked still = track(1.0, 0.5, 3000, 17);
  const Tracked t = track(1.0, 0.5, 3000, 17, 0.3);
  EXPECT_LT(still.widened_share, 0.1);
  EXPECT_GT(t.widened_share, 0.25);
  EXPECT_NEAR(t.mean_nis, 3.0, 0.5);
  EXPECT_LT(t.est_rms, t.meas_rms);
}

TEST(TipFilter, NoneTakesTheMeasurementAndPredictsWithoutOne) {
  TipFilter f(TipFilter::Kind::kNone, Eigen::Vector3d::Constant(0.1));
  f.reset(TipState(1, 2, 0.1), Eigen::Matrix3d::Zero());
  f.predict(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_EQ(f.estimate(), TipState(2, 2.1, 0.1));
  TipMeasurement z;
  z.y = TipState(5, 6, 0.2);
  f.update(z);
  EXPECT_EQ(f.estimate(), z.y);
  EXPECT_EQ(tipFilterKind("kalman"), TipFilter::Kind::kKalman);
  EXPECT_FALSE(tipFilterKind("particle"));
}

}  // namespace
}  // namespace needlelab
