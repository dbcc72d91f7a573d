// The phantom file's `motion` array: optional, round trip, refusals by name.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "io/phantom_file.h"

namespace needlelab {
namespace {

nlohmann::json bundled() {
  std::ifstream in(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  return nlohmann::json::parse(in);
}

std::string errorOf(const nlohmann::json& j) {
  try {
    (void)parsePhantom(j.dump(), "moving.json");
  } catch (const PhantomError& e) {
    return e.what();
  }
  return "";
}

TEST(MotionFile, AbsentMeansStillAndIsNotWritten) {
  const Phantom p = parsePhantom(bundled().dump(), "still.json");
  EXPECT_TRUE(p.scene.motion.empty());
  EXPECT_FALSE(nlohmann::json::parse(phantomToJson(p)).contains("motion"));
}

TEST(MotionFile, EveryFieldRoundTrips) {
  nlohmann::json j = bundled();
  j["motion"] = {{{"layer", "prostate"}, {"lateral_mm", 3.0}, {"axial_mm", 2.5}, {"from_depth_mm", 40.0},
                  {"to_depth_mm", 60.0}},
                 {{"layer", "fat"}, {"lateral_mm", -0.75}}};
  const Phantom p = parsePhantom(j.dump(), "moving.json");
  ASSERT_EQ(p.scene.motion.size(), 2u);
  const LayerMotion& m = p.scene.motion[0];
  EXPECT_EQ(m.layer, "prostate");
  EXPECT_EQ(m.lateral_mm, 3.0);
  EXPECT_EQ(m.axial_mm, 2.5);
  EXPECT_EQ(m.from_depth_mm, 40.0);
  EXPECT_EQ(m.to_depth_mm, 60.0);
  EXPECT_EQ(p.scene.motion[1].axial_mm, 0.0);  // absent numbers are 0
  EXPECT_EQ(parsePhantom(phantomToJson(p), "again.json"), p);
}

TEST(MotionFile, ASupportRoundTripsInsteadOfLateral) {
  nlohmann::json j = bundled();
  j["motion"] = {{{"layer", "prostate"}, {"support_n_per_mm", 0.125}, {"axial_mm", 2.0},
                  {"from_depth_mm", 30.0}, {"to_depth_mm", 50.0}},
                 {{"layer", "fat"}, {"lateral_mm", -0.75}}};
  const Phantom p = parsePhantom(j.dump(), "elastic.json");
  ASSERT_EQ(p.scene.motion.size(), 2u);
  ASSERT_TRUE(p.scene.motion[0].supported());
  EXPECT_EQ(*p.scene.motion[0].support_n_per_mm, 0.125);
  EXPECT_EQ(p.scene.motion[0].axial_mm, 2.0);
  EXPECT_FALSE(p.scene.motion[1].supported());
  const nlohmann::json written = nlohmann::json::parse(phantomToJson(p));
  EXPECT_FALSE(written["motion"][0].contains("lateral_mm"));  // the support replaces it
  EXPECT_EQ(written["motion"][0]["support_n_per_mm"], 0.125);
  EXPECT_FALSE(written["motion"][1].contains("support_n_per_mm"));
  EXPECT_EQ(parsePhantom(phantomToJson(p), "again.json"), p);
}

TEST(MotionFile, BadSupportsAreRefusedByName) {
  auto with = [](nlohmann::json entry) {
    nlohmann::json j = bundled();
    j["motion"] = {std::move(entry)};
    return errorOf(j);
  };
  EXPECT_NE(with({{"layer", "prostate"}, {"support_n_per_mm", 1.0}, {"lateral_mm", 0.0}})
                .find("moving.json: motion[0].support_n_per_mm: a supported layer's lateral displacement is "
                      "solved from the needle's force: give lateral_mm or support_n_per_mm, not both"),
            std::string::npos);
  EXPECT_NE(with({{"layer", "prostate"}, {"support_n_per_mm", 0.0}})
                .find("motion[0].support_n_per_mm: 0 N/mm is outside (0, "),
            std::string::npos);
  EXPECT_NE(with({{"layer", "prostate"}, {"support_n_per_mm", -2.0}})
                .find("motion[0].support_n_per_mm: -2 N/mm is outside (0, "),
            std::string::npos);
  EXPECT_NE(with({{"layer", "prostate"}, {"support_n_per_mm", "stiff"}}).find("motion[0].support_n_per_mm: expected a number"),
            std::string::npos);
  EXPECT_NE(with({{"layer", "gland"}, {"support_n_per_mm", 1.0}}).find("motion[0].layer: no layer named 'gland'"),
            std::string::npos);
  nlohmann::json j = bundled();
  j["motion"] = {{{"layer", "prostate"}, {"support_n_per_mm", 1.0}}, {{"layer", "prostate"}, {"support_n_per_mm", 2.0}}};
  EXPECT_NE(errorOf(j).find("motion[1].layer: layer 'prostate' is already moved by motion[0]"), std::string::npos);
}

TEST(MotionFile, BadEntriesAreRefusedByName) {
  auto with = [](nlohmann::json motion) {
    nlohmann::json j = bundled();
    j["motion"] = std::move(motion);
    return errorOf(j);
  };
  const nlohmann::json ok = {{"layer", "prostate"}, {"lateral_mm", 3.0}};
  EXPECT_EQ(with({ok}), "");
  EXPECT_NE(with({{{"layer", "gland"}}}).find("moving.json: motion[0].layer: no layer named 'gland'"),
            std::string::npos);
  EXPECT_NE(with({ok, ok}).find("motion[1].layer: layer 'prostate' is already moved by motion[0]"),
            std::string::npos);
  EXPECT_NE(with({{{"layer", "prostate"}, {"from_depth_mm", 50}, {"to_depth_mm", 40}}})
                .find("motion[0].from_depth_mm: 50 mm is deeper than to_depth_mm 40"),
            std::string::npos);
  EXPECT_NE(with({{{"layer", "prostate"}, {"lateral_mm", "3"}}}).find("motion[0].lateral_mm: expected a number"),
            std::string::npos);
  EXPECT_NE(with({{{"layer", "prostate"}, {"lateral", 3}}}).find("motion[0].lateral: unknown field"),
            std::string::npos);
  EXPECT_NE(with({{{"lateral_mm", 3}}}).find("motion[0].layer: missing field"), std::string::npos);
  EXPECT_NE(with({{{"layer", "prostate"}, {"lateral_mm", 1e300}}}).find("motion[0].lateral_mm: 1e+300 is outside"),
            std::string::npos);
  EXPECT_NE(with(nlohmann::json::object()).find("motion: expected an array"), std::string::npos);
}

}  // namespace
}  // namespace needlelab
