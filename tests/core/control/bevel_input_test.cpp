// The bevel as a fourth controller input (issue 28): classic bevel steering (insert, bevel),
// hybrid steering (all four) and the input selection that names it.

#include <gtest/gtest.h>

#include <cmath>

#include "../sim/test_scenes.h"
#include "control/control_run.h"
#include "control/law.h"
#include "control/registry.h"
#include "support/law_fixtures.h"
#include "test_targets.h"

namespace needlelab {
namespace {

using testing::prostateScene;
using testing::target;

TEST(BevelInput, TheSelectionNamesItWithInsert) {
  std::string why;
  ASSERT_TRUE(parseInputSelection("insert,bevel", why)) << why;
  EXPECT_EQ(*parseInputSelection("insert,bevel", why), (AxisMask{true, false, false}));
  EXPECT_EQ(*parseInputSelection("bevel,insert,base,template", why), (AxisMask{true, true, true}));
  EXPECT_TRUE(selectsBevel("insert,bevel"));
  EXPECT_FALSE(selectsBevel("insert,base,template"));
  EXPECT_FALSE(parseInputSelection("bevel", why));
  EXPECT_NE(why.find("give insert with it"), std::string::npos) << why;
  EXPECT_FALSE(parseInputSelection("base,bevel", why));
  EXPECT_FALSE(parseInputSelection("insert,bevel,bevel", why));
  EXPECT_NE(why.find("twice"), std::string::npos) << why;
}

TEST(BevelInput, EveryControllerWithAModelOrDataTakesTheBevelInput) {
  for (const char* name : {"mpc", "mech", "data"}) {
    ControllerSettings s = controllerByName(name);
    s.inputs = "insert,base,template,bevel";
    EXPECT_FALSE(checkControllerSettings(s).has_value()) << name;
    s.inputs = "insert,bevel";
    EXPECT_FALSE(checkControllerSettings(s).has_value()) << name;
  }
}

TEST(BevelInput, TheLawResolvesTheFractionWithinZeroAndOne) {
  // Insertion and the bevel: the column pushes y up by 0.2 mm per step turned. An error
  // below the goal asks for a fraction; one far below is clamped at 1, one above at 0.
  ControllerSettings s = testing::unbounded();
  s.inputs = "insert,bevel";
  s.outputs = "x,y";
  const ResolvedRateLaw law(s);
  const Eigen::Matrix3d j = testing::wellConditioned();
  const Eigen::Vector3d column(0.0, 0.2, 0.004);
  const Inputs u(-150.0, 1.0, 1.0);
  auto stepFor = [&](double y_error) {
    const Eigen::Vector3d e(-1.0, y_error, 0.0);
    return law.step({j, e, u, -100.0, u, nullptr, 0, nullptr, nullptr, &column});
  };
  const LawStep some = stepFor(-0.1);  // tip 0.1 mm below: F = 0.1 / 0.2 minus x's share
  EXPECT_GT(some.bevel, 0.0);
  EXPECT_LT(some.bevel, 1.0);
  EXPECT_FALSE(some.bevel_limited);
  EXPECT_EQ(some.dx_applied[1], 0.0);
  EXPECT_EQ(some.dx_applied[2], 0.0);
  const LawStep far = stepFor(-5.0);
  EXPECT_EQ(far.bevel, 1.0);
  EXPECT_TRUE(far.bevel_limited);
  EXPECT_GT(far.bevel_raw, 1.0);
  const LawStep above = stepFor(0.5);
  EXPECT_EQ(above.bevel, 0.0);
  EXPECT_TRUE(above.bevel_limited);
  // Without the column the law cannot use the bevel.
  const LawStep none = law.step({j, Eigen::Vector3d(-1.0, -0.1, 0.0), u, -100.0, u});
  EXPECT_EQ(none.bevel, 0.0);
}

/// A target 1 mm above the straight insertion from the hole at 0 (the hole plan's straight
/// error +1 mm): only a bevel turned toward +y, a base or a template move reaches it.
TargetPlan aboveTheHolesInsertion(const NeedleModel& model) {
  const TargetPlan free = planTarget(model, target(1, 50.0, 0.0));
  return planTarget(model, target(1, 50.0, 1.0 + free.deflection_mm), 1.0, EntryMode::kHole);
}

class BevelSteering : public ::testing::TestWithParam<std::tuple<std::string, Task>> {};

TEST_P(BevelSteering, ReachesWithoutMovingBaseOrTemplate) {
  const auto& [name, task] = GetParam();
  const NeedleModel model(prostateScene());
  const TargetPlan plan = aboveTheHolesInsertion(model);
  ASSERT_NEAR(plan.straight_error_mm, 1.0, 1e-6);
  ControllerSettings s = controllerByName(name);
  s.inputs = "insert,bevel";
  s.outputs = "x,y";
  ControlRun run(model, plan, task, s);
  const StopReason stop = run.runToEnd();
  EXPECT_EQ(stop, StopReason::kGoalReached) << run.history().back().message;
  int turned_steps = 0;
  for (const StepRecord& r : run.history()) {
    // Base and template never move: exactly where they started.
    EXPECT_EQ(r.inputs[1], run.initialInputs()[1]) << "step " << r.step;
    EXPECT_EQ(r.inputs[2], run.initialInputs()[2]) << "step " << r.step;
    EXPECT_GE(r.bevel_fraction, 0.0);
    EXPECT_LE(r.bevel_fraction, 1.0);
    turned_steps += r.bevel_fraction > 0.0 ? 1 : 0;
  }
  EXPECT_GT(turned_steps, 0);
  EXPECT_GT(run.history().back().bevel_flips, 0);
  EXPECT_EQ(run.effort().flips, run.history().back().bevel_flips);
  EXPECT_DOUBLE_EQ(run.effort().p_bevel,
                   run.effort().flips * model.scene().bevel.flip_cost);
  EXPECT_EQ(run.effort().p_base, 0.0);
  // The same fractions on the plant without the controller: the tissue remembers them.
  const std::vector<StepRecord> first = run.history();
  run.reset();
  run.runToEnd();
  EXPECT_EQ(run.history(), first);
}

INSTANTIATE_TEST_SUITE_P(
    Controllers, BevelSteering,
    ::testing::Combine(::testing::Values("data", "mech+50", "mech-50", "mpc+50", "mpc-50"),
                       ::testing::Values(Task::kPathFollowing, Task::kPointStabilization)));

TEST(BevelSteering, ThePlantWithoutTheBevelInputNeverTurns) {
  // Shape manipulation (the default inputs) keeps the phantom's bevel at every step.
  const NeedleModel model(prostateScene());
  ControlRun run(model, aboveTheHolesInsertion(model), Task::kPointStabilization,
                 controllerByName("mech+50"));
  EXPECT_EQ(run.runToEnd(), StopReason::kGoalReached);
  for (const StepRecord& r : run.history()) {
    EXPECT_EQ(r.bevel_fraction, 0.0);
    EXPECT_EQ(r.bevel_orientation, 1);
    EXPECT_EQ(r.bevel_flips, 0);
  }
  EXPECT_EQ(run.effort().flips, 0);
}

TEST(BevelSteering, HybridUsesEveryInput) {
  const NeedleModel model(prostateScene());
  for (const char* name : {"mech+50", "mpc+50"}) {
    ControllerSettings s = controllerByName(name);
    s.inputs = "insert,base,template,bevel";
    ControlRun run(model, aboveTheHolesInsertion(model), Task::kPathFollowing, s);
    EXPECT_EQ(run.runToEnd(), StopReason::kGoalReached) << name << ": " << run.history().back().message;
    bool base_moved = false, turned = false;
    for (const StepRecord& r : run.history()) {
      base_moved = base_moved || r.inputs[1] != run.initialInputs()[1];
      turned = turned || r.bevel_fraction > 0.0;
    }
    EXPECT_TRUE(base_moved) << name;
    EXPECT_TRUE(turned) << name;
  }
}

}  // namespace
}  // namespace needlelab
