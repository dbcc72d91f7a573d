#include "sim/needle_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sim/insertion.h"
#include "support/compare.h"
#include "test_scenes.h"

namespace needlelab {
namespace {

using testing::emptyScene;
using testing::prostateScene;

// Clamped base with v(0) = a, slope 0, roller at arclength p with v(p) = b, free overhang to
// the tip, no load: the beam is the cubic v = a + c2 s² + c3 s³ with v''(p) = 0, straight
// beyond p. Hermite elements reproduce cubics exactly, so nodal values match to rounding.
TEST(NeedleModel, ClampedRollerBeamMatchesClosedForm) {
  Scene scene = emptyScene();
  scene.needle_template.enabled = true;
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  // Tip 10.3 mm before the skin: the template (x = −22) sits inside an element.
  SimState s = model.initialState(0.0, -10.3);
  const double a = 1.5, b = -0.5;
  const SolveReport r = model.solveAt(Inputs(s.inputs[0], a, b), s, ws);
  ASSERT_TRUE(r.converged) << r.message;

  double p = 0.0;
  ASSERT_TRUE(model.templateActive(s.inputs, &p));
  EXPECT_NEAR(p, 158.3, 1e-9);
  const double c3 = (a - b) / (2 * p * p * p);
  const double c2 = -3 * c3 * p;
  for (double sarc : {0.0, 17.25, 80.0, 158.3}) {
    const double v = a + c2 * sarc * sarc + c3 * sarc * sarc * sarc;
    // Exact up to rounding; K has condition number ~1e8 (12EI/h³ against 3EI/L³).
    EXPECT_NEAR(model.deflectionAt(s, sarc)[0], v, 1e-8) << "s " << sarc;
  }
  const double vp = b;
  const double slope_p = 2 * c2 * p + 3 * c3 * p * p;
  const TipState tip = model.tip(s);
  const double L = model.lengthMm();
  EXPECT_NEAR(tip[1], vp + slope_p * (L - p), 1e-8);
  EXPECT_NEAR(tip[2], slope_p, 1e-10);

  // Reactions: the template carries the shear EI·v''' = 6·EI·c3 and balances the base.
  const Reactions re = model.reactions(s, ws);
  const double ei = scene.needle.bendingStiffnessNmm2();
  EXPECT_NEAR(std::abs(re.template_force_n), 6 * ei * std::abs(c3), 1e-9);
  EXPECT_NEAR(re.base_force_n + re.template_force_n, 0.0, 1e-9);
}

// Semi-infinite beam on a Winkler foundation of modulus k with the end displaced by δ and
// its slope held at zero: v(x) = δ·e^(−βx)(cos βx + sin βx), β = (k/4EI)^(1/4). Nearly linear
// tissue (t_ref huge) and a needle lying entirely in it, 9.4/β long, approximate it.
TEST(NeedleModel, BeamOnElasticFoundationMatchesClosedForm) {
  Scene scene = emptyScene();
  scene.needle.element_length_mm = 0.5;
  scene.tissue.layers = {{"foundation", 0.0, 500.0, 3.2e5, 1.0, 1e9}};
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  SimState s = model.initialState(0.0, -model.lengthMm());  // base at x = −170
  s.inputs[0] = 0.0;                                        // base at the skin
  s.rest_path.clear();
  for (double x = 0.0; x <= 170.0 + 1e-9; x += 0.5) s.rest_path.append({x, 0.0});
  const double delta = 0.8;
  const SolveReport r = model.solveAt(Inputs(0.0, delta, 0.0), s, ws);
  ASSERT_TRUE(r.converged) << r.message;

  const double k = 3.0 * 3.2e5 * kPascalToNPerMm2;
  const double beta = std::pow(k / (4.0 * scene.needle.bendingStiffnessNmm2()), 0.25);
  for (double x : {0.0, 5.0, 12.5, 25.0, 40.0, 60.0}) {
    const double v = delta * std::exp(-beta * x) * (std::cos(beta * x) + std::sin(beta * x));
    EXPECT_NEAR(model.deflectionAt(s, x)[0], v, 2e-4 * delta) << "x " << x;
  }
}

TEST(NeedleModel, MeshRefinementConverges) {
  // Tip deflection after a 40 mm insertion for h = 10, 5, 2.5, 1.25 mm: successive
  // differences shrink, and 1.25 mm is within 1e-6 of the finer meshes' answer (the
  // deflection varies over ~1/β ≈ 60 mm, so even coarse Hermite meshes are close).
  // Segments are split at the rest path's kinks so that only the mesh error remains.
  std::vector<double> tips;
  for (double h : {10.0, 5.0, 2.5, 1.25}) {
    Scene scene = prostateScene();
    scene.needle.element_length_mm = h;
    scene.solver.split_at_contact_points = true;
    const NeedleModel model(scene);
    Workspace ws = model.makeWorkspace();
    const Insertion ins = insertStraight(model, 40.0, 0.0, ws);
    ASSERT_TRUE(ins.report.converged);
    tips.push_back(model.tip(ins.state)[1]);
  }
  const double d1 = std::abs(tips[0] - tips[1]);
  const double d2 = std::abs(tips[1] - tips[2]);
  const double d3 = std::abs(tips[2] - tips[3]);
  EXPECT_GT(d1, d2);
  EXPECT_GT(d2, d3);
  EXPECT_LT(d3, 1e-6);
  EXPECT_GT(d1, 1e-6);  // the coarsest mesh is measurably off
}

// A stiff needle on a fine mesh: the rounding floor of K·d (∝ EI/h³) exceeds the whole
// tissue load, so the straight start already "met" the raised tolerance and the solver
// returned it after zero Newton iterations as converged (tip y exactly 0 at h = 0.2 mm, a
// 10 mm tungsten rod). Below the floor a solve now needs a negligible Newton correction.
TEST(NeedleModel, AResidualBelowTheRoundingFloorIsNotAcceptedUnsolved) {
  const auto tipAt = [](double h, double step_tol_mm, int max_iterations, SolveReport* report) {
    Scene scene = prostateScene();
    scene.needle.outer_diameter_mm = 10.0;
    scene.needle.inner_diameter_mm = 0.0;
    scene.needle.youngs_modulus_mpa = 1.0e6;
    scene.needle.element_length_mm = h;
    scene.solver.rounding_step_tol_mm = step_tol_mm;
    scene.solver.max_newton_iterations = max_iterations;
    const NeedleModel model(scene);
    Workspace ws = model.makeWorkspace();
    const Insertion ins = insertStraight(model, 69.0, 0.0, ws);
    *report = ins.report;
    return model.tip(ins.state)[1];
  };
  SolveReport coarse, fine, finer;
  const double y1 = tipAt(1.0, 1e-6, 25, &coarse);
  const double y02 = tipAt(0.2, 1e-6, 25, &fine);
  const double y01 = tipAt(0.1, 1e-6, 25, &finer);
  ASSERT_TRUE(coarse.converged && fine.converged && finer.converged) << fine.message << finer.message;
  ASSERT_LT(y1, -1e-4);  // the bevel deflects even this rod, by about 0.4 µm
  EXPECT_NEAR(y02, y1, 1e-3 * std::abs(y1));
  EXPECT_NEAR(y01, y1, 1e-3 * std::abs(y1));
  // With no usable bound on the correction, corrections that stop shrinking (rounding noise)
  // end the solve: the same answer.
  SolveReport noise;
  EXPECT_NEAR(tipAt(0.1, 1e-12, 25, &noise), y1, 1e-3 * std::abs(y1));
  EXPECT_TRUE(noise.converged) << noise.message;
  // One iteration allowed: the start is below the floor but not a solution; the solve fails
  // and says why instead of passing.
  SolveReport one;
  (void)tipAt(0.1, 1e-6, 1, &one);
  EXPECT_FALSE(one.converged);
  EXPECT_NE(one.message.find("below its rounding floor"), std::string::npos) << one.message;
  EXPECT_NE(one.message.find("the mesh is too fine for this needle's stiffness"), std::string::npos);
}

TEST(NeedleModel, DefaultQuadratureIsCloseToKinkResolvingQuadrature) {
  // MODEL.md's quadrature ignores the rest path's kinks at contact points; the cost of that
  // shortcut is small against the deflection (~3.5 mm at 69 mm).
  Scene fine = prostateScene();
  fine.solver.split_at_contact_points = true;
  const NeedleModel a(prostateScene());
  const NeedleModel b(fine);
  Workspace ws = a.makeWorkspace();
  const double ya = a.tip(insertStraight(a, 69.02, 0.0, ws).state)[1];
  const double yb = b.tip(insertStraight(b, 69.02, 0.0, ws).state)[1];
  EXPECT_LT(std::abs(ya - yb), 2e-4);
  EXPECT_LT(ya, -3.0);
}

TEST(NeedleModel, FlippingTheBevelMirrorsThePath) {
  const Scene scene = prostateScene();
  const NeedleModel model(scene);
  const NeedleModel flipped(withFlippedBevel(scene));
  Workspace ws = model.makeWorkspace();
  const Insertion a = insertStraight(model, 55.0, 1.2, ws);
  const Insertion b = insertStraight(flipped, 55.0, -1.2, ws);
  ASSERT_TRUE(a.report.converged && b.report.converged);
  EXPECT_LT(model.tip(a.state)[1], 1.2 - 1.0);  // the default bevel bends toward −y
  EXPECT_NEAR(model.tip(a.state)[1], -model.tip(b.state)[1], 1e-9);
  EXPECT_NEAR(model.tip(a.state)[2], -model.tip(b.state)[2], 1e-10);
  ASSERT_EQ(a.state.rest_path.size(), b.state.rest_path.size());
  for (std::size_t i = 0; i < a.state.rest_path.size(); ++i) {
    EXPECT_NEAR(a.state.rest_path.points()[i].r_mm, -b.state.rest_path.points()[i].r_mm, 1e-9);
  }
}

TEST(NeedleModel, LateralTranslationShiftsTheWholeSolution) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion a = insertStraight(model, 45.0, 0.0, ws);
  const Insertion b = insertStraight(model, 45.0, 3.0, ws);
  EXPECT_NEAR(model.tip(b.state)[1] - model.tip(a.state)[1], 3.0, 1e-9);
  EXPECT_NEAR(model.tip(b.state)[2], model.tip(a.state)[2], 1e-10);
  EXPECT_NEAR(model.stretchSummary(b.state).min_stretch,
              model.stretchSummary(a.state).min_stretch, 1e-10);
}

// A workspace keeps the last solve's quadrature points for the next solve at the same model,
// base x and cut path. Whatever it keeps, every solve must end where a fresh workspace's
// does, bit for bit: after lateral moves (points kept), an insertion step (new base x) and on
// a second model with a moved layer boundary (the same base x and path, other points).
TEST(NeedleModel, KeptQuadraturePointsGiveWhatFreshOnesGive) {
  Scene other_scene = prostateScene();
  other_scene.tissue.layers[3].x_end_mm -= 2.0;  // soft tissue ends, prostate starts 2 mm earlier
  other_scene.tissue.layers[4].x_start_mm -= 2.0;
  const NeedleModel model(prostateScene()), other(other_scene);
  Workspace warm = model.makeWorkspace();
  const Insertion start = insertStraight(model, 50.0, 0.0, warm);
  ASSERT_TRUE(start.report.converged);
  auto same = [](const SimState& a, const SimState& b) {
    return a.dofs.size() == b.dofs.size() &&
           std::memcmp(a.dofs.data(), b.dofs.data(), sizeof(double) * a.dofs.size()) == 0;
  };
  const Inputs u = start.state.inputs;
  const std::vector<Inputs> moves = {
      Inputs(u[0], u[1], u[2] + 0.5), Inputs(u[0], u[1] + 0.3, u[2] + 0.5),  // lateral: kept
      Inputs(u[0] + 0.7, u[1] + 0.3, u[2] + 0.5),                           // deeper: found again
      Inputs(u[0] + 0.7, u[1], u[2])};                                      // lateral: kept
  SimState s_warm = start.state;
  for (const Inputs& target : moves) {
    SimState s_fresh = s_warm;
    Workspace fresh = model.makeWorkspace();
    ASSERT_TRUE(model.solveAt(target, s_warm, warm).converged);
    ASSERT_TRUE(model.solveAt(target, s_fresh, fresh).converged);
    EXPECT_TRUE(same(s_warm, s_fresh));
  }
  // One workspace for two models at the same base x and path, one solve each in turn.
  SimState s_model = start.state, s_other = start.state;
  for (const Inputs& target : {moves[0], moves[1]}) {
    ASSERT_TRUE(model.solveAt(target, s_model, warm).converged);
    SimState o_fresh = s_other;
    Workspace fresh_other = other.makeWorkspace();
    ASSERT_TRUE(other.solveAt(target, s_other, warm).converged);
    ASSERT_TRUE(other.solveAt(target, o_fresh, fresh_other).converged);
    EXPECT_TRUE(same(s_other, o_fresh));
    EXPECT_FALSE(same(s_other, s_model));  // the moved boundary matters
  }
}

TEST(NeedleModel, TangentMatchesFiniteDifferenceOfResidual) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 50.0, 0.0, ws);
  // Compress the tissue well into the nonlinear range.
  ASSERT_TRUE(moveLaterally(model, 0.0, 6.0, ins.state, ws).converged);
  // The tissue part alone: beam entries (~1e5 N/mm) would swamp it in rounding.
  const int n = model.dofCount();
  BandedSpdMatrix k(n, 3);
  Eigen::VectorXd r0 = Eigen::VectorXd::Zero(n), rp(n), rm(n);
  model.addTissue(ins.state, r0, &k);
  Eigen::MatrixXd fd(n, n);
  SimState probe = ins.state;
  const double e = 1e-6;
  for (int j = 0; j < n; ++j) {
    probe.dofs[j] += e;
    rp.setZero();
    model.addTissue(probe, rp, nullptr);
    probe.dofs[j] -= 2 * e;
    rm.setZero();
    model.addTissue(probe, rm, nullptr);
    probe.dofs[j] += e;
    fd.col(j) = (rp - rm) / (2 * e);
  }
  const Eigen::MatrixXd dense = k.toDense();
  EXPECT_GT(dense.cwiseAbs().maxCoeff(), 1e-3);  // the tissue is really loaded
  EXPECT_TRUE(testing::compareMatrices(dense, fd, 1e-9));
}

