// Prescribed tissue motion (tissue/tissue_motion.h): off by default, nothing before its ramp,
// closed-form equivalences with a still tissue, refusals by name.
#include "tissue/tissue_motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/insertion.h"
#include "test_scenes.h"

namespace needlelab {
namespace {

LayerMotion motion(const char* layer, double lateral, double axial, double from, double to) {
  LayerMotion m;
  m.layer = layer;
  m.lateral_mm = lateral;
  m.axial_mm = axial;
  m.from_depth_mm = from;
  m.to_depth_mm = to;
  return m;
}

bool sameState(const SimState& a, const SimState& b) {
  return a.inputs == b.inputs && (a.dofs.array() == b.dofs.array()).all() &&
         a.rest_path.points() == b.rest_path.points() && a.template_force_n == b.template_force_n;
}

TEST(TissueMotion, TheRampIsZeroBeforeFromOneAfterToAndAStepOrAlwaysAtEqualDepths) {
  const LayerMotion ramp = motion("p", 3.0, 0.0, 40.0, 60.0);
  EXPECT_EQ(ramp.ramp(39.999), 0.0);
  EXPECT_DOUBLE_EQ(ramp.ramp(50.0), 0.5);
  EXPECT_EQ(ramp.ramp(60.0), 1.0);
  EXPECT_EQ(ramp.ramp(80.0), 1.0);
  const LayerMotion step = motion("p", 3.0, 0.0, 45.0, 45.0);
  EXPECT_EQ(step.ramp(44.9), 0.0);
  EXPECT_EQ(step.ramp(45.0), 1.0);
  EXPECT_EQ(motion("p", 3.0, 0.0, 0.0, 0.0).ramp(-10.0), 1.0);  // displaced from the start
}

TEST(TissueMotion, ARampStartingAtDChangesNothingBeforeTheTipReachesD) {
  Scene moving = testing::prostateScene();
  moving.motion = {motion("prostate", 3.0, 4.0, 40.0, 60.0)};
  const NeedleModel still(testing::prostateScene());
  const NeedleModel moved(moving);
  Workspace ws = still.makeWorkspace();
  Workspace ws2 = moved.makeWorkspace();
  // Step by step up to just before D, with a lateral move on the way: bit for bit the same.
  SimState a = still.initialState(0.5);
  SimState b = moved.initialState(0.5);
  for (double depth : {10.0, 25.0, 33.0, 39.75}) {
    ASSERT_TRUE(still.moveTo(Inputs(depth - 170.0, 0.8, 0.3), a, ws).converged);
    ASSERT_TRUE(moved.moveTo(Inputs(depth - 170.0, 0.8, 0.3), b, ws2).converged);
    EXPECT_TRUE(sameState(a, b)) << "at depth " << depth;
  }
  EXPECT_EQ(moved.layerShifts(b).at(0).lateral_mm, 0.0);
  // Past D the tissue moves, and the needle with it (toward +y, the prostate's motion).
  ASSERT_TRUE(still.moveTo(Inputs(55.0 - 170.0, 0.8, 0.3), a, ws).converged);
  ASSERT_TRUE(moved.moveTo(Inputs(55.0 - 170.0, 0.8, 0.3), b, ws2).converged);
  EXPECT_DOUBLE_EQ(moved.layerShifts(b).at(0).lateral_mm, 3.0 * 0.75);
  EXPECT_DOUBLE_EQ(moved.layerShifts(b).at(0).axial_mm, 4.0 * 0.75);
  EXPECT_GT(moved.tip(b)[1] - still.tip(a)[1], 0.3);
  // The cut path stays ordered in x however the tissue moved.
  const auto& pts = b.rest_path.points();
  EXPECT_TRUE(std::is_sorted(pts.begin(), pts.end(),
                             [](const ContactPoint& p, const ContactPoint& q) { return p.x_mm < q.x_mm; }));
}

TEST(TissueMotion, AUniformLateralDisplacementEqualsShiftingTheNeedleTheOtherWay) {
  // All tissue displaced by D from the start is the still tissue seen by a needle whose base,
  // template and entry are shifted by −D: every answer is the still one plus D.
  const double d = 2.5;
  Scene moving = testing::prostateScene();
  for (const Layer& l : moving.tissue.layers) moving.motion.push_back(motion(l.name.c_str(), d, 0.0, 0.0, 0.0));
  const NeedleModel still(testing::prostateScene());
  const NeedleModel moved(moving);
  Workspace ws = still.makeWorkspace();
  const Insertion a = insertThenMove(still, 60.0, -d, 1.0 - d, -0.4 - d, ws);
  const Insertion b = insertThenMove(moved, 60.0, 0.0, 1.0, -0.4, ws);
  ASSERT_TRUE(a.report.converged && b.report.converged);
  // Equal to the solver's tolerance (Newton stops at a residual of 1e-8 N, not at the same
  // iterate; 1e-8 N at the tip turns its slope by ~1e-9, and the runs differ by ~3e-11).
  EXPECT_NEAR(moved.tip(b.state)[1], still.tip(a.state)[1] + d, 1e-8);
  EXPECT_NEAR(moved.tip(b.state)[2], still.tip(a.state)[2], 1e-10);
  EXPECT_NEAR(b.state.template_force_n, a.state.template_force_n, 1e-9);
  ASSERT_EQ(a.state.rest_path.size(), b.state.rest_path.size());
  for (std::size_t i = 0; i < a.state.rest_path.size(); ++i) {
    EXPECT_NEAR(b.state.rest_path.points()[i].r_mm, a.state.rest_path.points()[i].r_mm + d, 1e-8);
  }
  // A target planned in the tissue moves with it.
  const std::array<double, 2> t = moved.movedPoint(b.state, 50.0, -3.0);
  EXPECT_DOUBLE_EQ(t[0], 50.0);
  EXPECT_DOUBLE_EQ(t[1], -3.0 + d);
}

TEST(TissueMotion, AnAxialDisplacementFromTheStartEqualsAPhantomWithTheLayersMoved) {
  // The prostate pushed 5 mm deeper from the start: the soft tissue in front stretches to
  // [10, 25.5), the prostate spans [25.5, 80.5): the same as a still phantom built so.
  Scene moving = testing::prostateScene();
  moving.motion = {motion("prostate", 0.0, 5.0, 0.0, 0.0)};
  Scene built = testing::prostateScene();
  built.tissue.layers[3].x_end_mm = 25.5;
  built.tissue.layers[4].x_start_mm = 25.5;
  built.tissue.layers[4].x_end_mm = 80.5;
  const NeedleModel moved(moving);
  const NeedleModel still(built);
  Workspace ws = still.makeWorkspace();
  const Insertion a = insertThenMove(still, 70.0, 0.0, 1.5, 0.5, ws);
  const Insertion b = insertThenMove(moved, 70.0, 0.0, 1.5, 0.5, ws);
  ASSERT_TRUE(a.report.converged && b.report.converged);
  EXPECT_NEAR(moved.tip(b.state)[1], still.tip(a.state)[1], 1e-10);
  EXPECT_EQ(moved.layersOf(b.state)[3].x_end_mm, 25.5);
  EXPECT_EQ(moved.layersOf(b.state)[4].x_start_mm, 25.5);
  // A target moves with its layer; one in the stretched layer in front moves affinely.
  EXPECT_DOUBLE_EQ(moved.movedPoint(b.state, 50.0, -3.0)[0], 55.0);
  EXPECT_DOUBLE_EQ(moved.movedPoint(b.state, 15.25, 0.0)[0], 10.0 + 5.25 * 15.5 / 10.5);
  EXPECT_DOUBLE_EQ(moved.movedPoint(b.state, 5.0, 0.0)[0], 5.0);  // untouched layer
}

TEST(TissueMotion, NoMotionIsTheDefaultAndLeavesTheStateEmpty) {
  const NeedleModel model(testing::prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion a = insertStraight(model, 40.0, 0.0, ws);
  EXPECT_FALSE(a.state.motion.active());
  EXPECT_TRUE(model.layerShifts(a.state).empty());
  EXPECT_TRUE(Scene{}.motion.empty());
}

TEST(TissueMotion, BadMotionIsRefusedByName) {
  const std::vector<Layer> layers = testing::prostateScene().tissue.layers;
  auto why = [&](std::vector<LayerMotion> m) { return validateMotion(layers, m); };
  EXPECT_EQ(why({motion("prostate", 3.0, 5.0, 40.0, 60.0)}), "");
  EXPECT_NE(why({motion("prostat", 3.0, 0.0, 0.0, 0.0)}).find("motion[0].layer: no layer named 'prostat'"),
            std::string::npos);
  EXPECT_NE(why({motion("fat", 1.0, 0.0, 0.0, 0.0), motion("fat", 2.0, 0.0, 0.0, 0.0)})
                .find("motion[1].layer: layer 'fat' is already moved by motion[0]"),
            std::string::npos);
  EXPECT_NE(why({motion("prostate", 3.0, 0.0, 60.0, 40.0)}).find("motion[0].from_depth_mm: 60"),
            std::string::npos);
  EXPECT_NE(why({motion("prostate", std::nan(""), 0.0, 0.0, 0.0)}).find("motion[0].lateral_mm: must be a finite"),
            std::string::npos);
  EXPECT_NE(why({motion("prostate", 0.0, 80.0, 0.0, 0.0)}).find("motion[0].axial_mm: 80 is outside"),
            std::string::npos);
  EXPECT_NE(why({motion("prostate", 0.0, -15.0, 0.0, 0.0)}).find("layer 'soft tissue' would span"),
            std::string::npos);
  EXPECT_NE(why({motion("muscle", 0.0, 1.0, 0.0, 0.0), motion("soft tissue", 0.0, 1.0, 0.0, 0.0)})
                .find("touch and both move axially"),
            std::string::npos);
  // The scene's validation (and so every model and phantom file) applies it.
  Scene s = testing::prostateScene();
  s.motion = {motion("liver", 1.0, 0.0, 0.0, 0.0)};
  EXPECT_NE(validateScene(s).find("motion[0].layer"), std::string::npos);
  EXPECT_THROW(NeedleModel{s}, std::invalid_argument);
}

}  // namespace
}  // namespace needlelab
