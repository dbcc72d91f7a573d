#include "io/numbers.h"

#include <gtest/gtest.h>

namespace needlelab {
namespace {

TEST(Numbers, DecimalsAreReadWholeAndStrictly) {
  EXPECT_EQ(parseDecimal("1.5"), 1.5);
  EXPECT_EQ(parseDecimal("-2e-3"), -2e-3);
  EXPECT_EQ(parseDecimal("1e-320"), 1e-320);  // subnormal, still a number
  for (const char* bad : {"", " 1", "1 ", "+1", "0x10", "1e400", "inf", "nan", "1.5mm", "1,5"}) {
    EXPECT_FALSE(parseDecimal(bad)) << bad;
  }
}

TEST(Numbers, IntegersFitAnInt) {
  EXPECT_EQ(parseInteger("-12"), -12);
  for (const char* bad : {"", "1.0", "2147483648", "-2147483649", "4294967297", "0x10", "+3"}) {
    EXPECT_FALSE(parseInteger(bad)) << bad;
  }
}

TEST(Numbers, ShortestDecimalRoundTrips) {
  for (double v : {1.2, 0.1, 1.0 / 3.0, 1e-300, 123456.789}) {
    EXPECT_EQ(parseDecimal(shortestDecimal(v)), v);
  }
  EXPECT_EQ(shortestDecimal(1.2), "1.2");
}

}  // namespace
}  // namespace needlelab
