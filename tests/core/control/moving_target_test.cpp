// The controllers' goal in a moving tissue is the moved target (issue 27).
#include <gtest/gtest.h>

#include <cmath>

#include "../sim/test_scenes.h"
#include "control/control_run.h"
#include "control/registry.h"
#include "test_targets.h"

namespace needlelab {
namespace {

Scene drifting(double lateral_mm, double axial_mm, double from, double to) {
  Scene s = testing::prostateScene();
  LayerMotion m;
  m.layer = "prostate";
  m.lateral_mm = lateral_mm;
  m.axial_mm = axial_mm;
  m.from_depth_mm = from;
  m.to_depth_mm = to;
  s.motion = {m};
  return s;
}

TEST(MovingTarget, PointStabilisationAimsAtTheMovedTarget) {
  const NeedleModel model(drifting(2.0, 3.0, 25.0, 45.0));
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -3.6));
  // The plan is made on the tissue as planned.
  EXPECT_EQ(plan, planTarget(NeedleModel(testing::prostateScene()), testing::target(9, 60.0, -3.6)));
  for (const char* name : {"mech+50", "data", "mpc+50"}) {
    ControlRun run(model, plan, Task::kPointStabilization, controllerByName(name));
    ASSERT_EQ(run.runToEnd(), StopReason::kGoalReached) << name << ": " << run.message();
    // The goal moved with the prostate, fully displaced once the tip is past 45 mm.
    EXPECT_DOUBLE_EQ(run.goal()[0], 63.0);
    EXPECT_DOUBLE_EQ(run.goal()[1], -1.6);
    const TipState tip = run.history().back().y_after;
    EXPECT_LE(std::hypot(tip[0] - 63.0, tip[1] + 1.6), 0.25) << name;
    // ... which is not where the plan put it.
    EXPECT_GT(std::hypot(tip[0] - 60.0, tip[1] + 3.6), 3.0) << name;
    // Every record after the ramp reports the prostate's displacement.
    ASSERT_EQ(run.history().back().motion.size(), 1u);
    EXPECT_EQ(run.history().back().motion[0].layer, "prostate");
    EXPECT_DOUBLE_EQ(run.history().back().motion[0].lateral_mm, 2.0);
    EXPECT_DOUBLE_EQ(run.history().back().motion[0].axial_mm, 3.0);
  }
}

TEST(MovingTarget, TheOpenLoopInsertionFollowsThePlanAndMissesTheMovedTarget) {
  const NeedleModel still(testing::prostateScene());
  const NeedleModel model(drifting(2.0, 0.0, 25.0, 45.0));
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -3.6));
  ControlRun open(model, plan, Task::kPointStabilization, controllerByName("none"));
  open.runToEnd();
  ControlRun reference(still, plan, Task::kPointStabilization, controllerByName("none"));
  reference.runToEnd();
  // It stops at the planned depth, dragged toward the drift by less than the drift.
  const TipState tip = open.history().back().y_after;
  EXPECT_NEAR(tip[0], 60.0, 1e-9);
  const double dragged = tip[1] - reference.history().back().y_after[1];
  EXPECT_GT(dragged, 0.2);
  EXPECT_LT(dragged, 2.0);
  EXPECT_GT(open.history().back().err_mm, 0.5);
}

}  // namespace
}  // namespace needlelab
