#include "control/plan.h"

#include <gtest/gtest.h>

#include "../sim/test_scenes.h"
#include "sim/insertion.h"
#include "test_targets.h"

namespace needlelab {
namespace {

using testing::prostateScene;
using testing::target;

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

}  // namespace
}  // namespace needlelab
