#include "control/law.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "support/compare.h"
#include "support/law_fixtures.h"

namespace needlelab {
namespace {

using testing::compareMatrices;
using testing::unbounded;
using testing::wellConditioned;

TEST(ResolvedRateLaw, InvertsARegularSquareJacobian) {
  const ControllerSettings s = unbounded();
  const Eigen::Matrix3d j = wellConditioned();
  const Eigen::Vector3d e(-2.0, 0.3, 0.01);
  const LawStep step = ResolvedRateLaw(s).step(j, e, Inputs(-150, 0, 0));
  const Eigen::Vector3d expected = -j.inverse() * s.kp.cwiseProduct(e);
  EXPECT_TRUE(compareMatrices(step.dx_raw, expected, 1e-12));
  EXPECT_TRUE(compareMatrices(step.dx_applied, expected, 1e-12));
  EXPECT_FALSE(step.damped || step.regulated || step.insertion_clipped || step.lateral_limited);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(j);
  EXPECT_NEAR(step.condition, svd.singularValues()[0] / svd.singularValues()[2], 1e-9);
}

TEST(ResolvedRateLaw, DampsPastTheConditionBound) {
  ControllerSettings s = unbounded();
  s.condition_bound = 10.0;
  Eigen::Matrix3d j = wellConditioned();
  j(2, 1) = j(2, 2) = 1e-6;  // the slope row almost independent of the lateral inputs
  const Eigen::Vector3d e(-1.0, 0.2, 0.05);
  const LawStep step = ResolvedRateLaw(s).step(j, e, Inputs(-150, 0, 0));
  EXPECT_TRUE(step.damped);
  EXPECT_GT(step.condition, 10.0);
  // Damped least squares: Δx = −(JᵀJ + λ²I)⁻¹Jᵀ·Kp·e with λ = σ_max / bound.
  const double lambda = Eigen::JacobiSVD<Eigen::Matrix3d>(j).singularValues()[0] / 10.0;
  const Eigen::Vector3d expected = -(j.transpose() * j + lambda * lambda * Eigen::Matrix3d::Identity())
                                        .ldlt()
                                        .solve(j.transpose() * s.kp.cwiseProduct(e));
  EXPECT_TRUE(compareMatrices(step.dx_raw, expected, 1e-10));
  // Undamped it would have been enormous.
  EXPECT_LT(step.dx_raw.norm(), (j.inverse() * s.kp.cwiseProduct(e)).norm() / 100.0);
}

TEST(ResolvedRateLaw, ResolvesNonSquareJacobiansByPseudoInverse) {
  const ResolvedRateLaw law(unbounded());
  double cond = 0.0;
  bool damped = false;
  // Fewer outputs than inputs: the minimum-norm step Jᵀ(JJᵀ)⁻¹v.
  JacobianMxN wide(2, 3);
  wide << 1.0, 0.2, 0.0, -0.03, -0.45, 1.3;
  VectorUpTo3 v2(2);
  v2 << -1.0, 0.4;
  const VectorUpTo3 dx_wide = law.resolve(wide, v2, cond, damped);
  const Eigen::Matrix<double, 2, 3> w = wide;
  const Eigen::Vector3d min_norm = -w.transpose() * (w * w.transpose()).inverse() * Eigen::Vector2d(v2);
  ASSERT_EQ(dx_wide.size(), 3);
  EXPECT_TRUE(compareMatrices(dx_wide, min_norm, 1e-12));
  // Fewer inputs than outputs: the least-squares step (JᵀJ)⁻¹Jᵀv.
  JacobianMxN tall(3, 2);
  tall << 1.0, 0.0, -0.03, 1.3, -0.001, 0.011;
  VectorUpTo3 v3(3);
  v3 << -1.0, 0.4, 0.01;
  const VectorUpTo3 dx_tall = law.resolve(tall, v3, cond, damped);
  const Eigen::Matrix<double, 3, 2> t = tall;
  const Eigen::Vector2d least_squares = -(t.transpose() * t).inverse() * t.transpose() * Eigen::Vector3d(v3);
  ASSERT_EQ(dx_tall.size(), 2);
  EXPECT_TRUE(compareMatrices(dx_tall, least_squares, 1e-12));
  EXPECT_FALSE(damped);
}

TEST(ResolvedRateLaw, RegulatesBoundsAndLimitsPerAxis) {
  ControllerSettings s;
  s.regulate = true;
  s.regulation_bound_mm = 0.5;
  s.max_insertion_step_mm = 1.0;
  s.lateral_limit_mm = 2.0;
  // J = I and Kp = 1: Δx_raw = −e.
  s.kp = Eigen::Vector3d::Ones();
  const ResolvedRateLaw unit(s);
  const LawStep a = unit.step(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-3.0, 2.0, -1.0),
                              Inputs(-150.0, 0.0, 0.0));
  EXPECT_TRUE(a.regulated);
  EXPECT_TRUE(a.insertion_clipped);
  EXPECT_FALSE(a.lateral_limited);
  // Δx_raw = (3, −2, 1): the lateral pair scaled by one factor, 0.5 / 2.
  EXPECT_DOUBLE_EQ(a.dx_applied[0], 1.0);    // clipped, sign kept
  EXPECT_DOUBLE_EQ(a.dx_applied[1], -0.5);   // |−2| scaled to the bound
  EXPECT_DOUBLE_EQ(a.dx_applied[2], 0.25);   // same factor, direction kept
  EXPECT_TRUE(compareMatrices(a.dx_raw, Eigen::Vector3d(3.0, -2.0, 1.0), 0.0));
  // The workspace: base already at 1.9 mm, a step of −(−0.4) would leave it.
  const LawStep b = unit.step(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, -0.4, 0.0),
                              Inputs(-150.0, 1.9, -1.9));
  EXPECT_TRUE(b.lateral_limited);
  EXPECT_DOUBLE_EQ(1.9 + b.dx_applied[1], 2.0);
}

}  // namespace
}  // namespace needlelab
