// Issue 27: the tip filter in closed loop, the exploratory move that follows the sensor, and
// the target seen through a sensor.

#include <gtest/gtest.h>

#include <cmath>

#include "../sim/test_scenes.h"
#include "control/control_run.h"
#include "control/estimators/broyden.h"
#include "control/registry.h"
#include "control/target_sensor.h"
#include "test_targets.h"

namespace needlelab {
namespace {

using testing::prostateScene;

/// The plant's tissue stiffer than the controllers' nominal one (every μ × `scale`): the
/// model error of a patient, as the robustness campaigns' `--vary mu`.
Scene stifferScene(double scale) {
  Scene s = prostateScene();
  for (Layer& l : s.tissue.layers) l.mu_pa *= scale;
  return s;
}

struct ErrorRms {
  double estimate = 0.0, measurement = 0.0;
  int steps = 0;
};

/// Over several seeds: the lateral error RMS of the estimate and of the measurement, on the
/// steps with a measurement.
ErrorRms lateralErrors(const std::string& controller, const std::string& sensor,
                       const std::string& filter, Task task) {
  const Scene nominal = prostateScene();
  const NeedleModel plant(stifferScene(1.3));
  const TargetPlan plan = planTarget(NeedleModel(nominal), testing::target(9, 60.0, -2.0));
  double se = 0.0, sm = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ControllerSettings s = controllerByName(controller);
    s.sensor = sensor;
    s.filter = filter;
    s.seed = seed;
    s.max_steps = 150;
    ControlRun run(plant, plan, task, s, &nominal);
    run.runToEnd();
    for (const StepRecord& r : run.history()) {
      if (!r.measured) continue;
      se += std::pow(r.y_est[1] - r.y_after[1], 2);
      sm += std::pow(r.y_meas[1] - r.y_after[1], 2);
      ++n;
    }
  }
  return {std::sqrt(se / n), std::sqrt(sm / n), n};
}

class FilteredEstimate
    : public ::testing::TestWithParam<std::tuple<std::string, std::string, Task>> {};

TEST_P(FilteredEstimate, IsBetterThanTheSensor) {
  // With the filter predicting by the controller's Jacobian, Broyden's estimate was worse
  // than the measurement (1.3 mm RMS under a 0.5 mm tracker) and mech-50's biased.
  const auto& [controller, sensor, task] = GetParam();
  const ErrorRms e = lateralErrors(controller, sensor, "kalman", task);
  ASSERT_GT(e.steps, 30);
  // Below the sensor's noise with every controller; by least with the unregulated Broyden
  // controller's large lateral steps in point stabilisation (0.467 against 0.474 mm).
  EXPECT_LT(e.estimate, e.measurement) << controller << " " << sensor << ": "
                                              << e.estimate << " mm against " << e.measurement;
}

INSTANTIATE_TEST_SUITE_P(
    ControllersAndSensors, FilteredEstimate,
    ::testing::Combine(::testing::Values("data", "data-raw", "mech+50", "mech-50"),
                       ::testing::Values("gaussian:0.5", "fbg:0.0005"),
                       ::testing::Values(Task::kPathFollowing, Task::kPointStabilization)));

TEST(ExploratoryMove, FollowsTheSensorsNoiseUnlessSet) {
  EXPECT_DOUBLE_EQ(exploratoryMoveMm(0.0, 0.0), 0.1);   // the ideal sensor: the paper's
  EXPECT_DOUBLE_EQ(exploratoryMoveMm(0.0, 0.1), 0.4);   // 4σ
  EXPECT_DOUBLE_EQ(exploratoryMoveMm(0.0, 0.5), 2.0);   // a 0.5 mm tracker
  EXPECT_DOUBLE_EQ(exploratoryMoveMm(0.0, 1.2), 2.0);   // bounded
  EXPECT_DOUBLE_EQ(exploratoryMoveMm(0.0, 0.01), 0.1);  // at least the paper's
  EXPECT_DOUBLE_EQ(exploratoryMoveMm(0.3, 0.5), 0.3);   // set by the user: kept
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -2.0));
  auto moveOf = [&](const std::string& sensor, double set) {
    ControllerSettings s = controllerByName("data");
    s.sensor = sensor;
    s.probe_step_mm = set;
    return ControlRun(model, plan, Task::kPointStabilization, s).exploratoryMove();
  };
  EXPECT_DOUBLE_EQ(moveOf("ideal", 0.0), 0.1);
  EXPECT_DOUBLE_EQ(moveOf("gaussian:0.5", 0.0), 2.0);
  EXPECT_DOUBLE_EQ(moveOf("ultrasound:0.05:0.1", 0.0), 0.2);
  EXPECT_DOUBLE_EQ(moveOf("gaussian:0.5", 0.1), 0.1);
  // FBG: its lateral σ at the tip, from the integrated curvature noise.
  const double fbg = moveOf("fbg:0.0005", 0.0);
  EXPECT_GT(fbg, 0.1);
  EXPECT_LE(fbg, 2.0);
}

