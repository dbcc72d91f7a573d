#include "io/session_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "control/control_run.h"
#include "control/registry.h"
#include "io/phantom_file.h"
#include "support/fixtures.h"

namespace needlelab {
namespace {

std::string errorOf(const std::string& text) {
  try {
    (void)parseSession(text, "s.json");
  } catch (const SessionError& e) {
    return e.what();
  }
  return "";
}

TEST(SessionFile, EveryFieldRoundTrips) {
  // Structs compared, not text: every controller setting, every step field (the Jacobian,
  // Δx, the saturation flags, an infinite condition number) and the kept runs' settings.
  const Session a = testing::everyFieldSession();
  const Session b = parseSession(sessionToJson(a), "roundtrip");
  EXPECT_EQ(b.controller, a.controller);
  ASSERT_EQ(b.runs.size(), 1u);
  EXPECT_EQ(b.runs[0].steps, a.runs[0].steps);
  EXPECT_EQ(b.runs[0].controller, a.runs[0].controller);
  EXPECT_EQ(b, a);
  EXPECT_EQ(b.phantom.planning.entry, EntryMode::kHole);  // the session's phantom carries it
}

TEST(SessionFile, ARealRunRoundTrips) {
  Session s;
  s.phantom = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  s.selected_target = 9;
  s.controller = controllerByName("mech-50-exact");
  const NeedleModel plant(s.phantom.scene);
  ControlRun run(plant, planTarget(plant, *s.phantom.findTarget(1)), Task::kPathFollowing,
                 controllerByName("data"));
  for (int i = 0; i < 4; ++i) run.step();
  RunTrace t;
  t.label = "target 1, data";
  t.target_id = 1;
  t.task = run.task();
  t.controller = run.settings();
  t.stop = run.stopReason();
  t.initial_inputs = run.initialInputs();
  t.steps = run.history();
  s.runs.push_back(t);
  EXPECT_EQ(parseSession(sessionToJson(s), "roundtrip"), s);
}

// Issue 23: the study's and the campaign's tables are kept in the session; a session without
// them is written as before (no key), and a damaged table is left out, said naming the field,
// with everything else read.
TEST(SessionFile, TheStudyAndCampaignTablesRoundTrip) {
  Session s;
  s.phantom = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  s.selected_target = 9;
  const std::string without = sessionToJson(s);
  EXPECT_EQ(without.find("\"study\""), std::string::npos);
  EXPECT_EQ(without.find("\"campaign\""), std::string::npos);
  s.study = {{9, 61.25, -3.5, Task::kPointStabilization, "mech+50", 1.0 / 3.0, std::nullopt, StopReason::kGoalReached},
             {9, 61.25, -3.5, Task::kPathFollowing, "mech*0.25-exact", 2.75, 0.125, StopReason::kSafetyAbort}};
  CampaignResultRow c;
  c.target_id = 8;
  c.task = Task::kPathFollowing;
  c.controller = "none";
  c.n = 50;
  c.success_rate = 0.98;
  c.hit_rate = 0.5;
  c.pass_distance_p50_mm = 1.0 / 7.0;
  c.pass_distance_p95_mm = 4.25;
  c.p_base_p95 = 0.0;
  c.p_template_p95 = std::numeric_limits<double>::quiet_NaN();  // no sample gave one: null
  c.min_stretch_p05 = 0.91;
  s.campaign = {c};
  const std::string text = sessionToJson(s);
  Session back = parseSession(text, "roundtrip");
  ASSERT_EQ(back.campaign.size(), 1u);
  EXPECT_TRUE(std::isnan(back.campaign[0].p_template_p95));
  back.campaign[0].p_template_p95 = s.campaign[0].p_template_p95 = 0.0;  // NaN ≠ NaN
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.study, s.study);

  // A damaged table: refused, naming the field, by the strict reader; left out and said by
  // the window's, which keeps the rest (the phantom, the selection, the other table).
  nlohmann::json doc = nlohmann::json::parse(text);
  doc["study"][1]["p_base"] = "a lot";
  std::vector<std::string> problems;
  const Session kept = parseSession(doc.dump(), "s.json", &problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("s.json: study[1].p_base: expected a number, got string"), std::string::npos) << problems[0];
  EXPECT_TRUE(kept.study.empty());
  ASSERT_EQ(kept.campaign.size(), 1u);
  EXPECT_EQ(kept.campaign[0].controller, "none");
  EXPECT_EQ(kept.selected_target, 9);
  EXPECT_EQ(kept.phantom, s.phantom);
  EXPECT_NE(errorOf(doc.dump()).find("study[1].p_base"), std::string::npos) << errorOf(doc.dump());
  doc = nlohmann::json::parse(text);
  doc["campaign"][0].erase("n");
  problems.clear();
  EXPECT_EQ(parseSession(doc.dump(), "s.json", &problems).study, s.study);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("campaign[0].n: missing field"), std::string::npos) << problems[0];
  doc["campaign"] = "rows";
  problems.clear();
  (void)parseSession(doc.dump(), "s.json", &problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("campaign: expected an array"), std::string::npos) << problems[0];
}

