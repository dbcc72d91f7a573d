#include "control/control_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../sim/test_scenes.h"
#include "control/registry.h"
#include "support/compare.h"
#include "test_targets.h"

namespace needlelab {
namespace {

using testing::prostateScene;
using testing::target;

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
  // Every step records the true tip and the measurement (the ideal sensor: equal).
  for (const StepRecord& r : run.history()) {
    EXPECT_TRUE(r.measured);
    EXPECT_TRUE(testing::compareMatrices(r.y_meas, r.y_after, 0.0));
    EXPECT_TRUE(testing::compareMatrices(r.y, r.y_true, 0.0));
  }
  // Reset returns to the start configuration and replays the run exactly.
  const std::vector<StepRecord> first = run.history();
  run.reset();
  EXPECT_TRUE(run.history().empty());
  EXPECT_TRUE(testing::compareMatrices(run.plantState().inputs, run.initialInputs(), 0.0));
  run.runToEnd();
  EXPECT_EQ(run.history(), first);
}

INSTANTIATE_TEST_SUITE_P(
    Controllers, ReachesNearbyTarget,
    ::testing::Combine(::testing::Values("data", "data-raw", "mech+50", "mech-50", "mech-exact"),
                       ::testing::Values(Task::kPathFollowing, Task::kPointStabilization)));

TEST(Effort, MatchesAHandMadeTrajectory) {
  std::vector<StepRecord> h(3);
  h[0].inputs = Inputs(-169, 1.0, 1.0);
  h[1].inputs = Inputs(-168, 3.0, -0.5);
  h[2].inputs = Inputs(-167, 0.5, 1.2);
  const Effort e = effort(Inputs(-170, 1.0, 1.0), h, 50.0);
  EXPECT_DOUBLE_EQ(e.p_base, 2.0 / 50.0 * 100.0);
  EXPECT_DOUBLE_EQ(e.p_template, 1.5 / 50.0 * 100.0);
}

TEST(Effort, AnInputThatDoesNothingHasNone) {
  // The template disabled: a template moved off the needle has no effort (it reported tens of
  // %). Whether the data-driven controller moves it here depends on the solver's last bits
  // (its probe of the template sees nothing but rounding noise), so the run's history gets a
  // template that moves by hand.
  Scene scene = prostateScene();
  scene.needle_template.enabled = false;
  const NeedleModel model(scene);
  TargetPlan plan = planTarget(model, target(3, 35.0, -1.2));
  ControlRun run(model, plan, Task::kPointStabilization, controllerByName("data"));
  run.runToEnd();
  ASSERT_FALSE(run.history().empty());
  std::vector<StepRecord> history = run.history();
  const double moved = 1.5;
  for (std::size_t i = 0; i < history.size(); ++i) {
    history[i].inputs[2] = run.initialInputs()[2] + (i % 2 == 0 ? moved : -0.5);
  }
  const Effort e = effort(run.initialInputs(), history, plan.goal[0], &model);
  EXPECT_FALSE(e.template_held);
  EXPECT_EQ(e.p_template, 0.0) << "the template moved " << moved << " mm off the needle";
  EXPECT_EQ(run.effort().p_template, 0.0);  // whatever the run did with it
  // Without the model (a bare history) every step counts, as before.
  const Effort bare = effort(run.initialInputs(), history, plan.goal[0]);
  EXPECT_TRUE(bare.template_held);
  EXPECT_DOUBLE_EQ(bare.p_template, moved / plan.goal[0] * 100.0);
  // With the template on the needle nothing changes.
  const NeedleModel held(prostateScene());
  ControlRun on(held, planTarget(held, target(3, 35.0, -1.2)), Task::kPointStabilization,
                controllerByName("data"));
  on.runToEnd();
  EXPECT_TRUE(on.effort().template_held);
  EXPECT_EQ(on.effort().p_template,
            effort(on.initialInputs(), on.history(), on.plan().goal[0]).p_template);
}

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
  EXPECT_EQ(run.message(), run.history().back().message);
}

TEST(ControlRun, AbortsWhenTheTissueIsOverCompressed) {
  // A safety stretch the pre-compressed contact points already violate.
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("mech+50");
  s.safety_min_stretch = 0.9999;
  ControlRun run(model, planTarget(model, target(1, 40.0, -1.8)), Task::kPointStabilization, s);
  EXPECT_EQ(run.runToEnd(), StopReason::kSafetyAbort);
  EXPECT_LT(run.history().back().min_stretch, 0.9999);
  EXPECT_NE(run.message().find("tissue over-compressed"), std::string::npos) << run.message();
}

