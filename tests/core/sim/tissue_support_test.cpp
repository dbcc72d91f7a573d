// Motion driven by the needle (issue 27): a layer on a lateral support of stiffness K, its
// displacement u solved with the needle's equilibrium. A rigid support is fixed tissue; the
// spring law holds; the bordered tangent is the derivative of the bordered residual; the
// exact Jacobian follows the moving tissue; refusals name the field.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/insertion.h"
#include "central_differences.h"
#include "test_scenes.h"
#include "tissue/tissue_motion.h"

namespace needlelab {
namespace {

Scene supported(double k_n_per_mm, double axial_mm = 0.0) {
  Scene s = testing::prostateScene();
  LayerMotion m;
  m.layer = "prostate";
  m.support_n_per_mm = k_n_per_mm;
  m.axial_mm = axial_mm;
  if (axial_mm != 0.0) {
    m.from_depth_mm = 30.0;
    m.to_depth_mm = 50.0;
  }
  s.motion = {m};
  return s;
}

/// Inserted to 60 mm, then base and template moved so that the needle presses on the gland.
Insertion pressed(const NeedleModel& model, Workspace& ws) {
  return insertThenMove(model, 60.0, 0.0, 1.5, -1.0, ws);
}

TEST(TissueSupport, AVeryStiffSupportGivesTheFixedTissueAnswer) {
  const NeedleModel still(testing::prostateScene());
  const NeedleModel rigid(supported(1e9));
  Workspace ws = still.makeWorkspace();
  Workspace ws2 = rigid.makeWorkspace();
  const Insertion a = pressed(still, ws);
  const Insertion b = pressed(rigid, ws2);
  ASSERT_TRUE(a.report.converged) << a.report.message;
  ASSERT_TRUE(b.report.converged) << b.report.message;
  EXPECT_NEAR(rigid.tip(b.state)[1], still.tip(a.state)[1], 1e-6);
  EXPECT_NEAR(rigid.tip(b.state)[2], still.tip(a.state)[2], 1e-8);
  const std::vector<LayerShift> shifts = rigid.layerShifts(b.state);
  ASSERT_EQ(shifts.size(), 1u);
  ASSERT_TRUE(shifts[0].force_n.has_value());
  EXPECT_GT(std::abs(*shifts[0].force_n), 1e-3);  // the needle does press on the gland
  EXPECT_LT(std::abs(shifts[0].lateral_mm), 1e-9);
}

TEST(TissueSupport, ForceAndDisplacementSatisfyTheSpringLawAndTheTissueGivesWay) {
  const double k = 0.05;  // N/mm
  const NeedleModel still(testing::prostateScene());
  const NeedleModel soft(supported(k));
  Workspace ws = soft.makeWorkspace();
  Workspace ws2 = still.makeWorkspace();
  const Insertion b = pressed(soft, ws);
  const Insertion a = pressed(still, ws2);
  ASSERT_TRUE(b.report.converged) << b.report.message;
  const LayerShift s = soft.layerShifts(b.state).at(0);
  ASSERT_TRUE(s.force_n.has_value());
  EXPECT_GT(std::abs(s.lateral_mm), 0.05);
  // K·u = F to the solver's residual tolerance (R_u = K·u − F is one of Newton's residuals).
  EXPECT_NEAR(k * s.lateral_mm, *s.force_n, soft.scene().solver.residual_tol);
  // The tissue moves the way the needle pushes it, and the needle bends less into it.
  EXPECT_GT(s.lateral_mm * *s.force_n, 0.0);
  EXPECT_GT(std::abs(still.tip(a.state)[1] - soft.tip(b.state)[1]), 1e-3);
  // The contact points of the gland, and a target in it, moved with it.
  EXPECT_DOUBLE_EQ(soft.movedPoint(b.state, 50.0, -3.0)[1], -3.0 + s.lateral_mm);
  EXPECT_DOUBLE_EQ(soft.movedPoint(b.state, 15.0, -3.0)[1], -3.0);  // soft tissue: not supported
}

TEST(TissueSupport, TheBorderedTangentIsTheDerivativeOfTheBorderedResidual) {
  const NeedleModel model(supported(0.05));
  Workspace ws = model.makeWorkspace();
  const Insertion ins = pressed(model, ws);
  ASSERT_TRUE(ins.report.converged);
  const int n = model.dofCount();
  const int m = model.supportCount();
  ASSERT_EQ(m, 1);
  Eigen::VectorXd u(m);
  u[0] = ins.state.motion.lateral_mm[4];
  ASSERT_NE(u[0], 0.0);
  Eigen::VectorXd r0, rp, rm;
  Eigen::MatrixXd tangent;
  model.borderedResidualAndTangent(ins.state, u, ws, r0, &tangent);
  EXPECT_LT(r0.lpNorm<Eigen::Infinity>(), 1e-7);  // an equilibrium of the bordered system
  const double h = 1e-6;
  const double scale = tangent.lpNorm<Eigen::Infinity>();
  double worst = 0.0;
  for (int c = 2; c < n + m; ++c) {
    SimState p = ins.state, q = ins.state;
    Eigen::VectorXd up = u, um = u;
    if (c < n) {
      p.dofs[c] += h;
      q.dofs[c] -= h;
    } else {
      up[c - n] += h;
      um[c - n] -= h;
    }
    model.borderedResidualAndTangent(p, up, ws, rp, nullptr);
    model.borderedResidualAndTangent(q, um, ws, rm, nullptr);
    const Eigen::VectorXd fd = (rp - rm) / (2.0 * h);
    worst = std::max(worst, (fd.tail(n + m - 2) - tangent.col(c).tail(n + m - 2)).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(worst, 1e-6 * scale);
  // The coupling is there (a column of B) and the system is symmetric.
  EXPECT_GT(tangent.col(n).head(n).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_LT((tangent - tangent.transpose()).lpNorm<Eigen::Infinity>(), 1e-12 * scale);
}

TEST(TissueSupport, NewtonConvergesQuadraticallyWithTheSupports) {
  // From the fixed-tissue equilibrium the soft support's solve needs a few iterations, as
  // many as a comparable change of the fixed problem: the tangent is consistent.
  const NeedleModel soft(supported(0.05));
  Workspace ws = soft.makeWorkspace();
  Insertion ins = insertStraight(soft, 60.0, 0.0, ws);
  ASSERT_TRUE(ins.report.converged);
  const SolveReport r = soft.solveAt(Inputs(ins.state.inputs[0], 1.5, -1.0), ins.state, ws);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.newton_iterations, 6 * r.solves);
  EXPECT_EQ(r.halvings, 0);
}

using testing::centralDifferences;

TEST(TissueSupport, TheExactJacobianFollowsTheSupportedTissue) {
  Scene scene = supported(0.05);
  scene.solver.residual_tol = 1e-13;
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  SimState s = model.initialState(0.0);
  ASSERT_TRUE(model.moveTo(Inputs(55.3 - model.lengthMm(), 0.0, 0.0), s, ws).converged);
  ASSERT_TRUE(model.moveTo(Inputs(s.inputs[0], 1.2, -0.8), s, ws).converged);
  const double eps = 1e-3;
  Eigen::Matrix3d exact, fd = centralDifferences(model, s, ws, eps);
  ASSERT_TRUE(model.tipJacobian(s, ws, exact, eps));
  EXPECT_LT((exact - fd).lpNorm<Eigen::Infinity>(), 1e-4 * fd.lpNorm<Eigen::Infinity>())
      << exact << "\nagainst\n" << fd;
  // And it differs from the fixed tissue's: the support matters to the controllers.
  const NeedleModel still(testing::prostateScene());
  Workspace ws2 = still.makeWorkspace();
  SimState f = still.initialState(0.0);
  ASSERT_TRUE(still.moveTo(Inputs(55.3 - still.lengthMm(), 0.0, 0.0), f, ws2).converged);
  ASSERT_TRUE(still.moveTo(Inputs(f.inputs[0], 1.2, -0.8), f, ws2).converged);
  Eigen::Matrix3d fixed;
  ASSERT_TRUE(still.tipJacobian(f, ws2, fixed, eps));
  EXPECT_GT((exact - fixed).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(TissueSupport, CombinesWithAnAxialRampAndRetracts) {
  const NeedleModel model(supported(0.05, 4.0));
  Workspace ws = model.makeWorkspace();
  Insertion ins = pressed(model, ws);
  ASSERT_TRUE(ins.report.converged) << ins.report.message;
  LayerShift s = model.layerShifts(ins.state).at(0);
  EXPECT_DOUBLE_EQ(s.axial_mm, 4.0);
  EXPECT_NEAR(0.05 * s.lateral_mm, *s.force_n, model.scene().solver.residual_tol);
  // Back out of the tissue: no force, the gland returns to its place.
  ASSERT_TRUE(model.moveTo(Inputs(-5.0 - model.lengthMm(), 0.0, 0.0), ins.state, ws).converged);
  s = model.layerShifts(ins.state).at(0);
  EXPECT_NEAR(*s.force_n, 0.0, 1e-12);
  EXPECT_NEAR(s.lateral_mm, 0.0, 1e-9);
}

TEST(TissueSupport, BadSupportsAreRefusedByName) {
  auto why = [](LayerMotion m) {
    Scene s = testing::prostateScene();
    m.layer = m.layer.empty() ? "prostate" : m.layer;
    s.motion = {m};
    return validateScene(s);
  };
  LayerMotion m;
  for (double k : {0.0, -1.0, 2e12}) {
    m.support_n_per_mm = k;
    EXPECT_NE(why(m).find("motion[0].support_n_per_mm: "), std::string::npos) << k;
    EXPECT_NE(why(m).find("is outside (0, "), std::string::npos) << why(m);
  }
  m.support_n_per_mm = std::nan("");
  EXPECT_NE(why(m).find("motion[0].support_n_per_mm: must be a finite number"), std::string::npos);
  m.support_n_per_mm = std::numeric_limits<double>::infinity();
  EXPECT_NE(why(m).find("motion[0].support_n_per_mm: must be a finite number"), std::string::npos);
  m.support_n_per_mm = 1.0;
  m.lateral_mm = 2.0;
  EXPECT_NE(why(m).find("motion[0].support_n_per_mm: a supported layer's lateral displacement is solved"),
            std::string::npos);
  m.lateral_mm = 0.0;
  EXPECT_EQ(why(m), "");
  m.layer = "gland";
  EXPECT_NE(why(m).find("motion[0].layer: no layer named 'gland'"), std::string::npos);
}

}  // namespace
}  // namespace needlelab
