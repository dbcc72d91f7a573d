// The general law: input and output subsets, weighted least squares, redundancy resolution
// and the constrained (QP) step, on linear plants with closed-form answers.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "control/law.h"
#include "sim/scene.h"
#include "support/compare.h"
#include "support/law_fixtures.h"

namespace needlelab {
namespace {

using testing::compareMatrices;
using testing::unbounded;
using testing::wellConditioned;

LawStep stepOf(const ControllerSettings& s, const Eigen::Vector3d& e, const Inputs& u,
               const Inputs& u0, const StretchSensitivity* stretch = nullptr,
               const Eigen::Matrix3d& j = wellConditioned()) {
  return ResolvedRateLaw(s).step(LawInput{j, e, u, 0.0, u0, stretch});
}

const Inputs kStart(-150.0, 0.0, 0.0);
const Eigen::Vector3d kError(-2.0, 0.4, 0.02);

TEST(GeneralLaw, TheDefaultSettingsTakeThePapersSquarePathBitForBit) {
  // The paper's step in closed form, computed here independently of the law: Δx = −J⁻¹·Kp·e
  // (J square and regular, well within the condition bound), then regulation, the insertion
  // bound and the workspace.
  ControllerSettings s;  // the defaults: all inputs and outputs, no constraints, regulated
  s.max_insertion_step_mm = 1.0;
  s.lateral_limit_mm = 40.0;
  const Inputs u(-150.0, 0.3, -39.8);  // the template near the edge of the workspace
  const Eigen::Vector3d e(-4.0, 4.0, 0.05);
  const Eigen::Vector3d raw = -wellConditioned().inverse() * s.kp.cwiseProduct(e);
  Eigen::Vector3d expected = raw;
  const double lateral = std::max(std::abs(raw[1]), std::abs(raw[2]));
  ASSERT_GT(lateral, s.regulation_bound_mm);  // the case regulates, clips and limits
  expected.tail<2>() *= s.regulation_bound_mm / lateral;
  ASSERT_GT(std::abs(expected[0]), 1.0);
  expected[0] = std::copysign(1.0, expected[0]);
  for (int a = 1; a <= 2; ++a) expected[a] = std::clamp(u[a] + expected[a], -40.0, 40.0) - u[a];
  ASSERT_NE(expected[2], raw[2] * s.regulation_bound_mm / lateral);  // the workspace acted

  const LawStep square = ResolvedRateLaw(s).step(wellConditioned(), e, u);
  EXPECT_TRUE(compareMatrices(square.dx_raw, raw, 1e-12));
  EXPECT_TRUE(compareMatrices(square.dx_applied, expected, 1e-12));
  EXPECT_TRUE(square.regulated && square.insertion_clipped && square.lateral_limited);

  // The law's entry point with the default settings is that step to the last bit ...
  const LawStep a = stepOf(s, e, u, u);
  EXPECT_TRUE(compareMatrices(a.dx_applied, square.dx_applied, 0.0));
  EXPECT_EQ(a.regulated, square.regulated);
  EXPECT_EQ(a.insertion_clipped, square.insertion_clipped);
  EXPECT_EQ(a.lateral_limited, square.lateral_limited);
  // ... and so is the general path's where no bound of its QP acts (a budget that never
  // binds sends it there; at the workspace's edge its QP lets the base take over instead).
  ControllerSettings general = s;
  general.base_budget_mm = 400.0;
  ASSERT_TRUE(usesGeneralLaw(general));
  const Inputs inside(-150.0, 0.3, -2.0);
  const LawStep g = stepOf(general, e, inside, inside);
  const LawStep paper = ResolvedRateLaw(s).step(wellConditioned(), e, inside);
  EXPECT_TRUE(paper.regulated && paper.insertion_clipped && !paper.lateral_limited);
  EXPECT_TRUE(compareMatrices(g.dx_raw, paper.dx_raw, 0.0));
  EXPECT_TRUE(compareMatrices(g.dx_applied, paper.dx_applied, 0.0));
}

TEST(GeneralLaw, ExcludedInputsNeverMove) {
  for (const char* inputs : {"insert,template", "insert,base", "base,template", "template"}) {
    ControllerSettings s = unbounded();
    s.inputs = inputs;
    const LawStep st = stepOf(s, kError, Inputs(-150.0, 1.0, -2.0), kStart);
    std::string why;
    const AxisMask mask = *parseInputSelection(inputs, why);
    for (int a = 0; a < 3; ++a) {
      if (!mask[a]) {
        EXPECT_EQ(st.dx_applied[a], 0.0) << inputs << " axis " << a;
        EXPECT_EQ(st.dx_raw[a], 0.0) << inputs << " axis " << a;
      }
    }
  }
}

TEST(GeneralLaw, FewerInputsThanOutputsIsWeightedLeastSquares) {
  ControllerSettings s = unbounded();
  s.inputs = "insert,template";
  s.output_weights = Eigen::Vector3d(0.5, 2.0, 30.0);
  const LawStep st = stepOf(s, kError, kStart, kStart);
  // Columns 0 and 2 of J; Δx = −(JᵀWJ)⁻¹JᵀW·Kp·e.
  Eigen::Matrix<double, 3, 2> j;
  j.col(0) = wellConditioned().col(0);
  j.col(1) = wellConditioned().col(2);
  const Eigen::Matrix3d w = s.output_weights.asDiagonal();
  const Eigen::Vector3d v = s.kp.cwiseProduct(kError);
  const Eigen::Vector2d expected = -(j.transpose() * w * j).inverse() * j.transpose() * w * v;
  EXPECT_NEAR(st.dx_raw[0], expected[0], 1e-12);
  EXPECT_NEAR(st.dx_raw[2], expected[1], 1e-12);
  EXPECT_EQ(st.dx_raw[1], 0.0);
  const Eigen::Vector3d residual = j * expected + v;
  EXPECT_NEAR(st.ls_residual, std::sqrt(residual.dot(w * residual)), 1e-12);
  EXPECT_GT(st.ls_residual, 1e-4);  // three outputs, two inputs: not all of it can be done
  // Zero weights mean the gains.
  s.output_weights.setZero();
  const LawStep by_gains = stepOf(s, kError, kStart, kStart);
  const Eigen::Matrix3d kp = s.kp.asDiagonal();
  const Eigen::Vector2d with_kp = -(j.transpose() * kp * j).inverse() * j.transpose() * kp * v;
  EXPECT_NEAR(by_gains.dx_raw[2], with_kp[1], 1e-12);
}

class Redundancy : public ::testing::Test {
 protected:
  Redundancy() {
    s_ = unbounded();
    s_.outputs = "x,y";
    j2_ = wellConditioned().topRows<2>();
    const Eigen::Vector2d v = s_.kp.head<2>().cwiseProduct(kError.head<2>());
    min_norm_ = -j2_.transpose() * (j2_ * j2_.transpose()).inverse() * v;
  }
  ControllerSettings s_;
  Eigen::Matrix<double, 2, 3> j2_;
  Eigen::Vector3d min_norm_;
  const Inputs u_{-150.0, 3.0, -1.5};
};

TEST_F(Redundancy, MinNormIsThePseudoInverseStep) {
  const LawStep st = stepOf(s_, kError, u_, kStart);
  EXPECT_TRUE(compareMatrices(st.dx_raw, min_norm_, 1e-12));
}

TEST_F(Redundancy, MinEffortPullsBaseAndTemplateBackInTheNullSpace) {
  s_.redundancy = "min-effort";
  s_.nullspace_gain = 0.3;
  const LawStep st = stepOf(s_, kError, u_, kStart);
  const Eigen::Vector3d extra = st.dx_raw - min_norm_;
  EXPECT_GT(extra.norm(), 1e-3);
  // The outputs do not change to first order.
  EXPECT_LE((j2_ * extra).norm(), 1e-12);
  // The null-space step is the projection of z = −k·(u − u⁽⁰⁾) (lateral only).
  const Eigen::Vector3d z(0.0, -0.3 * 3.0, -0.3 * -1.5);
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() -
                            j2_.transpose() * (j2_ * j2_.transpose()).inverse() * j2_;
  EXPECT_TRUE(compareMatrices(extra, p * z, 1e-12));
  // It reduces the lateral offsets: effort falls.
  EXPECT_LT(extra.tail<2>().dot((u_ - kStart).tail<2>()), 0.0);
}

TEST_F(Redundancy, MaxStretchMovesUpTheStretchGradientInTheNullSpace) {
  s_.kind = "mech";
  s_.redundancy = "max-stretch";
  s_.stretch_ascent_mm = 0.25;
  StretchSensitivity stretch;
  stretch.min_stretch = 0.9;
  stretch.gradient = Eigen::Vector3d(0.001, -0.02, 0.05);
  const LawStep st = stepOf(s_, kError, u_, kStart, &stretch);
  const Eigen::Vector3d extra = st.dx_raw - min_norm_;
  EXPECT_LE((j2_ * extra).norm(), 1e-12);
  EXPECT_GT(stretch.gradient.dot(extra), 0.0);
  EXPECT_LE(extra.norm(), 0.25 + 1e-12);
  EXPECT_NEAR(st.predicted_stretch, 0.9 + stretch.gradient.dot(st.dx_applied), 1e-12);
}

TEST(ConstrainedLaw, BudgetsHoldAndTheOtherInputTakesOver) {
  ControllerSettings s = unbounded();
  const Eigen::Vector3d e(0.0, 3.0, 0.0);  // a lateral error only
  const LawStep free = stepOf(s, e, kStart, kStart);
  ASSERT_GT(std::abs(free.dx_applied[2]), 0.5);
  s.template_budget_mm = 0.5;
  const Inputs u(-150.0, 0.0, 0.2);  // the template already 0.2 mm out
  const LawStep st = stepOf(s, e, u, kStart);
  EXPECT_FALSE(st.infeasible);
  EXPECT_TRUE(st.template_budget_active);
  EXPECT_LE(std::abs(u[2] + st.dx_applied[2] - kStart[2]), 0.5 + 1e-12);
  EXPECT_NEAR(std::abs(u[2] + st.dx_applied[2]), 0.5, 1e-9);  // pressed against the budget
  // The base does more than it would unconstrained, to keep the tracking.
  EXPECT_GT(std::abs(st.dx_applied[1]), std::abs(free.dx_applied[1]));
}

TEST(ConstrainedLaw, TheQpWithNothingBindingIsTheResolvedRateStep) {
  ControllerSettings s = unbounded();
  s.template_budget_mm = 100.0;
  s.base_budget_mm = 100.0;
  const LawStep st = stepOf(s, kError, kStart, kStart);
  const LawStep free = ResolvedRateLaw(unbounded()).step(wellConditioned(), kError, kStart);
  EXPECT_TRUE(compareMatrices(st.dx_applied, free.dx_applied, 1e-9));
  EXPECT_FALSE(st.base_budget_active || st.template_budget_active || st.stretch_active);
}

TEST(ConstrainedLaw, PredictedStretchStaysAtTheMinimum) {
  ControllerSettings s = unbounded();
  s.kind = "mech";
  s.min_stretch = 0.95;
  StretchSensitivity stretch;
  stretch.min_stretch = 0.96;
  stretch.gradient = Eigen::Vector3d(-0.002, 0.0, -0.04);  // the template step compresses
  const Eigen::Vector3d e(-1.0, -2.0, 0.0);                 // asks for a large template move
  const LawStep free = stepOf(unbounded(), e, kStart, kStart);
  ASSERT_LT(0.96 + stretch.gradient.dot(free.dx_applied), 0.95);
  const LawStep st = stepOf(s, e, kStart, kStart, &stretch);
  EXPECT_FALSE(st.infeasible);
  EXPECT_TRUE(st.stretch_active);
  EXPECT_NEAR(st.predicted_stretch, 0.95, 1e-9);
  EXPECT_GE(0.96 + stretch.gradient.dot(st.dx_applied), 0.95 - 1e-9);
}

TEST(ConstrainedLaw, PastTheMinimumStretchTheStepMayNotCompressFurther) {
  ControllerSettings s = unbounded();
  s.kind = "mech";
  s.min_stretch = 0.95;
  StretchSensitivity stretch;
  stretch.min_stretch = 0.94;
  stretch.gradient = Eigen::Vector3d(0.0, 0.01, -0.03);
  const LawStep st = stepOf(s, Eigen::Vector3d(-1.0, -2.0, 0.0), kStart, kStart, &stretch);
  EXPECT_FALSE(st.infeasible);
  EXPECT_TRUE(st.stretch_active);
  EXPECT_GE(st.predicted_stretch, 0.94 - 1e-9);
  // And the trust region holds the lateral moves.
  EXPECT_LE(st.dx_applied.tail<2>().cwiseAbs().maxCoeff(), s.stretch_trust_region_mm + 1e-12);
}

TEST(ConstrainedLaw, ConstraintsThatHoldTheTipAwayAreInfeasible) {
  // At the stretch limit, and the only input that could steer compresses the tissue.
  ControllerSettings s = unbounded();
  s.kind = "mech";
  s.min_stretch = 0.95;
  s.inputs = "template";
  StretchSensitivity stretch;
  stretch.min_stretch = 0.95;
  stretch.gradient = Eigen::Vector3d(0.0, 0.0, -0.04);
  const LawStep st = stepOf(s, Eigen::Vector3d(0.0, -2.0, 0.0), kStart, kStart, &stretch);
  EXPECT_TRUE(st.infeasible);
  EXPECT_TRUE(st.stretch_active);
  EXPECT_NE(std::string(st.infeasible_reason).find("hold the tip"), std::string::npos);
  // Budgets that hold base and template where they are.
  ControllerSettings b = unbounded();
  b.inputs = "base,template";
  b.base_budget_mm = 0.2;
  b.template_budget_mm = 0.2;
  const LawStep stuck = stepOf(b, Eigen::Vector3d(0.0, 5.0, 0.0), Inputs(-150.0, 0.2, -0.2), kStart);
  EXPECT_TRUE(stuck.infeasible);
  EXPECT_TRUE(stuck.base_budget_active && stuck.template_budget_active);
}

TEST(Settings, SubsetsAndConstraintOptionsAreChecked) {
  std::string why;
  EXPECT_FALSE(parseInputSelection("insert,foo", why));
  EXPECT_NE(why.find("'foo' is not one of insert, base, template"), std::string::npos);
  EXPECT_FALSE(parseInputSelection("base,base", why));
  EXPECT_NE(why.find("twice"), std::string::npos);
  EXPECT_FALSE(parseOutputSelection("", why));
  ControllerSettings s;
  s.min_stretch = 0.9;  // "data": no model to predict the stretch
  EXPECT_NE(validateControllerSettings(s).find("controller.min_stretch: needs a mechanics-based"),
            std::string::npos);
  s = ControllerSettings{};
  s.redundancy = "max-effort";
  EXPECT_NE(validateControllerSettings(s).find("controller.redundancy: unknown"), std::string::npos);
  s = ControllerSettings{};
  s.template_budget_mm = -1.0;
  EXPECT_NE(validateControllerSettings(s).find("controller.template_budget_mm: -1 is outside"),
            std::string::npos);
  // The lateral workspace is within the model's lateral range (it was up to 500 mm).
  s = ControllerSettings{};
  s.lateral_limit_mm = 500.0;
  EXPECT_NE(validateControllerSettings(s).find(
                "controller.lateral_limit_mm: 500 is outside [0.1, 100] mm"),
            std::string::npos)
      << validateControllerSettings(s);
  s.lateral_limit_mm = kRanges.lateral_mm.max;
  EXPECT_EQ(validateControllerSettings(s), "");
  s = ControllerSettings{};
  EXPECT_TRUE(setControllerField(s, "output_weights", "1,2,0.5", why));
  EXPECT_TRUE(compareMatrices(s.output_weights, Eigen::Vector3d(1, 2, 0.5), 0.0));
  EXPECT_FALSE(setControllerField(s, "output_weights", "1,2", why));
  EXPECT_FALSE(setControllerField(s, "min_stretch", "lots", why));
  EXPECT_FALSE(setControllerField(s, "no_such_key", "1", why));
}

}  // namespace
}  // namespace needlelab
