// The exact input–output Jacobian (NeedleModel::tipJacobian) against central differences
// along whole insertions, and its insertion derivative against differences of the residual.
//
// Why along whole insertions: y(x_base) of the frozen-rest-path model has kinks wherever a
// boundary fixed in space meets a node or the tip. The cut end x_c,max sits exactly at the
// tip after every due contact point, and with 1 mm elements and 1 mm steps the nodes sit on
// the skin, the layer interfaces and the contact points. A test at one state between
// contact points (as the first version had) sees none of them.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sim/needle_model.h"
#include "support/compare.h"
#include "central_differences.h"
#include "test_scenes.h"

namespace needlelab {
namespace {

using testing::prostateScene;

/// Every entry agrees to a relative 1e-4 or an absolute 1e-9 (the criterion).
::testing::AssertionResult agree(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b,
                                 double rel = 1e-4, double abs = 1e-9) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(a(r, c) - b(r, c));
      if (d > abs && d > rel * std::abs(b(r, c))) {
        return ::testing::AssertionFailure()
               << "J(" << r << ", " << c << "): " << a(r, c) << " against " << b(r, c)
               << " (relative " << d / std::abs(b(r, c)) << ")\n"
               << testing::compareMatrices(a, b, 0.0).message();
      }
    }
  }
  return ::testing::AssertionSuccess();
}

/// A scene whose equilibria are solved to the rounding floor of K·d rather than to the
/// default 1e-8 N, so that central differences of step 1e-3 mm are not limited by the
/// Newton tolerance (1e-8 N moves the tip slope by ~1e-8, J by ~1e-5 at ε = 1e-3).
///
/// And on every node (solver.every_node_unknown): the condensed system's kept nodes change
/// where a node crosses the skin or the template inside a stencil, and the two systems'
/// equilibria differ by their rounding freedom (~1e-11 mm here), which central differences of
/// 5e-4 mm would turn into 1e-8 of J. The exact Jacobian does not depend on the choice.
Scene tightlySolved(Scene s) {
  s.solver.residual_tol = 1e-14;
  s.solver.every_node_unknown = true;
  return s;
}

/// The same scene on Newton's condensed system (the default): its exact Jacobian is taken on
/// the condensed linearisation, checked beside the full one's.
Scene condensed(Scene s) {
  s.solver.every_node_unknown = false;
  return s;
}

using testing::centralDifferences;

/// An insertion of the plant: the inputs after every step, and a label.
struct Schedule {
  std::string name;
  std::function<Inputs(int step, const Inputs& now)> next;
  int steps;
};

std::vector<Schedule> schedules() {
  return {
      {"straight, 1 mm steps", [](int, const Inputs& u) { return Inputs(u[0] + 1.0, u[1], u[2]); },
       74},
      {"straight, 0.7 mm steps",
       [](int, const Inputs& u) { return Inputs(u[0] + 0.7, u[1], u[2]); }, 106},
      {"manipulated: 0.8 mm steps with base and template moving",
       [](int k, const Inputs& u) {
         return Inputs(u[0] + 0.8, u[1] + 0.15 * std::sin(0.3 * k), u[2] - 0.1 * std::cos(0.2 * k));
       },
       92},
  };
}

/// Runs `check(label, state)` at every step of every schedule of the nominal plant.
void alongInsertions(const std::function<void(const std::string&, const SimState&)>& check) {
  const NeedleModel plant(prostateScene());
  Workspace ws = plant.makeWorkspace();
  for (const Schedule& sch : schedules()) {
    SimState s = plant.initialState(-0.374);
    for (int k = 0; k < sch.steps; ++k) {
      ASSERT_TRUE(plant.moveTo(sch.next(k, s.inputs), s, ws).converged) << sch.name << " " << k;
      check(sch.name + ", tip at " + std::to_string(plant.tip(s)[0]) + " mm", s);
    }
  }
}

// ∂R/∂x_base of the discretised residual against the mean of the one-sided differences of
// the residual (at a kink the two sides differ; the symmetric derivative is their mean).
TEST(InsertionDerivative, IsTheSymmetricDerivativeOfTheResidual) {
  for (const bool split : {false, true}) {
    for (const double h : {1.0, 0.5}) {
      Scene scene = prostateScene();
      scene.solver.split_at_contact_points = split;
      scene.needle.element_length_mm = h;
      const NeedleModel model(scene);
      Workspace ws = model.makeWorkspace();
      const int n = model.dofCount();
      SimState s = model.initialState(-0.374);
      for (int k = 0; k < 70; ++k) {
        // 1 mm steps put nodes on the skin, the layer interfaces and the contact points.
        Inputs u = s.inputs;
        u[0] += k % 3 == 2 ? 0.65 : 1.0;
        ASSERT_TRUE(model.moveTo(u, s, ws).converged);
        Eigen::VectorXd analytic = Eigen::VectorXd::Zero(n);
        model.addTissueInsertionDerivative(s, analytic);
        const double delta = 1e-7;
        Eigen::VectorXd r0 = Eigen::VectorXd::Zero(n), rp = r0, rm = r0;
        SimState p = s, m = s;
        p.inputs[0] += delta;
        m.inputs[0] -= delta;
        model.addTissue(s, r0, nullptr);
        model.addTissue(p, rp, nullptr);
        model.addTissue(m, rm, nullptr);
        const Eigen::VectorXd symmetric = 0.5 * ((rp - r0) + (r0 - rm)) / delta;
        const double scale = symmetric.cwiseAbs().maxCoeff();
        ASSERT_GT(scale, 0.0);
        // Rounding in the differences of δ = 1e-7 limits the reference to ~1e-6 of the scale.
        EXPECT_TRUE(testing::compareMatrices(analytic, symmetric, 1e-5 * scale))
            << "split " << split << ", h " << h << ", tip at " << model.tip(s)[0];
      }
    }
  }
}

