#include "control/estimators/broyden.h"

#include <gtest/gtest.h>

#include "../../sim/test_scenes.h"
#include "../test_targets.h"
#include "control/control_run.h"
#include "control/registry.h"
#include "support/compare.h"

namespace needlelab {
namespace {

using testing::prostateScene;
using testing::target;

TEST(Broyden, SecantConditionHoldsAfterEveryUpdate) {
  const NeedleModel model(prostateScene());
  ControlRun run(model, planTarget(model, target(1, 30.0, -0.5)), Task::kPointStabilization,
                 controllerByName("data"));
  for (int i = 0; i < 15 && !run.finished(); ++i) {
    const StepRecord& r = run.step();
    const Eigen::Vector3d dx = r.inputs - (i == 0 ? run.initialInputs() : run.history()[i - 1].inputs);
    const Eigen::Vector3d dy = r.y_meas - r.y;
    EXPECT_TRUE(testing::compareMatrices(*run.estimatedJacobian() * dx, dy, 1e-10)) << "step " << i;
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
  EXPECT_NEAR((*run.estimatedJacobian())(0, 0), 1.0, 1e-9);      // x_tip = x_base + L
}

TEST(Broyden, ExploratoryMovesLeaveThePlantAtTheStart) {
  const NeedleModel model(prostateScene());
  Plant plant(model);
  plant.reset(0.3);
  const SimState start = plant.state();
  BroydenEstimator b(controllerByName("data"));
  bool moved = false;
  std::string why;
  ASSERT_TRUE(b.reset(plant, [&](TipState& y) { y = plant.tip(); return true; }, moved, why)) << why;
  EXPECT_TRUE(moved);
  EXPECT_TRUE(testing::compareMatrices(plant.inputs(), start.inputs, 0.0));
  // J⁽⁰⁾'s columns are the finite differences of the three probes.
  EXPECT_NEAR((*b.estimate())(0, 0), 1.0, 1e-9);
  EXPECT_LT((*b.estimate())(1, 1), 0.0);  // the base lever: moving it up swings the tip down
  EXPECT_GT((*b.estimate())(1, 2), 1.0);  // the template lever
  // No move, no update.
  const Eigen::Matrix3d before = *b.estimate();
  b.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1));
  EXPECT_TRUE(testing::compareMatrices(*b.estimate(), before, 0.0));
}

}  // namespace
}  // namespace needlelab
