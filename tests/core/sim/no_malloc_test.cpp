// The hot path does not allocate after set-up (STYLE.md): this executable compiles the core
// with EIGEN_RUNTIME_NO_MALLOC, so any Eigen heap allocation while it is forbidden aborts.
#include <gtest/gtest.h>

#include "sim/insertion.h"
#include "test_scenes.h"

namespace needlelab {
namespace {

TEST(NoMallocDeathTest, TheGuardIsActive) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(64);
        v.setZero();
      },
      "");
}

TEST(NoMalloc, WarmSolvesAndInsertionStepsDoNotAllocate) {
  const NeedleModel model(testing::prostateScene());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 50.0, 0.0, ws);
  ASSERT_TRUE(ins.report.converged);
  Inputs u = ins.state.inputs;
  Eigen::internal::set_is_malloc_allowed(false);
  // Lateral solves and a 1 mm insertion with its contact points (storage is reserved).
  u[2] += 0.3;
  const bool lateral = model.solveAt(u, ins.state, ws).converged;
  u[0] += 1.0;
  const bool advance = model.moveTo(u, ins.state, ws).converged;
  const TipState tip = model.tip(ins.state);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(lateral);
  EXPECT_TRUE(advance);
  EXPECT_NEAR(tip[0], 51.0, 1e-9);
}

}  // namespace
}  // namespace needlelab