TEST(NeedleModel, SupportsAndTissueAreInEquilibrium) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 60.0, 0.0, ws);
  ASSERT_TRUE(moveLaterally(model, 2.0, -1.0, ins.state, ws).converged);
  const Reactions re = model.reactions(ins.state, ws);
  EXPECT_GT(std::abs(re.tissue_force_n), 1e-3);
  // Exact up to the solver tolerance summed over the translational dofs.
  EXPECT_NEAR(re.base_force_n + re.template_force_n + re.tissue_force_n, 0.0,
              model.nodeCount() * model.scene().solver.residual_tol);
}

TEST(NeedleModel, RetractionForgetsTheTissueBeyondTheTip) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion at30 = insertStraight(model, 30.0, 0.0, ws);
  Insertion ins = insertStraight(model, 40.0, 0.0, ws);
  Inputs back = ins.state.inputs;
  back[0] = 30.0 - model.lengthMm();
  ASSERT_TRUE(model.moveTo(back, ins.state, ws).converged);
  // Same contact points as the forward insertion to 30 mm, hence the same equilibrium.
  ASSERT_EQ(ins.state.rest_path.size(), at30.state.rest_path.size());
  EXPECT_LE(ins.state.rest_path.cutEndMm(), 30.0 + 1e-9);
  EXPECT_TRUE(testing::compareMatrices(model.tip(ins.state), model.tip(at30.state), 1e-8));
}

