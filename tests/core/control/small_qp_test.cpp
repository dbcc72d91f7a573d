#include "control/small_qp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "support/qp_enumeration.h"

namespace needlelab {
namespace {

// The reference is testing::enumerateActiveSets (support/qp_enumeration.h): every working set
// of at most n constraints, its KKT point, kept if feasible with non-negative multipliers.

TEST(SmallQp, AgreesWithEnumerationOfActiveSetsOnRandomProblems) {
  std::mt19937 gen(20261214);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int with_active = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 3;
    const int m = 1 + static_cast<int>(unit(gen) * SmallQp::kMaxRows) % SmallQp::kMaxRows;
    SmallQp qp;
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) b(i, j) = normal(gen);
    }
    qp.h = b * b.transpose() + 0.05 * Eigen::MatrixXd::Identity(n, n);
    qp.f.resize(n);
    for (int i = 0; i < n; ++i) qp.f[i] = 3.0 * normal(gen);
    // Constraints through a known feasible point x0, some of them tight there.
    SmallQp::Vector x0(n);
    for (int i = 0; i < n; ++i) x0[i] = normal(gen);
    qp.a.resize(m, n);
    qp.b.resize(m);
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < n; ++i) qp.a(r, i) = normal(gen);
      qp.b[r] = qp.a.row(r).dot(x0) + (unit(gen) < 0.3 ? 0.0 : unit(gen));
    }
    double expected_obj = 0.0;
    const Eigen::VectorXd expected = testing::enumerateActiveSets(qp, expected_obj);
    ASSERT_EQ(expected.size(), n) << "trial " << trial;
    const SmallQpResult r = solveSmallQp(qp, x0);
    ASSERT_TRUE(r.converged) << "trial " << trial;
    EXPECT_LE((r.x - expected).norm(), 1e-7 * (1.0 + expected.norm())) << "trial " << trial;
    EXPECT_NEAR(smallQpObjective(qp, r.x), expected_obj, 1e-8 * (1.0 + std::abs(expected_obj)));
    for (int row = 0; row < m; ++row) {
      EXPECT_LE(qp.a.row(row).dot(r.x), qp.b[row] + 1e-9) << "trial " << trial << " row " << row;
      if (r.active[static_cast<std::size_t>(row)]) {
        EXPECT_NEAR(qp.a.row(row).dot(r.x), qp.b[row], 1e-9) << "an active row is tight";
      }
    }
    with_active += r.active.any();
  }
  // The set exercises the constraints, not only unconstrained minima.
  EXPECT_GT(with_active, 300);
}

TEST(SmallQp, ReturnsTheUnconstrainedMinimumWhenNothingBinds) {
  SmallQp qp;
  qp.h = Eigen::Matrix2d{{2.0, 0.5}, {0.5, 1.0}};
  qp.f = Eigen::Vector2d(-1.0, 0.4);
  qp.a = Eigen::Matrix<double, 1, 2>(1.0, 1.0);
  qp.b = Eigen::Matrix<double, 1, 1>(100.0);
  const SmallQpResult r = solveSmallQp(qp, Eigen::Vector2d::Zero());
  const Eigen::Vector2d expected = -Eigen::Matrix2d(qp.h).inverse() * Eigen::Vector2d(qp.f);
  EXPECT_LE((r.x - expected).norm(), 1e-12);
  EXPECT_FALSE(r.active.any());
}

TEST(SmallQp, ProjectsOntoABoxForTheIdentity) {
  // min ½‖x − c‖² over a box: the clamp of c, the clamped coordinates active.
  SmallQp qp;
  const Eigen::Vector3d c(2.0, -0.3, -5.0);
  qp.h = Eigen::Matrix3d::Identity();
  qp.f = -c;
  qp.a = SmallQp::RowMatrix::Zero(6, 3);
  qp.b.resize(6);
  for (int k = 0; k < 3; ++k) {
    qp.a(2 * k, k) = 1.0;
    qp.b[2 * k] = 1.0;
    qp.a(2 * k + 1, k) = -1.0;
    qp.b[2 * k + 1] = 1.0;
  }
  const SmallQpResult r = solveSmallQp(qp, Eigen::Vector3d::Zero());
  EXPECT_LE((r.x - Eigen::Vector3d(1.0, -0.3, -1.0)).norm(), 1e-12);
  EXPECT_TRUE(r.active[0] && r.active[5]);
  EXPECT_FALSE(r.active[1] || r.active[2] || r.active[3] || r.active[4]);
  EXPECT_NEAR(r.multipliers[0], 1.0, 1e-12);  // ∂obj/∂b = x − c = 1 − 2
  EXPECT_NEAR(r.multipliers[5], 4.0, 1e-12);
}

}  // namespace
}  // namespace needlelab
