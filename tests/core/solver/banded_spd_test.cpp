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

/// `a`'s raw storage after factorize() (the factor), as a dense matrix: equal bits or not.
Eigen::MatrixXd factorOf(BandedSpdMatrix a, bool reuse) {
  a.setPrefixReuse(reuse);
  EXPECT_TRUE(a.factorize());
  return a.toDense();
}

// Resuming after the columns a matrix shares with the one factorised before gives the factor
// from scratch bit for bit, wherever the first difference lies (before the band's end,
// within the last kd columns, nowhere), for the beam's bandwidth and others; a failed
// factorisation leaves nothing to resume from.
TEST(BandedSpd, AFactorisationResumedAfterASharedPrefixIsTheSameBits) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int kd : {1, 3, 5}) {
    for (int n : {4, 5, 6, 9, 40, 342}) {
      if (n <= kd) continue;
      const BandedSpdMatrix base = randomSpd(n, kd, rng);
      BandedSpdMatrix reused(n, kd);  // factorises base, then each changed copy in turn
      reused.assign(base);
      ASSERT_TRUE(reused.factorize());
      for (int first : {0, 1, 2, 3, n / 2, n - 2, n - 1, n}) {
        if (first < 0 || first > n) continue;
        SCOPED_TRACE(::testing::Message() << "kd " << kd << ", n " << n << ", first change at column " << first);
        BandedSpdMatrix changed = base;
        for (int j = first; j < n; ++j) changed.addLower(j, j, std::abs(u(rng)));
        if (first < n) changed.addLower(std::min(n - 1, first + kd), first, u(rng));
        const Eigen::MatrixXd scratch = factorOf(changed, false);
        reused.assign(changed);
        ASSERT_TRUE(reused.factorize());
        EXPECT_TRUE(reused.toDense() == scratch);
        Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), c = b;
        reused.solveInPlace(b);
        BandedSpdMatrix fresh = changed;
        fresh.setPrefixReuse(false);
        ASSERT_TRUE(fresh.factorize());
        fresh.solveInPlace(c);
        EXPECT_TRUE(b == c);
        reused.assign(base);  // back, for the next change
        ASSERT_TRUE(reused.factorize());
        EXPECT_TRUE(reused.toDense() == factorOf(base, false));
      }
    }
  }
  // An indefinite matrix sharing the prefix fails; the next one is factorised afresh.
  BandedSpdMatrix a = randomSpd(12, 3, rng);
  const BandedSpdMatrix good = a;
  ASSERT_TRUE(a.factorize());
  BandedSpdMatrix bad = good;
  bad.addLower(8, 8, -1e3);
  a.assign(bad);
  EXPECT_FALSE(a.factorize());
  a.assign(good);
  ASSERT_TRUE(a.factorize());
  EXPECT_TRUE(a.toDense() == factorOf(good, false));
}

// The `first` argument works on the trailing block [first, n) alone, as a matrix of its own
// would (its couplings to the leading rows ignored, the vectors' leading entries untouched),
// bit for bit; a factorisation resumed after a shared prefix of that block is too, and one
// with another `first` does not resume from it.
TEST(BandedSpd, TheTrailingBlockIsSolvedAsAMatrixOfItsOwn) {
  std::mt19937 rng(5);
  for (int kd : {1, 3}) {
    const int n = 40;
    const BandedSpdMatrix full = randomSpd(n, kd, rng);
    for (int first : {0, 1, 7, 20, n - 3, n}) {
      SCOPED_TRACE(::testing::Message() << "kd " << kd << ", first " << first);
      const int m = n - first;
      BandedSpdMatrix own(m, kd);  // the block as a matrix of its own
      for (int j = 0; j < m; ++j) {
        for (int k = 0; k <= kd && j + k < m; ++k) own.addLower(j + k, j, full.coeff(first + j + k, first + j));
      }
      const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, 0.5, -3.0);
      Eigen::VectorXd y = Eigen::VectorXd::Constant(n, 7.0), y_own(m);
      full.multiply(x, y, first);
      own.multiply(x.tail(m), y_own);
      EXPECT_TRUE(y.tail(m) == y_own);
      EXPECT_TRUE(y.head(first) == Eigen::VectorXd::Constant(first, 7.0));
      BandedSpdMatrix a(n, kd);
      a.assign(full);
      BandedSpdMatrix b(n, kd);
      b.assign(a, first);  // only the block is copied
      for (int j = 0; j < first; ++j) EXPECT_EQ(b.coeff(j, j), 0.0);
      ASSERT_TRUE(a.factorize(first));
      ASSERT_TRUE(own.factorize());
      Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), s = 3.0 * r;
      Eigen::VectorXd r_own = r.tail(m), s_own = s.tail(m);
      a.solveInPlace(r, s, first);
      own.solveInPlace(r_own, s_own);
      EXPECT_TRUE(r.tail(m) == r_own && s.tail(m) == s_own);
      EXPECT_TRUE(r.head(first) == Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).head(first));
      // Resumed: the block changed from its middle on gives the factor from scratch.
      if (m < 2) continue;
      BandedSpdMatrix changed = full;
      changed.addLower(first + m / 2, first + m / 2, 0.25);
      a.assign(changed);
      ASSERT_TRUE(a.factorize(first));
      BandedSpdMatrix scratch = changed;
      scratch.setPrefixReuse(false);
      ASSERT_TRUE(scratch.factorize(first));
      EXPECT_TRUE(a.toDense() == scratch.toDense());
      // Another block of the same matrix: factorised from scratch, not from the last one.
      if (first == 0) continue;
      a.assign(changed);
      ASSERT_TRUE(a.factorize(first - 1));
      scratch.assign(changed);
      ASSERT_TRUE(scratch.factorize(first - 1));
      EXPECT_TRUE(a.toDense() == scratch.toDense());
    }
  }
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