TEST(NeedleModel, ContactPointsFollowTheBevelRule) {
  const Scene scene = prostateScene();
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 10.0, 0.0, ws);
  const auto& pts = ins.state.rest_path.points();
  ASSERT_EQ(pts.size(), 21u);  // x = 0, 0.5, ..., 10
  EXPECT_DOUBLE_EQ(pts.front().x_mm, 0.0);
  EXPECT_DOUBLE_EQ(pts.front().r_mm, scene.bevel.offset_mm);  // y_tip + b at the skin
  for (std::size_t i = 1; i < pts.size(); ++i) {
    EXPECT_NEAR(pts[i].x_mm - pts[i - 1].x_mm, scene.bevel.contact_interval_mm, 1e-9);
  }
}

TEST(NeedleModel, ReportsNonConvergenceAndKeepsTheLastEquilibrium) {
  Scene scene = prostateScene();
  scene.solver.max_newton_iterations = 1;
  scene.solver.max_halvings = 0;
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  // Insert with the real solver, then ask the crippled one for a huge lateral move.
  const NeedleModel good(prostateScene());
  Insertion ins = insertStraight(good, 50.0, 0.0, ws);
  const SimState before = ins.state;
  const SolveReport r = model.solveAt(Inputs(ins.state.inputs[0], 0.0, 25.0), ins.state, ws);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(testing::compareMatrices(ins.state.inputs, before.inputs, 0.0));
  EXPECT_TRUE(testing::compareMatrices(ins.state.dofs, before.dofs, 0.0));
}