TEST(ExploratoryMove, TheSensorsMoveGivesABetterStartingJacobianUnderNoise) {
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -2.0));
  ControllerSettings s = controllerByName("data");
  const Eigen::Matrix3d truth = *ControlRun(model, plan, Task::kPointStabilization, s).estimatedJacobian();
  double err_follow = 0.0, err_small = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    s.sensor = "gaussian:0.5";
    s.seed = seed;
    s.probe_step_mm = 0.0;
    err_follow += (*ControlRun(model, plan, Task::kPointStabilization, s).estimatedJacobian() - truth).norm();
    s.probe_step_mm = 0.1;
    err_small += (*ControlRun(model, plan, Task::kPointStabilization, s).estimatedJacobian() - truth).norm();
  }
  EXPECT_LT(err_follow, 0.15 * err_small);
}

TEST(TargetSensor, SpecsAreCheckedByName) {
  EXPECT_EQ(validateTargetSensorSpec("ideal"), "");
  EXPECT_EQ(validateTargetSensorSpec("ultrasound:1.5"), "");
  EXPECT_DOUBLE_EQ(targetSensorNoiseMm("ultrasound:1.5"), 1.5);
  EXPECT_DOUBLE_EQ(targetSensorNoiseMm("ideal"), 0.0);
  EXPECT_NE(validateTargetSensorSpec("sonar").find("unknown target sensor 'sonar' (accepted: ideal, ultrasound:S"),
            std::string::npos);
  EXPECT_NE(validateTargetSensorSpec("ultrasound:0").find("S must be > 0 mm"), std::string::npos);
  EXPECT_NE(validateTargetSensorSpec("ultrasound:x").find("'x' is not a finite decimal"), std::string::npos);
  EXPECT_NE(validateTargetSensorSpec("ultrasound:nan").find("not a finite decimal"), std::string::npos);
  EXPECT_THROW((void)targetSensorNoiseMm("ultrasound"), std::invalid_argument);
  ControllerSettings s;
  s.target_sensor = "ultrasound:-2";
  EXPECT_NE(validateControllerSettings(s).find("controller.target_sensor: target sensor 'ultrasound:-2'"),
            std::string::npos);
}

TEST(TargetSensor, TheEstimateOfAStillTargetSettlesNearSqrtQS) {
  Rng rng(5);
  const double noise = 1.0;
  TargetEstimate t(noise);
  const Eigen::Vector2d truth(60.0, -2.0);
  t.reset(truth + noise * Eigen::Vector2d(standardNormal(rng), standardNormal(rng)));
  double se = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    t.observe(truth + noise * Eigen::Vector2d(standardNormal(rng), standardNormal(rng)));
    se += (t.estimate() - truth).squaredNorm() / 2.0;
  }
  const double q = TargetEstimate::kDriftMmPerStep;
  const double prior = (q * q + std::sqrt(q * q * q * q + 4.0 * q * q * noise * noise)) / 2.0;
  EXPECT_NEAR(t.stdMm(), std::sqrt(prior * noise * noise / (prior + noise * noise)), 1e-9);
  // A random walk model on a still target: its errors are correlated; their RMS,
  // √(K/(2 − K))·S, is of the steady-state σ's size (below it), far below S.
  EXPECT_GT(std::sqrt(se / n), 0.5 * t.stdMm());
  EXPECT_LT(std::sqrt(se / n), 1.5 * t.stdMm());
  EXPECT_LT(std::sqrt(se / n), 0.5 * noise);
}

