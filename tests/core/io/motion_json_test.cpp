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