TEST(NeedleModel, HalvingRescuesALargeIncrement) {
  Scene scene = prostateScene();
  scene.solver.max_newton_iterations = 3;
  const NeedleModel model(scene);
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(NeedleModel(prostateScene()), 50.0, 0.0, ws);
  const SolveReport r = model.solveAt(Inputs(ins.state.inputs[0], 0.0, 25.0), ins.state, ws);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GT(r.halvings, 0);
  EXPECT_DOUBLE_EQ(ins.state.inputs[2], 25.0);
}

/// ‖R‖∞ over the free dofs (the base rows hold its reaction).
double freeResidual(const NeedleModel& model, const SimState& state) {
  Eigen::VectorXd r(model.dofCount());
  model.residualAndTangent(state, r, nullptr);
  return r.tail(r.size() - 2).lpNorm<Eigen::Infinity>();
}

// A move solves each sub-step once, taking in the contact point added after the sub-step
// before, and solves its end again with the point added there: 1 mm in tissue is two
// sub-steps, two points, three solves (not four), and the state it ends in is an equilibrium
// with every point, the one that one-sub-step moves (each solved again at its end) reach.
TEST(NeedleModel, AMoveSolvesEachSubStepOnceAndItsEndWithTheNewPoint) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 50.0, 0.0, ws);
  const Inputs goal = ins.state.inputs + Inputs(1.0, 0.4, -0.3);
  SimState once = ins.state;
  const SolveReport r = model.moveTo(goal, once, ws);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.solves, 3);
  EXPECT_EQ(once.rest_path.size(), ins.state.rest_path.size() + 2);
  EXPECT_LE(freeResidual(model, once), model.scene().solver.residual_tol);
  SimState halves = ins.state;
  ASSERT_TRUE(model.moveTo(ins.state.inputs + 0.5 * (goal - ins.state.inputs), halves, ws).converged);
  ASSERT_TRUE(model.moveTo(goal, halves, ws).converged);
  ASSERT_EQ(halves.rest_path.size(), once.rest_path.size());
  for (std::size_t i = 0; i < once.rest_path.size(); ++i) {
    EXPECT_NEAR(once.rest_path.points()[i].r_mm, halves.rest_path.points()[i].r_mm, 1e-6);
  }
  // Both within the solver's tolerance of one equilibrium: the tip agrees to its freedom.
  EXPECT_TRUE(testing::compareMatrices(model.tip(once), model.tip(halves), 1e-6));
}