// The point derivative (insertion_scale 0) is the limit of central differences: at a kink the
// central difference of step ε carries an O(ε) error, removed by Richardson extrapolation
// from ε and ε/2.
TEST(ExactJacobian, PointDerivativeIsTheLimitOfCentralDifferences) {
  for (const double scale : {1.0, 1.5, 0.5}) {
    const NeedleModel model(withScaledModuli(tightlySolved(prostateScene()), scale));
    const NeedleModel condensed_model(condensed(model.scene()));
    Workspace ws = model.makeWorkspace();
    int checked = 0;
    alongInsertions([&](const std::string& where, const SimState& plant_state) {
      SimState s = plant_state;
      ASSERT_TRUE(model.solveAt(s.inputs, s, ws).converged);
      Eigen::Matrix3d exact, exact_condensed;
      ASSERT_TRUE(model.tipJacobian(s, ws, exact));
      ASSERT_TRUE(condensed_model.tipJacobian(s, ws, exact_condensed));
      const Eigen::Matrix3d cd = 2.0 * centralDifferences(model, s, ws, 5e-4) -
                                 centralDifferences(model, s, ws, 1e-3);
      EXPECT_TRUE(agree(exact, cd)) << "moduli ×" << scale << ", " << where;
      EXPECT_TRUE(agree(exact_condensed, cd)) << "condensed, moduli ×" << scale << ", " << where;
      ++checked;
    });
    EXPECT_EQ(checked, 74 + 106 + 92);
  }
}

// What the "-exact" controllers use (∂R/∂x_base over ±ε) agrees with what the central-
// difference controllers use (step ε), also where the tip stops a hair past a contact point,
// where the point derivative and central differences part by up to 5×. Where the stencil
// straddles a kink, central differences also carry the O(ε) curvature of the response on
// either side, which a linearisation has not: up to 4e-4 relative in the insertion column,
// hence 1e-3 here (between kinks they agree to 1e-6).
TEST(ExactJacobian, ControllerJacobianAgreesWithCentralDifferencesAtEveryStep) {
  const double eps = 1e-3;
  for (const double scale : {1.0, 1.5, 0.5}) {
    const NeedleModel model(withScaledModuli(tightlySolved(prostateScene()), scale));
    const NeedleModel condensed_model(condensed(model.scene()));
    Workspace ws = model.makeWorkspace();
    auto check = [&](const std::string& where, const SimState& plant_state) {
      SimState s = plant_state;
      ASSERT_TRUE(model.solveAt(s.inputs, s, ws).converged);
      Eigen::Matrix3d exact, exact_condensed;
      ASSERT_TRUE(model.tipJacobian(s, ws, exact, eps));
      ASSERT_TRUE(condensed_model.tipJacobian(s, ws, exact_condensed, eps));
      const Eigen::Matrix3d cd = centralDifferences(model, s, ws, eps);
      EXPECT_TRUE(agree(exact, cd, 1e-3)) << "moduli ×" << scale << ", " << where;
      EXPECT_TRUE(agree(exact_condensed, cd, 1e-3)) << "condensed, moduli ×" << scale << ", " << where;
      // The two linearisations of one discrete system: equal to the full one's rounding (its
      // K has condition number ~1e8: ~1e-8 of a unit input's O(1) response; seen up to 2e-11).
      EXPECT_TRUE(agree(exact_condensed, exact, 1e-7, 1e-10)) << "moduli ×" << scale << ", " << where;
    };
    alongInsertions(check);
    // Tips 1e-5 mm past the newest contact point: a kink inside the stencil.
    const NeedleModel plant(prostateScene());
    Workspace pws = plant.makeWorkspace();
    SimState s = plant.initialState(0.2);
    for (int k = 0; k < 60; ++k) {
      Inputs u = s.inputs;
      u[0] += 1.0 + (k % 2 ? 1e-5 : 0.0);
      u[1] += 0.02;
      ASSERT_TRUE(plant.moveTo(u, s, pws).converged);
      check("near-kink insertion, tip at " + std::to_string(plant.tip(s)[0]) + " mm", s);
    }
  }
}