TEST(ControlRun, AbortsWhenTheTipOvershootsTheGoalDepth) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("mech");
  s.max_overshoot_mm = 0.0;
  s.kp[0] = 1.9;  // the insertion overshoots the goal depth
  TargetPlan plan = planTarget(model, target(1, 10.5, -0.2));
  plan.goal[1] += 5.0;  // far off laterally: not reached before the depth is passed
  ControlRun run(model, plan, Task::kPointStabilization, s);
  EXPECT_EQ(run.runToEnd(), StopReason::kSafetyAbort);
  EXPECT_NE(run.message().find("passed the goal depth"), std::string::npos) << run.message();
}

TEST(ControlRun, UsesDampedLeastSquaresPastTheConditionBound) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("mech");
  s.condition_bound = 2.0;  // every J of this needle is worse conditioned than that
  ControlRun run(model, planTarget(model, target(1, 35.0, -1.0)), Task::kPathFollowing, s);
  for (int i = 0; i < 5; ++i) {
    const StepRecord& r = run.step();
    EXPECT_TRUE(r.damped) << "step " << i;
    EXPECT_GT(r.condition, 2.0);
  }
}

TEST(ControlRun, HoldsTheLateralWorkspace) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("data-raw");
  s.lateral_limit_mm = 0.8;
  TargetPlan plan = planTarget(model, target(1, 35.0, -1.0));
  plan.goal[1] = 6.0;  // needs more than the workspace allows
  ControlRun run(model, plan, Task::kPointStabilization, s);
  run.runToEnd();
  bool limited = false;
  for (const StepRecord& r : run.history()) {
    limited = limited || r.lateral_limited;
    EXPECT_LE(std::abs(r.inputs[1]), 0.8 + 1e-12);
    EXPECT_LE(std::abs(r.inputs[2]), 0.8 + 1e-12);
  }
  EXPECT_TRUE(limited);
  EXPECT_NE(run.stopReason(), StopReason::kGoalReached);
}

TEST(ControlRun, ReportsASolverFailureInTheMiddleOfARun) {
  // The plant's tissue starts 5 mm deep and its solver may iterate once: the needle moves
  // freely through the air, then the first step into tissue cannot converge.
  Scene hard = prostateScene();
  for (Layer& l : hard.tissue.layers) {
    l.x_start_mm += 5.0;
    l.x_end_mm += 5.0;
  }
  hard.solver.max_newton_iterations = 1;  // a linear (tissue-free) solve needs one
  hard.solver.max_halvings = 0;
  hard.solver.residual_tol = 1e-14;
  const NeedleModel plant(hard);
  const NeedleModel nominal(prostateScene());
  ControlRun run(plant, planTarget(nominal, target(1, 30.0, -0.6)), Task::kPathFollowing,
                 controllerByName("mech"), &nominal.scene());
  EXPECT_EQ(run.runToEnd(), StopReason::kSolverFailure);
  ASSERT_GT(run.history().size(), 3u);  // it got through the air first
  EXPECT_GT(run.history().back().inputs[0] + plant.lengthMm(), 4.0);
  EXPECT_EQ(run.history().back().stop, StopReason::kSolverFailure);
  EXPECT_NE(run.message().find("plant:"), std::string::npos) << run.message();
  // A stopped run does not move again.
  const StepRecord last = run.history().back();
  EXPECT_EQ(run.step(), last);
}

TEST(ControlRun, RefusesInvalidSettings) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("data");
  s.max_steps = 0;
  EXPECT_THROW(ControlRun(model, planTarget(model, target(1, 30.0, -0.6)), Task::kPathFollowing, s),
               std::invalid_argument);
}

/// An external law that proposes a fixed move, or the resolved-rate step, or fails.
class TestExternalLaw final : public ExternalLaw {
 public:
  enum Mode { kFixed, kResolvedRate, kFailAtStep2 };
  TestExternalLaw(const ControllerSettings& s, Mode mode, Eigen::Vector3d fixed = Eigen::Vector3d::Zero())
      : ExternalLaw(s), mode_(mode), fixed_(std::move(fixed)), resolved_(s) {}

 protected:
  bool propose(const LawInput& in, Eigen::Vector3d& dx, std::string& why) const override {
    switch (mode_) {
      case kFixed: dx = fixed_; return true;
      case kResolvedRate: dx = resolved_.step(in.jacobian, in.error, in.inputs).dx_raw; return true;
      case kFailAtStep2:
        if (in.step == 2) {
          why = "the law gave up";
          return false;
        }
        dx = Eigen::Vector3d(1.0, 0.0, 0.0);
        return true;
    }
    return false;
  }

 private:
  Mode mode_;
  Eigen::Vector3d fixed_;
  ResolvedRateLaw resolved_;
};