// A sub-step that fails after the one before added a contact point leaves the state at that
// sub-step, solved with its point: an equilibrium, as moveTo promises.
TEST(NeedleModel, AFailedSubStepLeavesTheLastOneSolvedWithItsPoint) {
  Scene scene = prostateScene();
  scene.solver.max_newton_iterations = 2;
  scene.solver.max_halvings = 0;
  const NeedleModel weak(scene);
  const NeedleModel good(prostateScene());
  Workspace ws = good.makeWorkspace();
  // The tip 0.4 mm past its last point: the first sub-step is 0.1 mm (a tenth of the lateral
  // move), the second 0.5 mm.
  const Insertion ins = insertStraight(good, 50.4, 0.0, ws);
  bool seen = false;
  for (double dy = 0.5; dy <= 30.0 && !seen; dy += 0.5) {
    SimState s = ins.state;
    const SolveReport r = weak.moveTo(ins.state.inputs + Inputs(1.0, 0.0, dy), s, ws);
    if (r.converged || s.rest_path.size() != ins.state.rest_path.size() + 1) continue;
    seen = true;
    EXPECT_FALSE(r.message.empty());
    EXPECT_NEAR(s.inputs[0], ins.state.inputs[0] + 0.1, 1e-9) << "not at the first sub-step";
    EXPECT_LE(freeResidual(weak, s), scene.solver.residual_tol) << "dy " << dy;
  }
  EXPECT_TRUE(seen) << "no move failed in its second sub-step";
}

