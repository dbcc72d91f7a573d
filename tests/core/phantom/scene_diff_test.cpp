// How two scenes differ, in words, and the values a phantom accepts that carry no load
// (issue 23, item 3).
#include <gtest/gtest.h>

#include <algorithm>

#include "../sim/test_scenes.h"
#include "phantom/scene_diff.h"

namespace needlelab {
namespace {

bool has(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l == text; });
}

TEST(SceneDifferences, NamesEachChangedFieldWithBothValues) {
  const Scene now = testing::prostateScene();
  EXPECT_TRUE(sceneDifferences(now, now).empty());
  Scene was = now;
  Layer* prostate = nullptr;
  for (Layer& l : was.tissue.layers) {
    if (l.name == "prostate") prostate = &l;
  }
  ASSERT_NE(prostate, nullptr);
  const double mu_now = prostate->mu_pa;
  prostate->mu_pa = 1600.0;
  was.needle.youngs_modulus_mpa = 150000.0;
  const std::vector<std::string> d = sceneDifferences(was, now);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_TRUE(has(d, "prostate: μ 1600 Pa (now " + std::to_string(static_cast<int>(mu_now)) + " Pa)"))
      << d[0] << " / " << d[1];
  EXPECT_EQ(d[0].rfind("needle: ", 0), 0u) << d[0];
  EXPECT_NE(d[0].find("150000"), std::string::npos) << d[0];
  // A layer only then, one only now, and motion.
  Scene fewer = now;
  fewer.tissue.layers.back().name = "cyst";
  const std::vector<std::string> e = sceneDifferences(fewer, now);
  EXPECT_TRUE(has(e, "layer 'cyst' (not now)"));
  EXPECT_TRUE(has(e, "no layer '" + now.tissue.layers.back().name + "' (now one)"));
  Scene moving = now;
  LayerMotion drift;
  drift.layer = "prostate";
  drift.lateral_mm = 3.0;
  drift.from_depth_mm = 40.0;
  drift.to_depth_mm = 60.0;
  moving.motion.push_back(drift);
  EXPECT_TRUE(has(sceneDifferences(moving, now), "tissue motion differs"));
}

TEST(SceneWarnings, ALayerWithoutShearModulusCarriesNoLoad) {
  Scene s = testing::prostateScene();
  EXPECT_TRUE(sceneWarnings(s).empty());
  s.tissue.layers[1].mu_pa = 0.0;
  const std::vector<std::string> w = sceneWarnings(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind(s.tissue.layers[1].name + ": μ = 0 Pa, the layer carries no load", 0), 0u) << w[0];
}

}  // namespace
}  // namespace needlelab