TEST(ControlRun, AnExternalLawProposingTheResolvedRateStepIsTheBuiltInRun) {
  // The run regulates and bounds an external law's move as the built-in law's Δx_raw, so
  // proposing that Δx_raw replays the built-in run exactly (data: regulated; mech: not).
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, target(3, 35.0, -1.2));
  for (const char* name : {"data", "mech"}) {
    const ControllerSettings s = controllerByName(name);
    ControlRun builtin(model, plan, Task::kPointStabilization, s);
    builtin.runToEnd();
    ControlRun external(model, plan, Task::kPointStabilization, s, nullptr,
                        std::make_unique<TestExternalLaw>(s, TestExternalLaw::kResolvedRate));
    external.runToEnd();
    ASSERT_EQ(external.history().size(), builtin.history().size()) << name;
    EXPECT_EQ(external.stopReason(), StopReason::kGoalReached) << name;
    for (std::size_t i = 0; i < builtin.history().size(); ++i) {
      const StepRecord& a = builtin.history()[i];
      const StepRecord& b = external.history()[i];
      EXPECT_TRUE(testing::compareMatrices(a.inputs, b.inputs, 0.0)) << name << " step " << i;
      EXPECT_EQ(a.err_mm, b.err_mm) << name << " step " << i;
      EXPECT_EQ(a.regulated, b.regulated);
      EXPECT_EQ(a.insertion_clipped, b.insertion_clipped);
    }
  }
}

TEST(ControlRun, AnExternalLawsMovesKeepTheSettingsLimits) {
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, target(1, 35.0, -1.0));
  ControllerSettings s = controllerByName("data");  // regulated to 0.5 mm per step
  s.base_budget_mm = 0.8;
  s.lateral_limit_mm = 1.5;
  ControlRun run(model, plan, Task::kPointStabilization, s, nullptr,
                 std::make_unique<TestExternalLaw>(s, TestExternalLaw::kFixed, Eigen::Vector3d(5.0, 2.0, -4.0)));
  const Inputs u0 = run.initialInputs();
  const StepRecord first = run.step();
  EXPECT_TRUE(first.insertion_clipped && first.regulated);
  EXPECT_DOUBLE_EQ(first.dx_applied[0], 1.0);
  EXPECT_NEAR(first.dx_applied[1], 0.25, 1e-12);  // 2 and −4 scaled by 0.5/4
  EXPECT_NEAR(first.dx_applied[2], -0.5, 1e-12);
  EXPECT_TRUE(testing::compareMatrices(first.dx_raw, Eigen::Vector3d(5.0, 2.0, -4.0), 0.0));
  bool budget = false, workspace = false;
  while (!run.finished()) {
    const StepRecord& r = run.step();
    budget = budget || r.base_budget_active;
    workspace = workspace || r.lateral_limited;
    EXPECT_LE(std::abs(r.inputs[1] - u0[1]), 0.8 + 1e-12);
    EXPECT_LE(std::abs(r.inputs[2]), 1.5 + 1e-12);
    EXPECT_LE(std::abs(r.dx_applied[0]), 1.0 + 1e-12);
  }
  EXPECT_TRUE(budget);
  EXPECT_TRUE(workspace);
  // Its stop tests are the run's: the tip went past the goal depth.
  EXPECT_EQ(run.stopReason(), StopReason::kSafetyAbort) << run.message();
  // The minimum stretch is the built-in QP's constraint: refused.
  s.min_stretch = 0.9;
  EXPECT_THROW(TestExternalLaw(s, TestExternalLaw::kFixed), std::invalid_argument);
}

TEST(ControlRun, AnExternalLawsFailureStopsTheRunWithItsMessage) {
  const NeedleModel model(prostateScene());
  const ControllerSettings s = controllerByName("mech");
  ControlRun run(model, planTarget(model, target(1, 35.0, -1.0)), Task::kPathFollowing, s, nullptr,
                 std::make_unique<TestExternalLaw>(s, TestExternalLaw::kFailAtStep2));
  EXPECT_EQ(run.runToEnd(), StopReason::kControllerError);
  ASSERT_EQ(run.history().size(), 3u);
  EXPECT_EQ(run.message(), "the law gave up");
  const StepRecord& last = run.history().back();
  EXPECT_EQ(last.stop, StopReason::kControllerError);
  EXPECT_TRUE(testing::compareMatrices(last.inputs, run.history()[1].inputs, 0.0));  // no move
  EXPECT_TRUE(testing::compareMatrices(last.dx_applied, Eigen::Vector3d::Zero(), 0.0));
  EXPECT_STREQ(stopReasonName(StopReason::kControllerError), "controller-error");
  EXPECT_EQ(stopReasonFromName("controller-error"), StopReason::kControllerError);
  // Reset starts it again (the law is the run's own).
  run.reset();
  EXPECT_FALSE(run.finished());
  EXPECT_EQ(run.runToEnd(), StopReason::kControllerError);
}

}  // namespace
}  // namespace needlelab