TEST(NeedleModel, TemplateIsInactiveOffTheNeedle) {
  const NeedleModel model(prostateScene());
  EXPECT_FALSE(model.templateActive(Inputs(-22.0 - 171.0, 0, 0)));  // tip before the template
  EXPECT_TRUE(model.templateActive(Inputs(-170.0, 0, 0)));
  EXPECT_FALSE(model.templateActive(Inputs(-22.0, 0, 0)));  // template at the base clamp
}

TEST(NeedleModel, OverCompressionIsFlagged) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 60.0, 0.0, ws);
  EXPECT_FALSE(model.stretchSummary(ins.state).over_compressed);
  ASSERT_TRUE(moveLaterally(model, 0.0, 40.0, ins.state, ws).converged);
  const StretchSummary st = model.stretchSummary(ins.state);
  EXPECT_TRUE(st.over_compressed);
  EXPECT_LT(st.min_stretch, 0.5);
  EXPECT_GE(st.x_mm, 0.0);
  EXPECT_LT(st.x_mm, 20.0);  // near the skin, where the template pushes
}

// Modified Newton (solver.tangent_every_iteration false, the default) reuses a fresh tangent
// near convergence: the same equilibria within the tolerance, fewer factorisations, about as
// many iterations; with the switch every iteration factorises, as MODEL.md §6 reads.
TEST(NeedleModel, ModifiedNewtonReachesTheSameEquilibriaWithFewerFactorisations) {
  Scene literal = prostateScene();
  literal.solver.tangent_every_iteration = true;
  const NeedleModel modified(prostateScene());
  const NeedleModel newton(literal);
  Workspace ws_m = modified.makeWorkspace();
  Workspace ws_n = newton.makeWorkspace();
  Insertion in_m = insertStraight(modified, 69.02, 0.0, ws_m);
  Insertion in_n = insertStraight(newton, 69.02, 0.0, ws_n);
  ASSERT_TRUE(in_m.report.converged && in_n.report.converged);
  EXPECT_EQ(in_n.report.factorisations, in_n.report.newton_iterations);
  EXPECT_LT(in_m.report.factorisations, 0.85 * in_n.report.factorisations)
      << in_m.report.factorisations << " of " << in_m.report.newton_iterations << " iterations";
  EXPECT_LE(in_m.report.newton_iterations, 1.03 * in_n.report.newton_iterations);
  const TipState tip_m = modified.tip(in_m.state);
  const TipState tip_n = newton.tip(in_n.state);
  EXPECT_NEAR(tip_m[1], tip_n[1], 1e-8);
  EXPECT_NEAR(tip_m[2], tip_n[2], 1e-9);
  // A warm solve after a 0.05 mm template move: two iterations, one factorisation, and each
  // equilibrium within the tolerance of the other.
  Inputs u = in_m.state.inputs;
  u[2] += 0.05;
  const SolveReport r_m = modified.solveAt(u, in_m.state, ws_m);
  const SolveReport r_n = newton.solveAt(u, in_n.state, ws_n);
  ASSERT_TRUE(r_m.converged && r_n.converged);
  EXPECT_EQ(r_m.newton_iterations, 2);
  EXPECT_EQ(r_m.factorisations, 1);
  EXPECT_EQ(r_n.factorisations, 2);
  EXPECT_LE(r_m.residual, prostateScene().solver.residual_tol);
  EXPECT_NEAR(modified.tip(in_m.state)[1], newton.tip(in_n.state)[1], 1e-8);
}

