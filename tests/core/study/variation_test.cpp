#include "study/variation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/phantom_file.h"

namespace needlelab {
namespace {

Scene prostate() { return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json").scene; }

TEST(Variation, ParsesAndNamesItsParameters) {
  const Scene s = prostate();
  EXPECT_TRUE(parseVariation("none", s).terms.empty());
  const VariationSpec v = parseVariation("mu:0.3,mu:prostate:0.2,alpha:0.1,boundary:0.5,bevel:0.05,tref:0.2", s);
  ASSERT_EQ(v.terms.size(), 6u);
  EXPECT_EQ(v.terms[1].layer, 4);
  const std::vector<std::string> names = variationParameterNames(v, s);
  EXPECT_EQ(names.front(), "mu_scale:skin");
  EXPECT_EQ(std::count(names.begin(), names.end(), "bevel_delta_mm"), 1);
  EXPECT_EQ(std::count_if(names.begin(), names.end(), [](const std::string& n) { return n.starts_with("boundary_shift_mm:"); }), 4);
  EXPECT_EQ(names.size(), 5u + 5u + 4u + 1u + 5u);
  std::vector<double> values;
  Rng rng(1);
  (void)sampleScene(s, v, rng, &values);
  EXPECT_EQ(values.size(), names.size());
  for (const char* bad : {"mu:-1", "mu", "mu:liver:0.1", "alpha:x", "", "mu:0.3,mu:0.3", "density:1",
                          "mu:0.3,", "bevel:inf"}) {
    EXPECT_THROW((void)parseVariation(bad, s), std::invalid_argument) << bad;
  }
}

TEST(Variation, ZeroVariationIsTheNominalScene) {
  const Scene s = prostate();
  Rng rng(5);
  EXPECT_EQ(sampleScene(s, parseVariation("none", s), rng), s);
  EXPECT_EQ(sampleScene(s, parseVariation("mu:0,alpha:0,boundary:0,bevel:0,tref:0", s), rng), s);
}

TEST(Variation, LogNormalFactorsHaveMedianOneAndTheAskedSpread) {
  const Scene s = prostate();
  const VariationSpec v = parseVariation("mu:0.3", s);
  std::vector<double> logs;
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  Rng rng(2);
  for (int i = 0; i < n; ++i) {
    const Scene x = sampleScene(s, v, rng);
    const double f = x.tissue.layers[2].mu_pa / s.tissue.layers[2].mu_pa;
    logs.push_back(std::log(f));
    sum += f;
    sum2 += f * f;
  }
  std::sort(logs.begin(), logs.end());
  EXPECT_NEAR(logs[n / 2], 0.0, 0.01);  // median 1
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd / mean, 0.3, 0.01);  // coefficient of variation
}

TEST(Variation, ShiftedBoundariesKeepTheLayersInOrder) {
  const Scene s = prostate();
  const VariationSpec v = parseVariation("boundary:3", s);  // large beside the 2 mm skin
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Scene x = sampleScene(s, v, rng);
    EXPECT_EQ(validateScene(x), "");
    for (std::size_t l = 0; l < x.tissue.layers.size(); ++l) {
      EXPECT_GE(x.tissue.layers[l].x_end_mm - x.tissue.layers[l].x_start_mm, kMinSampledLayerThicknessMm - 1e-12);
      if (l + 1 < x.tissue.layers.size()) {
        EXPECT_EQ(x.tissue.layers[l].x_end_mm, x.tissue.layers[l + 1].x_start_mm);
      }
    }
    EXPECT_EQ(x.tissue.layers.front().x_start_mm, 0.0);
    EXPECT_EQ(x.tissue.layers.back().x_end_mm, 75.5);
  }
}

}  // namespace
}  // namespace needlelab
