#include "sim/insertion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.h"

namespace needlelab {
namespace {

TEST(Insertion, TraceSamplesEachDepthAndMatchesSingleInsertions) {
  const NeedleModel model(testing::prostateScene());
  Workspace ws = model.makeWorkspace();
  const InsertionTrace trace = traceStraightInsertion(model, {20.0, 40.0, 69.02}, 0.0, ws);
  ASSERT_TRUE(trace.report.converged);
  ASSERT_EQ(trace.tips.size(), 3u);
  const Insertion single = insertStraight(model, 40.0, 0.0, ws);
  // Two sub-step schedules (the trace solves its stop at 20 mm again with the point there),
  // each solved to ‖R‖∞ ≤ 1e-8 N: the same equilibrium to the tip's freedom (~1e-7 mm).
  EXPECT_NEAR(trace.tips[1][1], model.tip(single.state)[1], 1e-6);
  // Deflection grows with depth toward the bevel (−y).
  EXPECT_LT(trace.tips[0][1], 0.0);
  EXPECT_LT(trace.tips[1][1], trace.tips[0][1]);
  EXPECT_LT(trace.tips[2][1], trace.tips[1][1]);
  EXPECT_NEAR(trace.tips[2][0], 69.02, 1e-9);
}

TEST(Insertion, AcceptsRepeatedDepths) {
  // Targets 4 and 12 of the prostate phantom share a depth.
  const NeedleModel model(testing::prostateScene());
  Workspace ws = model.makeWorkspace();
  const InsertionTrace trace = traceStraightInsertion(model, {30.62, 40.22, 40.22, 54.62}, 0.0, ws);
  ASSERT_EQ(trace.tips.size(), 4u);
  EXPECT_DOUBLE_EQ(trace.tips[1][1], trace.tips[2][1]);
}

TEST(Insertion, ADepthMustLieWithinTheNeedle) {
  const Scene scene = testing::prostateScene();
  const double length = scene.needle.length_mm;
  EXPECT_EQ(insertionDepthProblem(scene, 30.0), "");
  EXPECT_EQ(insertionDepthProblem(scene, length), "");
  for (const double bad : {0.0, -5.0, length + 1e-9, std::nan("")}) {
    const std::string why = insertionDepthProblem(scene, bad);
    EXPECT_NE(why.find("must lie in (0, needle length]"), std::string::npos) << bad;
  }
}

TEST(Insertion, RejectsDescendingDepths) {
  const NeedleModel model(testing::prostateScene());
  Workspace ws = model.makeWorkspace();
  EXPECT_THROW((void)traceStraightInsertion(model, {30.0, 20.0}, 0.0, ws), std::invalid_argument);
}

}  // namespace
}  // namespace needlelab
