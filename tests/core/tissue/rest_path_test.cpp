#include "tissue/rest_path.h"

#include <gtest/gtest.h>

namespace needlelab {
namespace {

RestPath makePath() {
  RestPath p;
  p.append({0.0, -0.3});
  p.append({0.5, -0.5});
  p.append({1.0, -1.0});
  return p;
}

TEST(RestPath, InterpolatesLinearlyAndHoldsEnds) {
  const RestPath p = makePath();
  EXPECT_DOUBLE_EQ(p.restAt(0.25), -0.4);
  EXPECT_DOUBLE_EQ(p.restAt(0.75), -0.75);
  EXPECT_DOUBLE_EQ(p.restAt(-1.0), -0.3);
  EXPECT_DOUBLE_EQ(p.restAt(2.0), -1.0);
  EXPECT_DOUBLE_EQ(p.slopeAt(0.75), -1.0);
  EXPECT_DOUBLE_EQ(p.cutEndMm(), 1.0);
}

TEST(RestPath, TruncateRemovesPointsBeyondTheTip) {
  RestPath p = makePath();
  p.truncateBeyond(0.6);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p.cutEndMm(), 0.5);
  p.truncateBeyond(-1.0);
  EXPECT_TRUE(p.empty());
}

TEST(RestPath, SinglePointIsConstant) {
  RestPath p;
  p.append({0.0, 0.7});
  EXPECT_DOUBLE_EQ(p.restAt(5.0), 0.7);
  EXPECT_DOUBLE_EQ(p.slopeAt(0.0), 0.0);
}

}  // namespace
}  // namespace needlelab
