#include "control/plan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../sim/test_scenes.h"
#include "control/control_run.h"
#include "control/registry.h"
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
  // The plan's insertion stops at every waypoint, this one does not: two sub-step schedules,
  // each solved to ‖R‖∞ ≤ 1e-8 N, agree to the tip's freedom (~1e-7 mm).
  EXPECT_NEAR(model.tip(ins.state)[1], -2.0, 1e-6);
  ASSERT_EQ(plan.waypoints.size(), 39u);  // 1, 2, ..., 39 mm
  EXPECT_NEAR(plan.waypoints.front()[0], 1.0, 1e-9);
  EXPECT_NEAR(plan.waypoints.back()[0], 39.0, 1e-9);
  EXPECT_NEAR(plan.goal[2], model.tip(ins.state)[2], 1e-8);
}

TEST(Plan, AFreeEntryNeedsNoCorrection) {
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, target(9, 69.02, -4.55));
  EXPECT_EQ(plan.entry, EntryMode::kFree);
  EXPECT_EQ(plan.straight_error_mm, 0.0);
  EXPECT_EQ(plan.hole, templateHole(model.scene().needle_template, plan.y_entry_mm));
}

TEST(Plan, ThroughAHoleTheNeedleStartsOnTheNearestHolesCentre) {
  Scene scene = prostateScene();
  scene.needle_template.hole_pitch_mm = 4.0;
  scene.needle_template.reference_row_y_mm = 1.5;
  const NeedleModel model(scene);
  for (const Target& t : {target(9, 69.02, -4.55), target(1, 40.0, -2.0), target(2, 30.0, 3.1),
                          target(3, 55.0, 7.9)}) {
    const TargetPlan free = planTarget(model, t);
    const TargetPlan hole = planTarget(model, t, 1.0, EntryMode::kHole);
    EXPECT_EQ(hole.entry, EntryMode::kHole);
    // Exactly on a hole centre y = ref + k·pitch, at most half a pitch from the free entry.
    EXPECT_EQ(hole.y_entry_mm, 1.5 + hole.hole.row * 4.0) << t.id;
    EXPECT_EQ(hole.hole.offset_mm, 0.0);
    EXPECT_LE(std::abs(hole.y_entry_mm - free.y_entry_mm), 2.0) << t.id;
    // The remaining offset is the straight-insertion error; the deflection and goal stay.
    EXPECT_NEAR(hole.straight_error_mm, free.y_entry_mm - hole.y_entry_mm, 1e-12);
    EXPECT_EQ(hole.deflection_mm, free.deflection_mm);
    EXPECT_EQ(hole.goal, free.goal);
    // The base and the template start there.
    ControlRun run(model, hole, Task::kPointStabilization, controllerByName("none"));
    EXPECT_EQ(run.initialInputs()[1], hole.y_entry_mm);
    EXPECT_EQ(run.initialInputs()[2], hole.y_entry_mm);
  }
}

TEST(Plan, AHoleTieGoesToTheLowerRow) {
  // A target whose free entry y − δ is exactly −2.5 mm: half-way between rows 0 and −1. With
  // the bevel turned up the deflection δ is positive (≈ +3.5 mm), so that y = δ − 2.5 lies
  // on a finer grid of doubles than δ and y − δ = −2.5 is reached whatever δ's last bits (with
  // δ ≈ −3.5 mm, y ≈ −6 mm would be on a coarser grid: reachable only if δ's last bit allows).
  Scene up_bevel = prostateScene();  // 5 mm pitch, reference row at 0
  up_bevel.bevel.offset_mm = -up_bevel.bevel.offset_mm;
  const NeedleModel flipped(up_bevel);
  const double d_up = planTarget(flipped, target(9, 69.02, 4.55)).deflection_mm;
  ASSERT_GT(d_up, 2.5);
  double y = d_up - 2.5;
  for (int i = 0; i < 64 && y - d_up != -2.5; ++i) y = std::nextafter(y, y - d_up < -2.5 ? 10.0 : -10.0);
  ASSERT_EQ(y - d_up, -2.5);
  const TargetPlan plan = planTarget(flipped, target(9, 69.02, y), 1.0, EntryMode::kHole);
  EXPECT_EQ(plan.hole.row, -1);
  EXPECT_EQ(plan.y_entry_mm, -5.0);
  EXPECT_EQ(plan.straight_error_mm, 2.5);
  // +2.5 mm with the bevel down (δ ≈ −3.5 mm, y ≈ −1 mm): rows 0 and 1, the lower is 0.
  const NeedleModel model(prostateScene());
  const double d = planTarget(model, target(9, 69.02, -4.55)).deflection_mm;
  y = d + 2.5;
  for (int i = 0; i < 64 && y - d != 2.5; ++i) y = std::nextafter(y, y - d < 2.5 ? 10.0 : -10.0);
  ASSERT_EQ(y - d, 2.5);
  const TargetPlan up = planTarget(model, target(9, 69.02, y), 1.0, EntryMode::kHole);
  EXPECT_EQ(up.hole.row, 0);
  EXPECT_EQ(up.straight_error_mm, 2.5);
}