TEST(ExactJacobian, PointDerivativeAgreesWithCentralDifferencesBetweenContactPoints) {
  // Away from kinks (tip 0.3 mm past its newest contact point, template off a node) the point
  // derivative and plain central differences agree, lateral moves included.
  const NeedleModel model(tightlySolved(prostateScene()));
  Workspace ws = model.makeWorkspace();
  SimState s = model.initialState(0.0);
  ASSERT_TRUE(model.moveTo(Inputs(45.3 - model.lengthMm(), 0.0, 0.0), s, ws).converged);
  ASSERT_TRUE(model.moveTo(Inputs(s.inputs[0], 0.7, 2.0), s, ws).converged);
  Eigen::Matrix3d exact;
  ASSERT_TRUE(model.tipJacobian(s, ws, exact));
  EXPECT_TRUE(agree(exact, centralDifferences(model, s, ws, 1e-3)));
  EXPECT_GT(std::abs(exact(1, 0)), 1e-3);  // insertion really bends the tip
  EXPECT_DOUBLE_EQ(exact(0, 0), 1.0);     // x_tip = x_base + L
}

}  // namespace
}  // namespace needlelab

namespace needlelab {
namespace {

// The minimum stretch's sensitivity from the tangent (tipJacobian with `stretch`) against
// central differences of λ_min over whole model solves, along an insertion whose base and
// template move enough to compress the tissue (λ_min down to ~0.8).
TEST(StretchSensitivity, AgreesWithCentralDifferencesOfTheMinimumStretch) {
  const double eps = 1e-3;
  const NeedleModel model(tightlySolved(prostateScene()));
  const NeedleModel condensed_model(condensed(model.scene()));
  Workspace ws = model.makeWorkspace();
  SimState s = model.initialState(0.0);
  int checked = 0, compressed = 0, kinks = 0;
  for (int k = 0; k < 70; ++k) {
    const Inputs u(s.inputs[0] + 0.9, 0.08 * k * std::sin(0.11 * k), -0.05 * k);
    ASSERT_TRUE(model.moveTo(u, s, ws).converged) << k;
    Eigen::Matrix3d j;
    StretchSensitivity st, st_full;
    ASSERT_TRUE(condensed_model.tipJacobian(s, ws, j, eps, &st));
    ASSERT_TRUE(model.tipJacobian(s, ws, j, eps, &st_full));
    EXPECT_LE((st.gradient - st_full.gradient).lpNorm<Eigen::Infinity>(),
              1e-7 * st_full.gradient.lpNorm<Eigen::Infinity>() + 1e-10);  // as above
    EXPECT_DOUBLE_EQ(st.min_stretch, model.stretchSummary(s).min_stretch);
    Eigen::Vector3d cd;
    for (int c = 0; c < 3; ++c) {
      // The insertion column over the same wide secant as the model's sliding term.
      const double h = c == 0 ? NeedleModel::kStretchSecantMm : eps;
      SimState p = s, m = s;
      Inputs up = s.inputs, um = s.inputs;
      up[c] += h;
      um[c] -= h;
      ASSERT_TRUE(model.moveTo(up, p, ws, ContactUpdate::kFreeze).converged);
      ASSERT_TRUE(model.moveTo(um, m, ws, ContactUpdate::kFreeze).converged);
      cd[c] = (model.stretchSummary(p).min_stretch - model.stretchSummary(m).min_stretch) / (2.0 * h);
    }
    // Lateral columns: the linearisation, to 1e-4 relative.
    for (int c = 1; c < 3; ++c) {
      EXPECT_LE(std::abs(st.gradient[c] - cd[c]), 1e-4 * std::abs(cd[c]) + 1e-7)
          << "column " << c << ", tip at " << model.tip(s)[0] << " mm, λ_min " << st.min_stretch
          << "\nexact " << st.gradient.transpose() << "\ncd    " << cd.transpose();
    }
    // The insertion column (the tangent's response to the tissue forces' secant plus the
    // frozen needle's sliding secant) against the secant of whole solves over ±0.5 mm: to 2 %
    // or 1e-5 /mm, but where the stencil straddles a kink (a node on a layer interface; two
    // states of 70) the two part by up to 7e-4 /mm: a 1 mm step's prediction off by 0.0007.
    const double d0 = std::abs(st.gradient[0] - cd[0]);
    EXPECT_LE(d0, 1e-3) << "tip at " << model.tip(s)[0] << " mm";
    kinks += d0 > 0.02 * std::abs(cd[0]) + 1e-5;
    ++checked;
    compressed += st.min_stretch < 0.95;
  }
  EXPECT_EQ(checked, 70);
  EXPECT_LE(kinks, 2);
  EXPECT_GT(compressed, 15);  // the check covers compressed tissue, not only λ ≈ 1
}

}  // namespace
}  // namespace needlelab