// The bare needle's interior nodes condensed out (solver.every_node_unknown false, the
// default) solve the same discrete system: along insertions with base and template moving,
// with the template on the base's own element, with the template off and with the tip
// starting outside the tissue, every node's deflection and slope (the eliminated ones filled
// in from their span's cubic) agree with the full system's within the solver's tolerance,
// and the full system's own residual of the condensed solution, every free row, is within it.
TEST(NeedleModel, CondensingTheBareNeedleSolvesTheSameSystem) {
  struct Case {
    const char* name;
    Scene scene;
    double x_tip_start_mm;
  };
  std::vector<Case> cases = {{"prostate", prostateScene(), 0.0}};
  cases.push_back({"template off", prostateScene(), 0.0});
  cases.back().scene.needle_template.enabled = false;
  cases.push_back({"tip outside the tissue", prostateScene(), -12.0});
  // 2 mm elements and the template 1.5 mm from the base: it lies on element 0 until the tip
  // is 1.3 mm in, then leaves the needle.
  cases.push_back({"template on the base's element", prostateScene(), 0.0});
  cases.back().scene.needle.element_length_mm = 2.0;
  cases.back().scene.needle_template.x_mm = -168.5;
  cases.back().scene.needle_template.min_arclength_from_base_mm = 0.2;
  // The template 0.4 mm before the skin: its element is the last bare one, then the first
  // loaded one, as elements pass it.
  cases.push_back({"template at the skin", prostateScene(), 0.0});
  cases.back().scene.needle_template.x_mm = -0.4;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Scene literal = c.scene;
    literal.solver.every_node_unknown = true;
    const NeedleModel condensed(c.scene);
    const NeedleModel full(literal);
    Workspace ws_c = condensed.makeWorkspace();
    Workspace ws_f = full.makeWorkspace();
    SimState s_c = condensed.initialState(-0.374, c.x_tip_start_mm);
    SimState s_f = full.initialState(-0.374, c.x_tip_start_mm);
    const double tol = c.scene.solver.residual_tol;
    int iterations_c = 0, iterations_f = 0;
    bool template_on_base_element = false;
    for (int k = 0; k < 40; ++k) {
      const Inputs u(s_f.inputs[0] + (k % 3 == 2 ? 0.65 : 1.0), s_f.inputs[1] + 0.15 * std::sin(0.3 * k),
                     s_f.inputs[2] - 0.1 * std::cos(0.2 * k));
      const SolveReport r_c = condensed.moveTo(u, s_c, ws_c);
      const SolveReport r_f = full.moveTo(u, s_f, ws_f);
      ASSERT_TRUE(r_c.converged && r_f.converged) << "step " << k << ": " << r_c.message << r_f.message;
      iterations_c += r_c.newton_iterations;
      iterations_f += r_f.newton_iterations;
      double s_t = 0.0;
      if (condensed.templateActive(s_c.inputs, &s_t) && s_t < condensed.elementLengthMm()) template_on_base_element = true;
      ASSERT_EQ(s_c.rest_path.size(), s_f.rest_path.size()) << "step " << k;
      EXPECT_LE((s_c.dofs - s_f.dofs).lpNorm<Eigen::Infinity>(), 1e-7) << "step " << k;
      EXPECT_NEAR(s_c.template_force_n, s_f.template_force_n, 1e-7) << "step " << k;
      Eigen::VectorXd residual(condensed.dofCount());
      condensed.residualAndTangent(s_c, residual, nullptr);
      EXPECT_LE(residual.tail(residual.size() - 2).lpNorm<Eigen::Infinity>(), 2.0 * tol) << "step " << k;
    }
    if (std::string(c.name) == "template on the base's element") {
      EXPECT_TRUE(template_on_base_element);
    }
    EXPECT_LE(iterations_c, iterations_f) << "the condensed system takes no more Newton iterations";
  }
}