TEST(Plan, TheStraightInsertionFromTheHoleMissesTheTargetByTheReportedError) {
  const NeedleModel model(prostateScene());
  const TargetPlan plan = planTarget(model, target(9, 69.02, -4.55), 1.0, EntryMode::kHole);
  EXPECT_EQ(plan.hole.row, 0);  // free entry −1.025 mm: row 0, at y = 0
  EXPECT_EQ(plan.y_entry_mm, 0.0);
  EXPECT_NEAR(plan.straight_error_mm, -1.025, 0.01);
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 69.02, plan.y_entry_mm, ws);
  EXPECT_NEAR(-4.55 - model.tip(ins.state)[1], plan.straight_error_mm, 1e-6);  // as above
}

TEST(Plan, ThroughAHoleTheDesiredPathStartsOnTheHolesInsertionAndEndsOnTheFreePlans) {
  const NeedleModel model(prostateScene());
  const Target t = target(9, 69.02, -4.55);
  const TargetPlan free = planTarget(model, t);
  const TargetPlan hole = planTarget(model, t, 1.0, EntryMode::kHole);
  ASSERT_EQ(hole.waypoints.size(), free.waypoints.size());
  const double e = hole.straight_error_mm;
  for (std::size_t i = 0; i < hole.waypoints.size(); ++i) {
    const TipState& h = hole.waypoints[i];
    const TipState& f = free.waypoints[i];
    // The hole's straight insertion (the free one shifted by −e), plus the blend e·s(x/x_goal).
    double slope = 0.0;
    const double blend = plannedOffsetMm(h[0], t.depth_mm, e, &slope);
    EXPECT_NEAR(h[1], f[1] - e + blend, 1e-12) << i;
    EXPECT_NEAR(h[2], f[2] + slope, 1e-12) << i;
  }
  // On the hole's path near the skin, on the free plan's near the target, slope matched at both.
  EXPECT_NEAR(hole.waypoints.front()[1], free.waypoints.front()[1] - e, 0.002 * std::abs(e));
  EXPECT_NEAR(hole.waypoints.back()[1], free.waypoints.back()[1], 0.002 * std::abs(e));
  EXPECT_EQ(plannedOffsetMm(0.0, 69.02, e), 0.0);
  EXPECT_EQ(plannedOffsetMm(69.02, 69.02, e), e);
  double s0 = 1.0, s1 = 1.0;
  (void)plannedOffsetMm(0.0, 69.02, e, &s0);
  (void)plannedOffsetMm(69.02, 69.02, e, &s1);
  EXPECT_EQ(s0, 0.0);
  EXPECT_EQ(s1, 0.0);
  // The planned tip path starts at the hole.
  EXPECT_EQ(plannedTipPath(hole).front()[1], 0.0);
}

TEST(Plan, TheTargetChecksEnterAsThePhantomSays) {
  Phantom p;
  p.scene = prostateScene();
  p.targets = {target(9, 69.02, -4.55), target(1, 40.0, 3.0)};
  const NeedleModel model(p.scene);
  const std::map<int, TargetCheck> free = checkTargets(p, model, 2.0);
  p.planning.entry = EntryMode::kHole;
  const std::map<int, TargetCheck> hole = checkTargets(p, model, 2.0);
  for (const Target& t : p.targets) {
    const TargetPlan plan = planTarget(model, t, 1.0, EntryMode::kHole);
    EXPECT_EQ(hole.at(t.id).y_entry_mm, plan.y_entry_mm);
    EXPECT_EQ(hole.at(t.id).hole, plan.hole);
    EXPECT_NEAR(hole.at(t.id).straight_error_mm, plan.straight_error_mm, 1e-6);
    EXPECT_EQ(free.at(t.id).straight_error_mm, 0.0);
    EXPECT_NEAR(free.at(t.id).y_entry_mm, plan.y_entry_mm + plan.straight_error_mm, 1e-6);
  }
}

TEST(Plan, RejectsTargetsOutsideTheTissue) {
  const NeedleModel model(prostateScene());
  EXPECT_THROW((void)planTarget(model, target(1, 90.0, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace needlelab
