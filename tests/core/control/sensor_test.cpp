#include "control/sensor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../sim/test_scenes.h"
#include "control/control_run.h"
#include "control/registry.h"
#include "sim/insertion.h"
#include "test_targets.h"

namespace needlelab {
namespace {

using testing::prostateScene;

/// A plant inserted straight to 45 mm.
struct Inserted {
  NeedleModel model{prostateScene()};
  Plant plant{model};
  Inserted() {
    plant.reset(-0.5);
    Inputs u = plant.inputs();
    u[0] += 45.0;
    EXPECT_TRUE(plant.moveTo(u).converged);
  }
};

/// Mean and standard deviation of each component of measured − true over n readings.
struct ErrorStats {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sd = Eigen::Vector3d::Zero();
  int seen = 0;
};
ErrorStats errorsOf(const Sensor& sensor, const Plant& plant, int n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  ErrorStats out;
  for (int i = 0; i < n; ++i) {
    TipMeasurement m;
    if (!sensor.measure(plant, rng, m)) continue;
    const Eigen::Vector3d e = m.y - plant.tip();
    sum += e;
    sum2 += e.cwiseAbs2();
    ++out.seen;
  }
  out.mean = sum / out.seen;
  out.sd = (sum2 / out.seen - out.mean.cwiseAbs2()).cwiseSqrt();
  return out;
}

TEST(Sensors, GaussianNoiseHasTheAskedStatistics) {
  Inserted a;
  const int n = 20000;
  const ErrorStats e = errorsOf(GaussianSensor(0.5, 0.02), a.plant, n, 7);
  EXPECT_EQ(e.seen, n);
  const Eigen::Vector3d sd(0.5, 0.5, 0.02);
  for (int i = 0; i < 3; ++i) {
    // The sample mean within 4 standard errors of 0, the sample SD within 4 of its own.
    EXPECT_LT(std::abs(e.mean[i]), 4.0 * sd[i] / std::sqrt(n)) << i;
    EXPECT_LT(std::abs(e.sd[i] - sd[i]), 4.0 * sd[i] / std::sqrt(2.0 * n)) << i;
  }
  // The default slope noise is S / 20 mm.
  EXPECT_NEAR(errorsOf(*makeSensor("gaussian:1"), a.plant, n, 8).sd[2], 0.05, 4.0 * 0.05 / std::sqrt(2.0 * n));
}

TEST(Sensors, UltrasoundDropsOutWithTheAskedProbability) {
  Inserted a;
  const int n = 20000;
  const ErrorStats e = errorsOf(UltrasoundSensor(1.2, 0.1), a.plant, n, 9);
  const double p = 1.0 - static_cast<double>(e.seen) / n;
  EXPECT_NEAR(p, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / n));
  EXPECT_LT(std::abs(e.sd[1] - 1.2), 4.0 * 1.2 / std::sqrt(2.0 * e.seen));
  EXPECT_LT(std::abs(e.sd[2] - 1.2 / kSlopeBaseMm), 4.0 * 0.06 / std::sqrt(2.0 * e.seen));
}

TEST(Sensors, FbgIntegratesTheCurvatureToTheTip) {
  Inserted a;
  Rng rng(1);
  TipMeasurement m;
  ASSERT_TRUE(FbgSensor(0.0).measure(a.plant, rng, m));
  // Without noise the reconstruction is the tip, to the curvature's sampling.
  EXPECT_DOUBLE_EQ(m.y[0], a.plant.tip()[0]);
  EXPECT_NEAR(m.y[1], a.plant.tip()[1], 2e-3);
  EXPECT_NEAR(m.y[2], a.plant.tip()[2], 1e-4);
  EXPECT_TRUE(m.covariance.isZero());
  // With noise the errors have the covariance the sensor reports.
  const FbgSensor fbg(5e-4);
  ASSERT_TRUE(fbg.measure(a.plant, rng, m));
  const int n = 4000;
  const ErrorStats e = errorsOf(fbg, a.plant, n, 11);
  for (int i = 1; i < 3; ++i) {
    const double reported = std::sqrt(m.covariance(i, i));
    EXPECT_GT(reported, 0.0);
    EXPECT_LT(std::abs(e.sd[i] - reported), 5.0 * reported / std::sqrt(2.0 * n)) << i;
  }
  EXPECT_EQ(e.sd[0], 0.0);  // the insertion axis is the encoder's
}

TEST(Sensors, SpecsAreCheckedAndNamed) {
  EXPECT_EQ(validateSensorSpec("ideal"), "");
  EXPECT_EQ(validateSensorSpec("gaussian:0.5"), "");
  EXPECT_EQ(validateSensorSpec("gaussian:0.5:0.01"), "");
  EXPECT_EQ(validateSensorSpec("ultrasound:1.2:0.1"), "");
  EXPECT_EQ(validateSensorSpec("fbg:0.0005"), "");
  for (const char* bad : {"gaussian:nan", "gaussian:-1", "gaussian", "gaussian:1:2:3", "ultrasound:1",
                          "ultrasound:1:1", "fbg:-1", "fbg", "ideal:1", "laser", "gaussian:0x1"}) {
    EXPECT_NE(validateSensorSpec(bad), "") << bad;
    EXPECT_THROW((void)makeSensor(bad), std::invalid_argument) << bad;
  }
  EXPECT_NE(validateSensorSpec("gaussian:nan").find("sensor 'gaussian:nan'"), std::string::npos);
}

TEST(Sensors, ANoisyRunReplaysExactlyAfterReset) {
  const NeedleModel model(prostateScene());
  for (const char* sensor : {"gaussian:0.5", "ultrasound:1.2:0.2", "fbg:0.0005"}) {
    ControllerSettings s = controllerByName("mech+50");
    s.sensor = sensor;
    s.filter = "kalman";
    s.seed = 42;
    ControlRun run(model, planTarget(model, testing::target(9, 50.0, -2.5)), Task::kPointStabilization, s);
    for (int i = 0; i < 30 && !run.finished(); ++i) run.step();
    const std::vector<StepRecord> first = run.history();
    ASSERT_GE(first.size(), 10u) << sensor;
    // Measurements differ from the truth, and the run does not depend on anything else.
    EXPECT_NE(first[3].y_meas, first[3].y_after) << sensor;
    run.reset();
    for (int i = 0; i < 30 && !run.finished(); ++i) run.step();
    EXPECT_EQ(run.history(), first) << sensor;
  }
}

TEST(Sensors, DropoutsStopBroydensUpdatesAndTheEstimatePredicts) {
  const NeedleModel model(prostateScene());
  ControllerSettings s = controllerByName("data");
  s.sensor = "ultrasound:0.3:0.5";
  ControlRun run(model, planTarget(model, testing::target(9, 50.0, -2.5)), Task::kPointStabilization, s);
  int missed = 0;
  for (int i = 0; i < 40 && !run.finished(); ++i) {
    const Eigen::Matrix3d before = *run.estimatedJacobian();
    const StepRecord& r = run.step();
    if (!r.measured && r.stop == StopReason::kRunning) {
      ++missed;
      EXPECT_EQ(*run.estimatedJacobian(), before) << "step " << i;
      // No measurement: the estimate is the prediction (TipFilter): x by the insertion, y
      // along the heading plus the lateral inputs' predicted effect, bounded.
      const Eigen::Vector3d& dx = r.dx_applied;
      const Eigen::Vector3d e = r.jacobian.rightCols<2>() * dx.tail<2>();
      const double lateral = std::hypot(dx[1], dx[2]);
      const double ey = std::clamp(e[1], -TipFilter::kMaxLateralGain * lateral, TipFilter::kMaxLateralGain * lateral);
      const double ek = std::clamp(e[2], -TipFilter::kMaxSlopeGainPerMm * lateral,
                                   TipFilter::kMaxSlopeGainPerMm * lateral);
      const TipState predicted(r.y[0] + dx[0], r.y[1] + r.y[2] * dx[0] + ey, r.y[2] + ek);
      EXPECT_TRUE((r.y_est - predicted).norm() < 1e-9) << "step " << i;
    }
  }
  EXPECT_GT(missed, 5);
}

}  // namespace
}  // namespace needlelab
