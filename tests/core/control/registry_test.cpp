#include "control/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../sim/test_scenes.h"

namespace needlelab {
namespace {

TEST(Registry, ParsesTheStudysControllerNames) {
  EXPECT_EQ(controllerByName("data").kind, "data");
  EXPECT_TRUE(controllerByName("data").regulate);
  EXPECT_EQ(controllerByName("data-raw").kind, "data-raw");
  EXPECT_FALSE(controllerByName("data-raw").regulate);
  EXPECT_DOUBLE_EQ(controllerByName("mech+50").model_modulus_scale, 1.5);
  EXPECT_DOUBLE_EQ(controllerByName("mech-50").model_modulus_scale, 0.5);
  EXPECT_DOUBLE_EQ(controllerByName("mech*1.2").model_modulus_scale, 1.2);
  EXPECT_FALSE(controllerByName("mech+50").regulate);
  EXPECT_EQ(controllerByName("mech-50-exact").kind, "mech-exact");
  EXPECT_EQ(controllerByName("mech+50").kind, "mech");
  EXPECT_EQ(controllerByName("mech*0.7-exact").name, "mech*0.7-exact");
  for (const char* bad : {"broyden", "mech*", "mech*-1", "mech*abc", "", "mech*0x10", "mech*inf",
                          "mech-exact-exact", "Data"}) {
    try {
      (void)controllerByName(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown controller '" + std::string(bad) + "'"),
                std::string::npos);
      EXPECT_NE(std::string(e.what()).find("accepted:"), std::string::npos);
    }
  }
}

TEST(Registry, NamesRoundTripThroughTheirKind) {
  for (const char* name : {"data", "data-raw", "mech", "mech+50", "mech-50", "mech*1.2",
                           "mech*0.25-exact", "mech-exact", "mech+50-exact"}) {
    const ControllerSettings s = controllerByName(name);
    EXPECT_EQ(controllerName(s), name);
    const ControllerSettings again = controllerByName(controllerName(s));
    EXPECT_EQ(again.kind, s.kind);
    EXPECT_EQ(again.model_modulus_scale, s.model_modulus_scale);
  }
}

TEST(Registry, EveryKindParsesItsOwnNameAndBuildsAnEstimator) {
  const Scene scene = testing::prostateScene();
  ASSERT_GE(controllerKinds().size(), 4u);
  for (const ControllerKind& k : controllerKinds()) {
    ControllerSettings s;
    s.kind = k.id;
    const std::optional<ControllerSettings> parsed = k.parse(k.name_of(s));
    ASSERT_TRUE(parsed) << k.id;
    EXPECT_EQ(parsed->kind, k.id);
    EXPECT_EQ(findControllerKind(k.id), &k);
    EXPECT_NE(makeEstimator(*parsed, scene), nullptr) << k.id;
    // Only the data-driven kinds learn an estimate of their own.
    EXPECT_EQ(makeEstimator(*parsed, scene)->estimate() != nullptr, std::string(k.id).starts_with("data")) << k.id;
    EXPECT_NE(makeLaw(*parsed), nullptr) << k.id;
  }
  EXPECT_EQ(findControllerKind("magic"), nullptr);
  ControllerSettings bad;
  bad.kind = "magic";
  EXPECT_THROW((void)makeEstimator(bad, scene), std::invalid_argument);
}

TEST(Settings, EveryFieldIsListedOnceAndRangesAreChecked) {
  std::set<std::string> keys;
  for (const SettingField& f : controllerSettingFields()) EXPECT_TRUE(keys.insert(f.key).second) << f.key;
  EXPECT_EQ(keys.size(), 35u);
  EXPECT_EQ(validateControllerSettings(ControllerSettings{}), "");
  ControllerSettings s;
  s.goal_tolerance_mm = 0.0;
  EXPECT_NE(validateControllerSettings(s).find("controller.goal_tolerance_mm: 0 is outside"),
            std::string::npos);
  s = ControllerSettings{};
  s.kp[1] = std::nan("");
  EXPECT_NE(validateControllerSettings(s).find("controller.kp"), std::string::npos);
  s = ControllerSettings{};
  s.sensor = "x-ray";
  EXPECT_NE(validateControllerSettings(s).find("controller.sensor: unknown sensor 'x-ray'"),
            std::string::npos);
  s = ControllerSettings{};
  s.kind = "mech-ish";
  EXPECT_NE(validateControllerSettings(s).find("controller.kind"), std::string::npos);
}

TEST(ControllerRegistry, DisplayNamesAreForPeopleAndTellConstrainedRunsApart) {
  EXPECT_EQ(controllerDisplayName(controllerByName("data")), "data-driven, regulated");
  EXPECT_EQ(controllerDisplayName(controllerByName("data-raw")), "data-driven, unregulated");
  EXPECT_EQ(controllerDisplayName(controllerByName("mech-50")), "mechanics −50 %");
  EXPECT_EQ(controllerDisplayName(controllerByName("mech+50-exact")),
            "mechanics +50 %, linearised J");
  EXPECT_EQ(controllerDisplayName(controllerByName("mech")), "mechanics, true moduli");
  EXPECT_EQ(controllerDisplayName(controllerByName("mech*0.37")), "mechanics −63 %");
  EXPECT_EQ(controllerDisplayName(controllerByName("mech*0.3333")), "mechanics ×0.3333");
  ControllerSettings s = controllerByName("mech");
  s.min_stretch = 0.95;
  s.template_budget_mm = 2.0;
  EXPECT_EQ(controllerDisplayName(s), "mechanics, true moduli, λ ≥ 0.95, template ≤ 2 mm");
  EXPECT_EQ(runDisplayName(9, Task::kPathFollowing, controllerByName("mech-50")),
            "target 9 · path · mechanics −50 %");
}

}  // namespace
}  // namespace needlelab