// A solve that starts where the last converged one ended, with the same quadrature points (a
// template-only move), takes that solve's residual instead of computing it again: one
// residual fewer, and the very bits a fresh workspace gives. Anything else between (new
// dofs, the reactions, a Jacobian, a base move) computes it afresh.
TEST(NeedleModel, ATemplateOnlyMoveStartsFromTheLastConvergedResidual) {
  const NeedleModel model(prostateScene());
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, 69.02, 0.0, ws);
  ASSERT_TRUE(ins.report.converged);
  SimState& s = ins.state;
  auto freshly = [&](const Inputs& u, const SimState& from) {
    SimState f = from;
    Workspace fresh = model.makeWorkspace();
    const SolveReport r = model.solveAt(u, f, fresh);
    EXPECT_TRUE(r.converged);
    return std::pair{f, r};
  };
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    Inputs u = s.inputs;
    u[2] += k % 2 == 0 ? 0.05 : -0.05;
    const SimState before = s;
    if (k == 2) {
      (void)model.reactions(s, ws);  // writes the workspace's residual
    }
    if (k == 3) {
      Eigen::Matrix3d j;
      ASSERT_TRUE(model.tipJacobian(s, ws, j));
    }
    const auto [f, r_fresh] = freshly(u, before);
    const SolveReport r = model.solveAt(u, s, ws);
    ASSERT_TRUE(r.converged);
    EXPECT_EQ(r.newton_iterations, r_fresh.newton_iterations);
    EXPECT_EQ(r.residuals, k < 2 ? r_fresh.residuals - 1 : r_fresh.residuals);
    EXPECT_EQ(r_fresh.residuals, r_fresh.newton_iterations + 1);
    EXPECT_TRUE(s.dofs == f.dofs);
    EXPECT_EQ(s.template_force_n, f.template_force_n);
  }
  // Dofs that are not the last solve's: computed afresh.
  {
    s.dofs[2 * 150] += 1e-6;
    Inputs u = s.inputs;
    u[2] += 0.05;
    const auto [f, r_fresh] = freshly(u, s);
    const SolveReport r = model.solveAt(u, s, ws);
    EXPECT_EQ(r.residuals, r_fresh.residuals);
    EXPECT_TRUE(s.dofs == f.dofs);
  }
  // A base move changes the residual: computed afresh, the same bits.
  Inputs u = s.inputs;
  u[1] += 0.05;
  const auto [f, r_fresh] = freshly(u, s);
  const SolveReport r = model.solveAt(u, s, ws);
  EXPECT_EQ(r.residuals, r_fresh.residuals);
  EXPECT_TRUE(s.dofs == f.dofs);
}

}  // namespace
}  // namespace needlelab
