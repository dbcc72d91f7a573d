#include "sim/bevel_rotation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/insertion.h"
#include "test_scenes.h"

namespace needlelab {
namespace {

using testing::prostateScene;

/// Exactly equal states: inputs, needle dofs and every contact point, bit for bit.
::testing::AssertionResult sameState(const SimState& a, const SimState& b) {
  if (a.inputs != b.inputs) return ::testing::AssertionFailure() << "inputs differ";
  if (a.dofs != b.dofs) return ::testing::AssertionFailure() << "dofs differ";
  if (a.rest_path.points() != b.rest_path.points()) {
    return ::testing::AssertionFailure() << "rest paths differ";
  }
  return ::testing::AssertionSuccess();
}

TEST(BevelRotation, ErrorDiffusionSpreadsTheTurnedShareEvenly) {
  // F = 0.5 alternates (turned first); F = 0.25 turns every fourth; the sign is −b when turned.
  BevelRotation half = bevelProgram({}, 0.5);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(placeWithBevel(half, -0.3, i * 0.5), i % 2 == 0 ? 0.3 : -0.3) << i;
  }
  EXPECT_EQ(half.flips, 6);  // −, +, −, ... from the start's +1
  for (double f : {0.0, 0.1, 0.25, 0.7, 1.0}) {
    BevelRotation b = bevelProgram({}, f);
    int turned = 0;
    for (int i = 0; i < 200; ++i) turned += placeWithBevel(b, -0.3, i) > 0.0 ? 1 : 0;
    EXPECT_NEAR(turned, f * 200, 1.0) << f;
  }
  BevelRotation none;
  EXPECT_EQ(placeWithBevel(none, -0.3, 1.0), -0.3);
  EXPECT_EQ(none.flips, 0);
}

TEST(BevelRotation, NoRotationIsTodaysInsertionBitForBit) {
  // An empty program and flips scheduled beyond the depth both leave the insertion as it was.
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion plain = insertStraight(model, 55.0, 1.2, ws);
  const Insertion empty = insertStraight(model, 55.0, 1.2, ws, bevelProgram({}, 0.0));
  const Insertion beyond = insertStraight(model, 55.0, 1.2, ws, bevelProgram({55.5, 70.0}, 0.0));
  ASSERT_TRUE(plain.report.converged && empty.report.converged && beyond.report.converged);
  EXPECT_TRUE(sameState(plain.state, empty.state));
  EXPECT_TRUE(sameState(plain.state, beyond.state));
  EXPECT_EQ(beyond.state.bevel.flips, 0);
  EXPECT_EQ(beyond.state.bevel.orientation, 1);
  // Each point is offset by +b from the smoothed path (MODEL.md §5): the first at y_entry + b.
  EXPECT_EQ(plain.state.rest_path.points().front().r_mm, 1.2 + model.scene().bevel.offset_mm);
}

TEST(BevelRotation, TurnedFromTheStartIsTheMirroredNeedle) {
  // A flip at the skin places every point with −b: the scene with b → −b, bit for bit.
  const Scene scene = prostateScene();
  const NeedleModel model(scene);
  const NeedleModel mirrored(withFlippedBevel(scene));
  Workspace ws = model.makeWorkspace();
  const Insertion turned = insertStraight(model, 55.0, 1.2, ws, bevelProgram({0.0}, 0.0));
  const Insertion flipped = insertStraight(mirrored, 55.0, 1.2, ws);
  ASSERT_TRUE(turned.report.converged && flipped.report.converged);
  EXPECT_TRUE(sameState(turned.state, flipped.state));
  EXPECT_EQ(turned.state.bevel.flips, 1);
  EXPECT_EQ(turned.state.bevel.orientation, -1);
  EXPECT_GT(model.tip(turned.state)[1], 1.2 + 1.0);  // bent toward +y
  // Duty 1 turns every point: the same.
  const Insertion duty = insertStraight(model, 55.0, 1.2, ws, bevelProgram({}, 1.0));
  EXPECT_TRUE(sameState(duty.state, flipped.state));
}

TEST(BevelRotation, PointsPlacedBeforeAFlipKeepTheirSide) {
  // Turned at 30 mm: the cut up to 30 mm is the unturned one; beyond, the tip bends back.
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion plain = insertStraight(model, 60.0, 0.0, ws);
  const Insertion turned = insertStraight(model, 60.0, 0.0, ws, bevelProgram({30.0}, 0.0));
  ASSERT_TRUE(turned.report.converged);
  EXPECT_EQ(turned.state.bevel.flips, 1);
  ASSERT_EQ(turned.state.bevel.flip_x_mm.size(), 1u);
  EXPECT_NEAR(turned.state.bevel.flip_x_mm[0], 30.0, model.scene().bevel.contact_interval_mm);
  const auto& a = plain.state.rest_path.points();
  const auto& b = turned.state.rest_path.points();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size() && a[i].x_mm < 30.0 - 1e-9; ++i) {
    EXPECT_EQ(a[i], b[i]) << "point " << i << " at x " << a[i].x_mm;
  }
  const double y_plain = model.tip(plain.state)[1];
  const double y_turned = model.tip(turned.state)[1];
  EXPECT_LT(y_plain, -2.0);
  EXPECT_GT(y_turned, y_plain + 1.0);
  EXPECT_GT(model.tip(turned.state)[2], model.tip(plain.state)[2]);  // slope toward +y too
}

TEST(BevelRotation, HalfDutyGoesAboutStraight) {
  // Alternating sides cancels the bevel's bend: the tip stays near the entry line.
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion plain = insertStraight(model, 60.0, 0.0, ws);
  const Insertion half = insertStraight(model, 60.0, 0.0, ws, bevelProgram({}, 0.5));
  ASSERT_TRUE(half.report.converged);
  EXPECT_LT(std::abs(model.tip(half.state)[1]), 0.2 * std::abs(model.tip(plain.state)[1]));
  EXPECT_GT(half.state.bevel.flips, 100);
}

TEST(BevelRotation, ProgramsAreChecked) {
  EXPECT_EQ(bevelFlipsProblem({0.0, 10.0, 10.0}), "");
  EXPECT_NE(bevelFlipsProblem({10.0, 5.0}), "");
  EXPECT_NE(bevelFlipsProblem({-1.0}), "");
  EXPECT_NE(bevelFlipsProblem({std::nan("")}), "");
  EXPECT_EQ(bevelDutyProblem(0.5), "");
  EXPECT_NE(bevelDutyProblem(1.5), "");
  EXPECT_NE(bevelDutyProblem(std::nan("")), "");
}

}  // namespace
}  // namespace needlelab
