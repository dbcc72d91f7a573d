#include "io/session.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "control/plan.h"

namespace needlelab {
namespace {

Session sampleSession() {
  Session s;
  s.phantom = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  s.selected_target = 9;
  s.task = Task::kPathFollowing;
  s.controller = controllerByName("mech-50-exact");
  s.controller.max_steps = 77;
  const NeedleModel plant(s.phantom.scene);
  ControlRun run(plant, planTarget(plant, *s.phantom.findTarget(1)), Task::kPathFollowing,
                 controllerByName("data"));
  for (int i = 0; i < 4; ++i) run.step();
  RunTrace t;
  t.label = "target 1, data";
  t.target_id = 1;
  t.task = run.task();
  t.controller = "data";
  t.stop = run.stopReason();
  t.initial_inputs = run.initialInputs();
  t.steps = run.history();
  s.runs.push_back(t);
  return s;
}

TEST(SessionIo, RoundTripsEverything) {
  const Session a = sampleSession();
  const Session b = parseSession(sessionToJson(a), "roundtrip");
  EXPECT_EQ(sessionToJson(a), sessionToJson(b));
  EXPECT_EQ(b.selected_target, 9);
  EXPECT_EQ(b.controller.jacobian, JacobianSource::kModelExact);
  EXPECT_DOUBLE_EQ(b.controller.model_modulus_scale, 0.5);
  EXPECT_EQ(b.controller.max_steps, 77);
  ASSERT_EQ(b.runs.size(), 1u);
  ASSERT_EQ(b.runs[0].steps.size(), 4u);
  EXPECT_DOUBLE_EQ(b.runs[0].steps[3].y_after[1], a.runs[0].steps[3].y_after[1]);
  EXPECT_DOUBLE_EQ(b.runs[0].steps[2].inputs[2], a.runs[0].steps[2].inputs[2]);
}

TEST(SessionIo, DamagedFilesNameTheField) {
  const std::string good = sessionToJson(sampleSession());
  auto errorOf = [](const std::string& text) {
    try {
      (void)parseSession(text, "s.json");
    } catch (const SessionError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(errorOf(good.substr(0, good.size() / 2)).find("s.json: JSON syntax error"),
            std::string::npos);
  nlohmann::json j = nlohmann::json::parse(good);
  j["phantom"]["layers"][0]["mu_pa"] = -3;
  EXPECT_NE(errorOf(j.dump()).find("s.json: phantom.layers[0].mu_pa: must be >= 0"),
            std::string::npos)
      << errorOf(j.dump());
  j = nlohmann::json::parse(good);
  j["selected_target"] = 99;
  EXPECT_NE(errorOf(j.dump()).find("selected_target: no target with id 99"), std::string::npos);
  j = nlohmann::json::parse(good);
  j["runs"][0]["steps"][1] = {1, 2};
  EXPECT_NE(errorOf(j.dump()).find("runs[0].steps[1]: expected 16 numbers"), std::string::npos);
  j = nlohmann::json::parse(good);
  j["format"] = "something-else";
  EXPECT_NE(errorOf(j.dump()).find("format: not a NeedleLab session"), std::string::npos);
}

}  // namespace
}  // namespace needlelab