TEST(SessionFile, ReadsVersion1AndRefusesNewerVersions) {
  // A session as the first version wrote it: 10 controller settings, positional steps.
  nlohmann::json v1;
  v1["format"] = "needlelab-session";
  v1["version"] = 1;
  v1["phantom"] = nlohmann::json::parse(phantomToJson(loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json")));
  v1["phantom"].erase("version");
  v1["selected_target"] = 9;
  v1["task"] = "point";
  v1["controller"] = {{"name", "mech*1.5"},        {"jacobian", "central-difference"},
                      {"kp", {0.5, 1.0, 0.1}},     {"regulate", true},
                      {"regulation_bound_mm", 0.5}, {"model_modulus_scale", 1.5},
                      {"max_insertion_step_mm", 1}, {"lateral_limit_mm", 40},
                      {"goal_tolerance_mm", 0.25},  {"max_steps", 400}};
  v1["runs"] = {{{"label", "T9 mech*1.5"},
                 {"target", 9},
                 {"task", "point"},
                 {"controller", "mech*1.5"},
                 {"stop", "goal"},
                 {"initial_inputs", {-170, -3.5, -3.5}},
                 {"steps", {{0, 0, -3.5, 0, 69, -4.5, -0.06, -169, -3.6, -3.4, 1, -3.51, -0.001, 68.0, 140.0, 0.99}}}}};
  const Session s = parseSession(v1.dump(), "v1.json");
  EXPECT_EQ(s.controller.kind, "mech");
  EXPECT_DOUBLE_EQ(s.controller.model_modulus_scale, 1.5);
  EXPECT_FALSE(s.controller.regulate);  // version 1 regulated only data-driven controllers
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.runs[0].controller.kind, "mech");
  ASSERT_EQ(s.runs[0].steps.size(), 1u);
  EXPECT_DOUBLE_EQ(s.runs[0].steps[0].y_after[1], -3.51);
  EXPECT_DOUBLE_EQ(s.runs[0].steps[0].condition, 140.0);
  EXPECT_EQ(s.runs[0].stop, StopReason::kGoalReached);

  nlohmann::json newer = nlohmann::json::parse(sessionToJson(testing::everyFieldSession()));
  newer["version"] = kSessionFormatVersion + 1;
  EXPECT_NE(errorOf(newer.dump()).find("version: format version " +
                                       std::to_string(kSessionFormatVersion + 1) +
                                       " was written by a newer NeedleLab"),
            std::string::npos)
      << errorOf(newer.dump());
}

TEST(SessionFile, DamagedFilesNameTheField) {
  const std::string good = sessionToJson(testing::everyFieldSession());
  EXPECT_NE(errorOf(good.substr(0, good.size() / 2)).find("s.json: JSON syntax error"),
            std::string::npos);
  auto withChange = [&](const auto& change) {
    nlohmann::json j = nlohmann::json::parse(good);
    change(j);
    return errorOf(j.dump());
  };
  EXPECT_NE(withChange([](auto& j) { j["phantom"]["layers"][0]["mu_pa"] = -3; })
                .find("s.json: phantom.layers[0].mu_pa: must be >= 0"),
            std::string::npos);
  EXPECT_NE(withChange([](auto& j) {
              j["phantom"]["planning"]["entry"] = "nearest";
            }).find("s.json: phantom.planning.entry: unknown entry 'nearest'"),
            std::string::npos);
  EXPECT_NE(withChange([](auto& j) { j["selected_target"] = 99; })
                .find("selected_target: no target with id 99"),
            std::string::npos);
  EXPECT_NE(withChange([](auto& j) { j["runs"][0]["steps"][1].erase("jacobian"); })
                .find("runs[0].steps[1].jacobian: missing field"),
            std::string::npos);
  EXPECT_NE(withChange([](auto& j) { j["format"] = "something-else"; })
                .find("format: not a NeedleLab session"),
            std::string::npos);
  // An unknown stop reason was silently read as "running"; now it is refused.
  const std::string stop = withChange([](auto& j) { j["runs"][0]["stop"] = "exploded"; });
  EXPECT_NE(stop.find("runs[0].stop: unknown stop reason \"exploded\""), std::string::npos) << stop;
  EXPECT_NE(withChange([](auto& j) { j["runs"][0]["steps"][0]["stop"] = "later"; })
                .find("runs[0].steps[0].stop: unknown stop reason"),
            std::string::npos);
  // Controller settings: unknown keys, unknown kinds and values out of range are named.
  EXPECT_NE(withChange([](auto& j) { j["controller"]["kpp"] = 1; }).find("controller.kpp: unknown field"),
            std::string::npos);
  EXPECT_NE(withChange([](auto& j) { j["controller"]["kind"] = "magic"; })
                .find("controller.kind: unknown controller kind 'magic'"),
            std::string::npos);
  const std::string range = withChange([](auto& j) { j["controller"]["max_steps"] = 0; });
  EXPECT_NE(range.find("controller.max_steps: 0 is outside [1, 1e+06]"), std::string::npos) << range;
  EXPECT_NE(withChange([](auto& j) { j["runs"][0]["controller"]["goal_tolerance_mm"] = -1; })
                .find("runs[0].controller.goal_tolerance_mm"),
            std::string::npos);
  // The target sensor (issue 27) by name.
  const std::string target = withChange([](auto& j) { j["controller"]["target_sensor"] = "sonar:1"; });
  EXPECT_NE(target.find("controller.target_sensor: unknown target sensor 'sonar:1'"), std::string::npos)
      << target;
  EXPECT_NE(withChange([](auto& j) { j["runs"][0]["controller"]["target_sensor"] = "ultrasound:-1"; })
                .find("runs[0].controller.target_sensor: target sensor 'ultrasound:-1': S must be > 0 mm"),
            std::string::npos);
  EXPECT_NE(withChange([](auto& j) { j["typo"] = 1; }).find("s.json: typo: unknown field"),
            std::string::npos);
}

}  // namespace
}  // namespace needlelab
