// The hot path does not allocate after set-up (STYLE.md): this executable compiles the core
// with EIGEN_RUNTIME_NO_MALLOC, so any Eigen heap allocation while it is forbidden aborts,
// and it replaces the global operator new with a counting one, so that std::vector growth
// and std::string copies are caught too.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../control/test_targets.h"
#include "control/control_run.h"
#include "control/registry.h"
#include "sim/insertion.h"
#include "test_scenes.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements pair malloc with free; GCC cannot see that they replace the global ones.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace needlelab {
namespace {

/// Allocations (operator new) made by f, which must also make no Eigen allocation.
template <class F>
long allocationsOf(F&& f) {
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return g_allocations.load() - before;
}

TEST(NoMallocDeathTest, TheGuardIsActive) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(64);
        v.setZero();
      },
      "");
}

TEST(NoMalloc, TheCounterCountsStandardContainers) {
  EXPECT_GE(allocationsOf([] {
              std::vector<double> v;
              v.reserve(10);
            }),
            1);
}

TEST(NoMalloc, WarmSolvesAndInsertionStepsDoNotAllocate) {
  const NeedleModel model(testing::prostateScene());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 50.0, 0.0, ws);
  ASSERT_TRUE(ins.report.converged);
  Inputs u = ins.state.inputs;
  bool lateral = false, advance = false;
  Eigen::Matrix3d j;
  bool jacobian = false;
  // Lateral solves, a 1 mm insertion with its contact points (storage is reserved) and the
  // exact Jacobian.
  EXPECT_EQ(allocationsOf([&] {
              u[2] += 0.3;
              lateral = model.solveAt(u, ins.state, ws).converged;
              u[0] += 1.0;
              advance = model.moveTo(u, ins.state, ws).converged;
              jacobian = model.tipJacobian(ins.state, ws, j) && model.tipJacobian(ins.state, ws, j, 1e-3);
            }),
            0);
  EXPECT_TRUE(lateral);
  EXPECT_TRUE(advance);
  EXPECT_TRUE(jacobian);
  EXPECT_NEAR(model.tip(ins.state)[0], 51.0, 1e-9);
}

// A supported layer (motion driven by the needle, issue 27): the bordered Newton solves, the
// tissue moved after each, and the bordered Jacobian allocate nothing once warm.
TEST(NoMalloc, SupportedTissueSolvesAndInsertionStepsDoNotAllocate) {
  Scene scene = testing::prostateScene();
  LayerMotion m;
  m.layer = "prostate";
  m.support_n_per_mm = 0.05;
  scene.motion = {m};
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 50.0, 0.0, ws);
  ASSERT_TRUE(ins.report.converged);
  Inputs u = ins.state.inputs;
  bool lateral = false, advance = false, jacobian = false;
  Eigen::Matrix3d j;
  const double before = ins.state.motion.lateral_mm[4];
  EXPECT_EQ(allocationsOf([&] {
              u[1] += 1.0;
              u[2] -= 0.5;
              lateral = model.solveAt(u, ins.state, ws).converged;
              u[0] += 1.0;
              advance = model.moveTo(u, ins.state, ws).converged;
              jacobian = model.tipJacobian(ins.state, ws, j) && model.tipJacobian(ins.state, ws, j, 1e-3);
            }),
            0);
  EXPECT_TRUE(lateral);
  EXPECT_TRUE(advance);
  EXPECT_TRUE(jacobian);
  EXPECT_NE(ins.state.motion.lateral_mm[4], before);  // the gland did move
}

class ControlStepsDoNotAllocate : public ::testing::TestWithParam<const char*> {};

TEST_P(ControlStepsDoNotAllocate, AfterTheFirstStep) {
  const NeedleModel model(testing::prostateScene());
  ControlRun run(model, planTarget(model, testing::target(9, 69.02, -4.55)), Task::kPathFollowing,
                 controllerByName(GetParam()));
  run.step();  // the first step may size scratch storage
  int steps = 0;
  const long n = allocationsOf([&] {
    for (; steps < 20 && !run.finished(); ++steps) run.step();
  });
  EXPECT_EQ(n, 0) << GetParam();
  EXPECT_EQ(steps, 20);  // no stop (whose message may allocate) among them
}

INSTANTIATE_TEST_SUITE_P(Controllers, ControlStepsDoNotAllocate,
                         ::testing::Values("data", "data-raw", "mech+50", "mech-50-exact", "mpc+50",
                                           "mpc-50"));

// The general law: subsets, redundancy and the QP with every constraint, no allocation.
TEST(ConstrainedControlStepsDoNotAllocate, AfterTheFirstStep) {
  const NeedleModel model(testing::prostateScene());
  for (const char* name : {"mech+50", "mech-50-exact", "data", "mpc+50"}) {
    ControllerSettings s = controllerByName(name);
    s.template_budget_mm = 3.0;
    s.base_budget_mm = 5.0;
    if (s.kind != "data") s.min_stretch = 0.95;
    ControlRun run(model, planTarget(model, testing::target(9, 69.02, -4.55)),
                   Task::kPointStabilization, s);
    run.step();
    int steps = 0;
    const long n = allocationsOf([&] {
      for (; steps < 20 && !run.finished(); ++steps) run.step();
    });
    EXPECT_EQ(n, 0) << name;
    EXPECT_EQ(steps, 20) << name;
    ControllerSettings r = controllerByName(name);
    r.outputs = "x,y";
    r.redundancy = r.kind == "data" ? "min-effort" : "max-stretch";
    ControlRun redundant(model, planTarget(model, testing::target(9, 69.02, -4.55)),
                         Task::kPathFollowing, r);
    redundant.step();
    steps = 0;
    const long m = allocationsOf([&] {
      for (; steps < 20 && !redundant.finished(); ++steps) redundant.step();
    });
    EXPECT_EQ(m, 0) << name << " redundant";
    EXPECT_EQ(steps, 20) << name;
  }
}

// Bevel steering (issue 28): entered 1.5 mm low, the target lies against the bevel, which
// turns; neither the flips nor the model's probes of the turned step allocate.
TEST(BevelControlStepsDoNotAllocate, AfterTheFirstStep) {
  const NeedleModel model(testing::prostateScene());
  for (const char* name : {"data", "mech+50"}) {
    ControllerSettings s = controllerByName(name);
    s.inputs = "insert,bevel";
    TargetPlan plan = planTarget(model, testing::target(9, 69.02, -4.55));
    plan.y_entry_mm -= 1.5;
    ControlRun run(model, plan, Task::kPointStabilization, s);
    run.step();
    int steps = 0;
    const long n = allocationsOf([&] {
      for (; steps < 60 && !run.finished(); ++steps) run.step();
    });
    EXPECT_EQ(n, 0) << name;
    EXPECT_EQ(steps, 60) << name << " stopped: " << run.message();
    EXPECT_GT(run.history().back().bevel_flips, 0) << name << ": the test needs a bevel that turned";
  }
}

}  // namespace
}  // namespace needlelab
