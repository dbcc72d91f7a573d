#include "solver/banded_spd.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "support/compare.h"

namespace needlelab {
namespace {

/// A random symmetric, diagonally dominant band matrix (seeded, local generator).
BandedSpdMatrix randomSpd(int n, int kd, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BandedSpdMatrix a(n, kd);
  for (int j = 0; j < n; ++j) {
    a.addLower(j, j, 2.0 * kd + 1.0 + std::abs(u(rng)));
    for (int k = 1; k <= kd && j + k < n; ++k) a.addLower(j + k, j, u(rng));
  }
  return a;
}

TEST(BandedSpd, SolveMatchesDenseCholesky) {
  std::mt19937 rng(42);
  for (int kd : {1, 3, 5}) {
    BandedSpdMatrix a = randomSpd(40, kd, rng);
    const Eigen::MatrixXd dense = a.toDense();
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(40, -1.0, 2.0);
    const Eigen::VectorXd expected = dense.llt().solve(b);
    ASSERT_TRUE(a.factorize());
    a.solveInPlace(b);
    EXPECT_TRUE(testing::compareMatrices(b, expected, 1e-12)) << "kd " << kd;
  }
}

TEST(BandedSpd, MultiplyMatchesDense) {
  std::mt19937 rng(7);
  const BandedSpdMatrix a = randomSpd(25, 3, rng);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(25, 0.5, -3.0);
  Eigen::VectorXd y(25);
  a.multiply(x, y);
  EXPECT_TRUE(testing::compareMatrices(y, a.toDense() * x, 1e-12));
}

TEST(BandedSpd, IdentityRowColDecouplesAnUnknown) {
  std::mt19937 rng(3);
  BandedSpdMatrix a = randomSpd(10, 3, rng);
  a.setIdentityRowCol(0);
  const Eigen::MatrixXd d = a.toDense();
  EXPECT_DOUBLE_EQ(d(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(d.row(0).tail(9).cwiseAbs().sum(), 0.0);
  EXPECT_DOUBLE_EQ(d.col(0).tail(9).cwiseAbs().sum(), 0.0);
}

TEST(BandedSpd, RejectsIndefiniteMatrix) {
  BandedSpdMatrix a(3, 1);
  a.addLower(0, 0, 1.0);
  a.addLower(1, 0, 2.0);  // [[1 2],[2 1]] block has a negative eigenvalue
  a.addLower(1, 1, 1.0);
  a.addLower(2, 2, 1.0);
  EXPECT_FALSE(a.factorize());
}

}  // namespace
}  // namespace needlelab
