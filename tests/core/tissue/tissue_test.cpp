#include "tissue/tissue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "tissue/tissue_pair.h"

namespace needlelab {
namespace {

TEST(OgdenStiffness, SmallStrainLimitIsThreeMu) {
  for (double alpha : {-3.0, -1.0, 0.5, 1.0, 2.0, 4.0}) {
    EXPECT_NEAR(ogdenStiffness(7.0, alpha, 1.0), 21.0, 1e-12) << "alpha " << alpha;
  }
}

TEST(OgdenStiffness, HardensUnderCompression) {
  // The paper's phantom uses α = 1 and α = −1: both stiffen as λ decreases.
  for (double alpha : {1.0, -1.0}) {
    double previous = ogdenStiffness(1.0, alpha, 1.0);
    for (double lambda = 0.95; lambda > 0.05; lambda -= 0.05) {
      const double k = ogdenStiffness(1.0, alpha, lambda);
      EXPECT_GT(k, previous) << "alpha " << alpha << " lambda " << lambda;
      previous = k;
    }
  }
}

TEST(OgdenStiffness, SlopeMatchesFiniteDifference) {
  for (double alpha : {-1.0, 1.0, 2.0, 1.7, -2.3}) {
    for (double lambda : {0.2, 0.5, 0.9, 1.0}) {
      const double e = 1e-6;
      const double fd =
          (ogdenStiffness(2.0, alpha, lambda + e) - ogdenStiffness(2.0, alpha, lambda - e)) /
          (2 * e);
      EXPECT_NEAR(ogdenStiffnessSlope(2.0, alpha, lambda), fd, 1e-6 * std::max(1.0, std::abs(fd)))
          << "alpha " << alpha << " lambda " << lambda;
    }
  }
}

TEST(TissueResponse, ForceOpposesCompression) {
  const TissueResponse up = tissueResponse(1e-3, 1.0, 50.0, 0.05, 2.0);
  const TissueResponse down = tissueResponse(1e-3, 1.0, 50.0, 0.05, -2.0);
  EXPECT_LT(up.force_n_per_mm, 0.0);
  EXPECT_GT(down.force_n_per_mm, 0.0);
  EXPECT_DOUBLE_EQ(up.force_n_per_mm, -down.force_n_per_mm);
  EXPECT_DOUBLE_EQ(up.stretch, 1.0 - 2.0 / 50.0);
}

TEST(TissueResponse, TangentIsDerivativeOfForce) {
  // −dq/dc by central differences, in the hardening range, near zero and in the clamp.
  for (double alpha : {-1.0, 1.0, 2.0, 0.3}) {
    for (double c : {-30.0, -5.0, -0.3, 0.01, 0.7, 12.0, 40.0, 49.0}) {
      const double e = 1e-6;
      const double qp = tissueResponse(3e-3, alpha, 50.0, 0.05, c + e).force_n_per_mm;
      const double qm = tissueResponse(3e-3, alpha, 50.0, 0.05, c - e).force_n_per_mm;
      const double fd = -(qp - qm) / (2 * e);
      const double tangent = tissueResponse(3e-3, alpha, 50.0, 0.05, c).tangent;
      EXPECT_NEAR(tangent, fd, 1e-6 * std::max(1e-3, std::abs(fd)))
          << "alpha " << alpha << " c " << c;
    }
  }
}

TEST(TissueResponse, StretchIsClampedAtLambdaMin) {
  const TissueResponse r = tissueResponse(1e-3, 1.0, 10.0, 0.05, 9.9);
  EXPECT_DOUBLE_EQ(r.stretch, 0.05);
  // In the clamp the stiffness is frozen: q is linear in c with slope k(λ_min).
  EXPECT_DOUBLE_EQ(r.tangent, ogdenStiffness(1e-3, 1.0, 0.05));
}

// The two-lane response is a speed-up of the residual: it must give tissueResponse's
// results bit for bit, for every exponent (the packed ones and pow), clamped or not, either
// sign of c and zero (and a NaN for a NaN).
TEST(TissueResponse, PairEqualsTheScalarResponseBitForBit) {
  // Bit for bit; a NaN (never an answer: Newton stops on it) only has to stay a NaN.
  auto same = [](double a, double b) {
    return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
  };
  const double mu = 3e-3, t_ref = 37.5, lambda_min = 0.05;
  std::vector<double> cs = {0.0, -0.0, std::nan("")};
  for (int i = -400; i <= 400; ++i) cs.push_back(i * 0.1234567);  // past the clamp at |c| = 35.6
  for (const double alpha : {1.0, -1.0, 2.0, 1.5}) {
    for (std::size_t i = 0; i + 1 < cs.size(); ++i) {
      const double c[2] = {cs[i], cs[cs.size() - 1 - i]};
      double force[2], tangent[2];
      tissueResponsePair(mu, alpha, t_ref, lambda_min, c, force, tangent);
      for (int j = 0; j < 2; ++j) {
        const TissueResponse t = tissueResponse(mu, alpha, t_ref, lambda_min, c[j]);
        ASSERT_TRUE(same(force[j], t.force_n_per_mm)) << "alpha " << alpha << " c " << c[j];
        ASSERT_TRUE(same(tangent[j], t.tangent)) << "alpha " << alpha << " c " << c[j];
      }
    }
  }
}

TEST(TissueParams, LayerLookupUsesHalfOpenIntervals) {
  TissueParams t;
  t.layers = {{"a", 0.0, 2.0, 1, 1, 50}, {"b", 2.0, 5.0, 1, 1, 50}, {"c", 7.0, 9.0, 1, 1, 50}};
  EXPECT_EQ(t.layerAt(-0.1), -1);
  EXPECT_EQ(t.layerAt(0.0), 0);
  EXPECT_EQ(t.layerAt(2.0), 1);
  EXPECT_EQ(t.layerAt(6.0), -1);  // gap: air
  EXPECT_EQ(t.layerAt(8.9), 2);
  EXPECT_EQ(t.layerAt(9.0), -1);
}

}  // namespace
}  // namespace needlelab
