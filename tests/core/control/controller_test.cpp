#include "control/controller.h"

#include <gtest/gtest.h>

#include "control/plan.h"
#include "sim/insertion.h"
#include "support/compare.h"
#include "../sim/test_scenes.h"

namespace needlelab {
namespace {

using testing::prostateScene;

Target target(int id, double depth, double y) {
  Target t;
  t.id = id;
  t.depth_mm = depth;
  t.y_mm = y;
  return t;
}

TEST(Plan, EntryOffsetMakesTheStraightInsertionHitTheTarget) {
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, target(1, 40.0, -2.0));
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 40.0, plan.y_entry_mm, ws);
  EXPECT_NEAR(model.tip(ins.state)[1], -2.0, 1e-9);
  ASSERT_EQ(plan.waypoints.size(), 39u);  // 1, 2, ..., 39 mm
  EXPECT_NEAR(plan.waypoints.front()[0], 1.0, 1e-9);
  EXPECT_NEAR(plan.waypoints.back()[0], 39.0, 1e-9);
  EXPECT_NEAR(plan.goal[2], model.tip(ins.state)[2], 1e-10);
}

TEST(Plan, RejectsTargetsOutsideTheTissue) {
  const NeedleModel model(prostateScene());
  EXPECT_THROW((void)planTarget(model, target(1, 90.0, 0.0)), std::invalid_argument);
}

TEST(ControllerNames, ParseTheStudysControllers) {
  EXPECT_TRUE(controllerByName("data").regulate);
  EXPECT_FALSE(controllerByName("data-raw").regulate);
  EXPECT_DOUBLE_EQ(controllerByName("mech+50").model_modulus_scale, 1.5);
  EXPECT_DOUBLE_EQ(controllerByName("mech-50").model_modulus_scale, 0.5);
  EXPECT_DOUBLE_EQ(controllerByName("mech*1.2").model_modulus_scale, 1.2);
  EXPECT_EQ(controllerByName("mech-50-exact").jacobian, JacobianSource::kModelExact);
  EXPECT_EQ(controllerByName("mech+50").jacobian, JacobianSource::kModelCentralDifference);
  for (const char* bad : {"broyden", "mech*", "mech*-1", "mech*abc", ""}) {
    try {
      (void)controllerByName(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown controller"), std::string::npos);
    }
  }
}

TEST(Effort, MatchesAHandMadeTrajectory) {
  std::vector<StepRecord> h(3);
  h[0].inputs = Inputs(-169, 1.0, 1.0);
  h[1].inputs = Inputs(-168, 3.0, -0.5);
  h[2].inputs = Inputs(-167, 0.5, 1.2);
  const Effort e = effort(Inputs(-170, 1.0, 1.0), h, 50.0);
  EXPECT_DOUBLE_EQ(e.p_base, 2.0 / 50.0 * 100.0);
  EXPECT_DOUBLE_EQ(e.p_template, 1.5 / 50.0 * 100.0);
}

TEST(Broyden, SecantConditionHoldsAfterEveryUpdate) {
  const NeedleModel model(prostateScene());
  ControlRun run(model, planTarget(model, target(1, 30.0, -0.5)), Task::kPointStabilization,
                 controllerByName("data"));
  for (int i = 0; i < 15 && !run.finished(); ++i) {
    const StepRecord& r = run.step();
    const Eigen::Vector3d dx = r.inputs - (i == 0 ? run.initialInputs() : run.history()[i - 1].inputs);
    const Eigen::Vector3d dy = r.y_after - r.y;
    EXPECT_TRUE(testing::compareMatrices(run.broydenJacobian() * dx, dy, 1e-10)) << "step " << i;
  }
}

TEST(Broyden, ConvergesOnALinearPlant) {
  // No tissue: the tip is linear in the inputs, and Broyden's estimate reaches the goal
  // and learns the lateral columns.
  Scene scene = prostateScene();
  scene.tissue.layers = {{"inert", 0.0, 100.0, 0.0, 1.0, 50.0}};
  const NeedleModel model(scene);
  TargetPlan plan = planTarget(model, target(1, 30.0, 0.0));
  plan.goal[1] = 2.0;  // off the straight path: needs lateral motion
  ControlRun run(model, plan, Task::kPointStabilization, controllerByName("data-raw"));
  EXPECT_EQ(run.runToEnd(), StopReason::kGoalReached);
  EXPECT_LE(run.history().back().err_mm, 0.25);
  EXPECT_GT(run.effort().p_base + run.effort().p_template, 1.0);  // it had to steer
  EXPECT_NEAR(run.broydenJacobian()(0, 0), 1.0, 1e-9);  // x_tip = x_base + L
}

class ReachesNearbyTarget : public ::testing::TestWithParam<std::tuple<std::string, Task>> {};

TEST_P(ReachesNearbyTarget, WithinTheGoalTolerance) {
  const auto& [name, task] = GetParam();
  const NeedleModel model(prostateScene());
  TargetPlan plan = planTarget(model, target(3, 35.0, -1.2));
  ControlRun run(model, plan, task, controllerByName(name));
  EXPECT_EQ(run.runToEnd(), StopReason::kGoalReached) << run.history().back().message;
  EXPECT_LE(run.history().back().err_mm, 0.25);
  EXPECT_LT(run.history().size(), 80u);
  // The effort metric is non-negative and small for a planned, nearby target.
  EXPECT_LT(run.effort().p_base, 15.0);
  // Reset returns to the start configuration.
  run.reset();
  EXPECT_TRUE(run.history().empty());
  EXPECT_TRUE(testing::compareMatrices(run.plantState().inputs, run.initialInputs(), 0.0));
}

INSTANTIATE_TEST_SUITE_P(
    Controllers, ReachesNearbyTarget,
    ::testing::Combine(::testing::Values("data", "data-raw", "mech+50", "mech-50", "mech-exact"),
                       ::testing::Values(Task::kPathFollowing, Task::kPointStabilization)));

TEST(ControlRun, ReportsSaturation) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("data");
  s.regulation_bound_mm = 0.01;
  TargetPlan plan = planTarget(model, target(1, 30.0, -1.0));
  plan.goal[1] = 3.0;  // far off the nominal path: large lateral corrections
  ControlRun run(model, plan, Task::kPointStabilization, s);
  bool clipped = false, regulated = false;
  for (int i = 0; i < 20 && !run.finished(); ++i) {
    const StepRecord& r = run.step();
    clipped = clipped || r.insertion_clipped;
    regulated = regulated || r.regulated;
    if (r.regulated) {
      EXPECT_LE(std::max(std::abs(r.dx_applied[1]), std::abs(r.dx_applied[2])), 0.01 + 1e-12);
    }
    EXPECT_LE(std::abs(r.dx_applied[0]), 1.0 + 1e-12);
  }
  EXPECT_TRUE(clipped);
  EXPECT_TRUE(regulated);
}

TEST(ControlRun, StopsAtTheStepLimit) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("mech");
  s.max_steps = 5;
  ControlRun run(model, planTarget(model, target(1, 40.0, -1.8)), Task::kPathFollowing, s);
  EXPECT_EQ(run.runToEnd(), StopReason::kStepLimit);
  EXPECT_EQ(run.history().size(), 5u);
  EXPECT_FALSE(run.history().back().message.empty());
}

}  // namespace
}  // namespace needlelab