TEST(TargetSensor, TheRunAimsAtTheEstimateAndStillReachesAStillTarget) {
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -2.0));
  for (const Task task : {Task::kPointStabilization, Task::kPathFollowing}) {
    for (const char* controller : {"data", "mech-50"}) {
      ControllerSettings s = controllerByName(controller);
      ControlRun ideal(model, plan, task, s);
      ideal.runToEnd();
      // "ideal" said explicitly is the default, bit for bit, and records no estimate.
      s.target_sensor = "ideal";
      ControlRun same(model, plan, task, s);
      same.runToEnd();
      EXPECT_EQ(same.history(), ideal.history());
      EXPECT_EQ(same.history().back().target_est, Eigen::Vector3d::Zero());
      const double noise = 0.5;
      s.target_sensor = "ultrasound:0.5";
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        s.seed = seed;
        ControlRun run(model, plan, task, s);
        EXPECT_EQ(run.runToEnd(), StopReason::kGoalReached) << controller << " seed " << seed;
        const StepRecord& last = run.history().back();
        const TipState truth = run.goal();
        const TipState aimed = run.aimedGoal();
        const double off = std::hypot(aimed[0] - truth[0], aimed[1] - truth[1]);
        // Aimed at the estimate: not the true target, but within a few S of it.
        EXPECT_GT(off, 1e-6);
        EXPECT_LT(off, 3.0 * noise) << controller;
        EXPECT_NE(last.target_est, Eigen::Vector3d::Zero());
        // With the ideal tip sensor the tip ends within the tolerance of the aimed target, and
        // so within the tolerance plus the estimate's error of the true one.
        EXPECT_LE(std::hypot(last.y_after[0] - aimed[0], last.y_after[1] - aimed[1]),
                  s.goal_tolerance_mm + 1e-9);
        EXPECT_LE(last.err_mm, s.goal_tolerance_mm + off + 1e-9);
      }
    }
  }
}

TEST(TargetSensor, TheEstimateFollowsATargetTheTissueMoves) {
  // The prostate carries the target 2 mm laterally and 3 mm deeper while the tip crosses
  // 25–45 mm: the target sensor sees it where it is now, and the estimate follows.
  Scene scene = prostateScene();
  LayerMotion m;
  m.layer = "prostate";
  m.lateral_mm = 2.0;
  m.axial_mm = 3.0;
  m.from_depth_mm = 25.0;
  m.to_depth_mm = 45.0;
  scene.motion = {m};
  const NeedleModel model(scene);
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -3.6));
  for (const char* name : {"mech+50", "mpc+50"}) {
    ControllerSettings s = controllerByName(name);
    s.target_sensor = "ultrasound:0.5";
    ControlRun run(model, plan, Task::kPointStabilization, s);
    ASSERT_EQ(run.runToEnd(), StopReason::kGoalReached) << name << ": " << run.message();
    const TipState aimed = run.aimedGoal();
    EXPECT_LT(std::hypot(aimed[0] - 63.0, aimed[1] + 1.6), 1.5) << name;  // the moved target
    EXPECT_GT(std::hypot(aimed[0] - 60.0, aimed[1] + 3.6), 2.0) << name;  // not the planned one
    EXPECT_LT(run.history().back().err_mm, 1.5) << name;
  }
}

TEST(TargetSensor, TheTipSensorsNoiseDoesNotDependOnTheTargetSensor) {
  // The target has its own random stream: the tip's first measurement is the same.
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, testing::target(9, 60.0, -2.0));
  ControllerSettings s = controllerByName("mech-50");
  s.sensor = "gaussian:0.5";
  ControlRun a(model, plan, Task::kPointStabilization, s);
  s.target_sensor = "ultrasound:1";
  ControlRun b(model, plan, Task::kPointStabilization, s);
  EXPECT_EQ(a.startRecord().y_meas, b.startRecord().y_meas);
}

}  // namespace
}  // namespace needlelab
