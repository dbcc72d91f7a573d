// The predictive controller (issue 29): its QP solver, its law against the resolved-rate
// one, its constraints over the horizon and its runs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "../sim/test_scenes.h"
#include "control/control_run.h"
#include "control/estimators/predictive.h"
#include "control/plan.h"
#include "control/predictive_law.h"
#include "control/registry.h"
#include "control/small_qp.h"
#include "support/law_fixtures.h"
#include "support/qp_enumeration.h"
#include "test_targets.h"

namespace needlelab {
namespace {

// ---- DenseQp ------------------------------------------------------------------------------

// The reference: testing::enumerateActiveSets (support/qp_enumeration.h), as SmallQp's tests.

TEST(DenseQp, AgreesWithEnumerationOfActiveSetsOnRandomProblems) {
  std::mt19937 gen(29);
  std::normal_distribution<double> normal(0.0, 1.0);
  int with_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 5;
    const int m = 2 + trial % 9;
    DenseQp qp(n, m);
    const Eigen::MatrixXd g = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(gen); });
    qp.h = g * g.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i) qp.f[i] = 3.0 * normal(gen);
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < n; ++i) qp.a(r, i) = normal(gen);
      qp.b[r] = std::abs(normal(gen));  // x = 0 feasible
    }
    ASSERT_TRUE(qp.solve(Eigen::VectorXd::Zero(n))) << trial;
    double ref_objective = 0.0;
    const Eigen::VectorXd ref = testing::enumerateActiveSets(qp, ref_objective);
    ASSERT_EQ(ref.size(), n) << trial;
    EXPECT_LT((qp.x() - ref).norm(), 1e-7 * (1.0 + ref.norm())) << trial;
    for (int r = 0; r < m; ++r) {
      EXPECT_LE(qp.a.row(r).dot(qp.x()), qp.b[r] + 1e-9) << trial;
      with_active += qp.active(r);
    }
  }
  EXPECT_GT(with_active, 100);  // the constraints did bind
}

TEST(DenseQp, ABoxOfThirtyVariablesIsTheClippedMinimumOfASeparableProblem) {
  // min ½‖x − c‖² on a box: x = clamp(c); 60 rows, many binding.
  const int n = 30;
  DenseQp qp(n, 2 * n);
  qp.h.setIdentity();
  for (int i = 0; i < n; ++i) {
    const double c = std::sin(1.7 * i) * 3.0;
    qp.f[i] = -c;
    qp.a(2 * i, i) = 1.0;
    qp.b[2 * i] = 1.0;
    qp.a(2 * i + 1, i) = -1.0;
    qp.b[2 * i + 1] = 1.0;
  }
  ASSERT_TRUE(qp.solve(Eigen::VectorXd::Zero(n)));
  for (int i = 0; i < n; ++i) EXPECT_NEAR(qp.x()[i], std::clamp(std::sin(1.7 * i) * 3.0, -1.0, 1.0), 1e-12);
}

// ---- The law on a synthetic horizon -------------------------------------------------------

/// A plan with waypoints every mm along y = 0.02·x², and the goal at 40 mm.
TargetPlan syntheticPlan() {
  TargetPlan p;
  p.goal = TipState(40.0, 32.0, 1.6);
  for (int i = 1; i <= 40; ++i) p.waypoints.emplace_back(i, 0.02 * i * i, 0.04 * i);
  return p;
}

/// A drift-free horizon: the nominal tip moves by J·(insertion, 0, 0) each step.
HorizonPrediction driftFree(const TargetPlan& plan, int steps, const Eigen::Matrix3d& j,
                            const TipState& model_tip, double insertion) {
  HorizonPrediction h;
  h.steps = steps;
  h.plan = &plan;
  h.task = Task::kPathFollowing;
  h.terminal = steps;
  h.tip[0] = model_tip;
  for (int k = 0; k < steps; ++k) {
    h.insertion[k] = insertion;
    h.jacobian[k] = j;
    h.tip[k + 1] = h.tip[k] + j.col(0) * insertion;
  }
  return h;
}

ControllerSettings oneStep() {
  ControllerSettings s = testing::unbounded();
  s.kind = "mpc";
  s.horizon_mm = s.max_insertion_step_mm;  // H = 1
  s.mpc_move_weight = 0.0;
  s.mpc_rate_weight = 0.0;
  return s;
}

TEST(PredictiveLaw, OneStepHorizonWithoutRateWeightsIsTheResolvedRateStep) {
  const ControllerSettings s = oneStep();
  const PredictiveLaw mpc(s);
  ASSERT_EQ(mpc.horizonSteps(), 1);
  const ResolvedRateLaw rr(s);
  const TargetPlan plan = syntheticPlan();
  const Eigen::Matrix3d j = testing::wellConditioned();
  const Inputs u(-150.0, 1.0, 0.5), u0(-160.0, 0.0, 0.0);
  for (int n : {0, 7, 19}) {
    const TipState y = plan.waypoints[n] + TipState(-0.6, 0.4, -0.01);
    const Eigen::Vector3d e = y - desiredTip(plan, true, n);
    for (double insertion : {0.0, 0.8}) {
      // The model's own tip differs from the measured one (an offset it does not see).
      const HorizonPrediction h = driftFree(plan, 1, j, y + TipState(0.3, -2.0, 0.1), insertion);
      const LawInput in{j, e, u, 0.0, u0, nullptr, n, &y, &h};
      const LawStep a = mpc.step(in);
      const LawStep b = rr.step(j, e, u);
      ASSERT_FALSE(a.infeasible) << a.infeasible_reason;
      EXPECT_LT((a.dx_applied - b.dx_applied).norm(), 1e-6 * (1.0 + b.dx_applied.norm()))
          << "step " << n << ", insertion " << insertion << ": " << a.dx_applied.transpose()
          << " vs " << b.dx_applied.transpose();
      // Its prediction is the resolved-rate one: y − Kp·e.
      ASSERT_EQ(a.predicted.count, 1);
      EXPECT_LT((a.predicted.tips[0] - (y - s.kp.cwiseProduct(e))).norm(), 1e-6);
    }
  }
}

TEST(PredictiveLaw, OneStepHorizonWithTheBevelIsTheResolvedRateStep) {
  // Insertion and the bevel, outputs x and y: two decisions, two outputs, so both laws solve
  // J·Δx + b·F = −Kp·e exactly while F stays within [0, 1].
  ControllerSettings s = oneStep();
  s.inputs = "insert,bevel";
  s.outputs = "x,y";
  const PredictiveLaw mpc(s);
  ASSERT_EQ(mpc.decisionsPerMove(), 2);
  const ResolvedRateLaw rr(s);
  const TargetPlan plan = syntheticPlan();
  const Eigen::Matrix3d j = testing::wellConditioned();
  const Eigen::Vector3d column(0.0, 0.2, 0.004);
  const Inputs u(-150.0, 1.0, 0.5), u0(-160.0, 0.0, 0.0);
  int inside = 0;
  for (double dy : {-0.05, -0.12, -0.5, 0.3}) {
    const int n = 7;
    const TipState y = plan.waypoints[n] + TipState(-0.6, dy, 0.0);
    const Eigen::Vector3d e = y - desiredTip(plan, true, n);
    const HorizonPrediction h = driftFree(plan, 1, j, y, 0.0);
    const LawStep a = mpc.step({j, e, u, 0.0, u0, nullptr, n, &y, &h, &column});
    const LawStep b = rr.step({j, e, u, 0.0, u0, nullptr, 0, nullptr, nullptr, &column});
    ASSERT_FALSE(a.infeasible) << a.infeasible_reason;
    EXPECT_EQ(a.dx_applied[1], 0.0);
    EXPECT_EQ(a.dx_applied[2], 0.0);
    EXPECT_GE(a.bevel, 0.0);
    EXPECT_LE(a.bevel, 1.0);
    if (b.bevel_limited) {  // the resolved-rate law clamps where the QP's bound binds
      EXPECT_TRUE(a.bevel_limited) << dy;
      EXPECT_NEAR(a.bevel, b.bevel, 1e-9) << dy;
      continue;
    }
    ++inside;
    // kBevelWeight·F² shifts F by about 1e-6 / (w_y·b_y²) relative: 1e-4 here.
    EXPECT_NEAR(a.bevel, b.bevel, 1e-4) << dy;
    EXPECT_NEAR(a.dx_applied[0], b.dx_applied[0], 1e-6) << dy;
    // The predicted tip is what the step asks for, its fraction's column included.
    EXPECT_NEAR(a.predicted.tips[0][1], y[1] - s.kp[1] * e[1], 1e-5) << dy;
  }
  EXPECT_EQ(inside, 2) << "the fractions of the first two lie inside [0, 1]";
  // Without the column it refuses rather than never turning.
  const HorizonPrediction h = driftFree(plan, 1, j, plan.waypoints[7], 0.0);
  const TipState y = plan.waypoints[7];
  EXPECT_TRUE(mpc.step({j, Eigen::Vector3d::Zero(), u, 0.0, u0, nullptr, 7, &y, &h}).infeasible);
}

TEST(PredictiveLaw, ATurnEarlyInTheHorizonIsWorthMoreThanALateOne) {
  // Point stabilisation over five steps: a turn at move 0 bends the terminal tip by b plus
  // its slope change continued over the four steps after, so the plan turns early.
  ControllerSettings s = oneStep();
  s.inputs = "insert,bevel";
  s.outputs = "x,y";
  s.horizon_mm = 5 * s.max_insertion_step_mm;
  const PredictiveLaw mpc(s);
  ASSERT_EQ(mpc.horizonSteps(), 5);
  const TargetPlan plan = syntheticPlan();
  const Eigen::Matrix3d j = testing::wellConditioned();
  const Eigen::Vector3d column(0.0, 0.01, 0.02);
  const Inputs u(-150.0, 0.0, 0.0);
  const TipState y = plan.waypoints[30];
  HorizonPrediction h = driftFree(plan, 5, j, y, 1.0);
  h.task = Task::kPointStabilization;
  const double miss = -0.08;  // the terminal tip 0.08 mm below the goal's y
  h.tail_bend_mm = plan.goal[1] - (y[1] + h.tip[5][1] - h.tip[0][1]) + miss;
  const LawStep a = mpc.step({j, y - plan.goal, u, 0.0, u, nullptr, 30, &y, &h, &column});
  ASSERT_FALSE(a.infeasible) << a.infeasible_reason;
  const Eigen::VectorXd& z = mpc.plannedDeviations();
  ASSERT_EQ(z.size(), 10);
  EXPECT_GT(z[1], 0.0);
  for (int k = 1; k < 5; ++k) EXPECT_GE(z[1] + 1e-9, z[2 * k + 1]) << "move " << k;
  for (int k = 0; k < 5; ++k) {
    EXPECT_GE(z[2 * k + 1], -1e-9);
    EXPECT_LE(z[2 * k + 1], 1.0 + 1e-9);
  }
  // The planned terminal tip, continued by the tail, is at the goal's y: the turns make up
  // the miss (and what the insertion's deviations toward x_goal add to it through J).
  EXPECT_NEAR(a.predicted.tips[4][1] + h.tail_bend_mm, plan.goal[1], 1e-3);
  double bent = 0.0;
  for (int k = 0; k < 5; ++k) bent += z[2 * k + 1] * (column[1] + column[2] * (h.tip[5][0] - h.tip[k + 1][0]));
  EXPECT_GT(bent, -miss * 0.5);
}

TEST(PredictiveLaw, ModelDriftIsAnticipatedAndWeightsSmoothTheMoves) {
  ControllerSettings s = oneStep();
  const PredictiveLaw mpc(s);
  const TargetPlan plan = syntheticPlan();
  const Eigen::Matrix3d j = testing::wellConditioned();
  const Inputs u(-150.0, 0.0, 0.0);
  const TipState y = plan.waypoints[3];
  const Eigen::Vector3d e = y - desiredTip(plan, true, 3);
  HorizonPrediction h = driftFree(plan, 1, j, y, 0.0);
  const TipState drift(0.0, 0.7, 0.02);  // the bevel carries the tip off by this
  h.tip[1] += drift;
  const LawStep a = mpc.step({j, e, u, 0.0, u, nullptr, 3, &y, &h});
  ASSERT_FALSE(a.infeasible);
  // J·Δx = −Kp·e − drift: it steers against what the model foresees.
  EXPECT_LT((j * a.dx_applied + s.kp.cwiseProduct(e) + drift).norm(), 1e-6);
  // A rate weight shortens the lateral move.
  s.mpc_rate_weight = 1.0;
  const LawStep b = PredictiveLaw(s).step({j, e, u, 0.0, u, nullptr, 3, &y, &h});
  EXPECT_LT(b.dx_applied.tail<2>().norm(), 0.9 * a.dx_applied.tail<2>().norm());
}

// ---- The law on the model's horizon -------------------------------------------------------

struct ModelHorizon : ::testing::Test {
  NeedleModel model{testing::prostateScene()};
  TargetPlan plan = planTarget(model, testing::target(9, 69.02, -4.55));
};

/// Every constraint of the plan over the whole horizon: insertion steps, workspace, budgets
/// and the linearised stretch.
void expectPlanWithinConstraints(const PredictiveLaw& law, const HorizonPrediction& h,
                                 const ControllerSettings& s, const Inputs& u, const Inputs& u0,
                                 const char* what) {
  const Eigen::VectorXd& z = law.plannedDeviations();
  const int steps = law.horizonSteps();
  ASSERT_EQ(z.size(), 3 * steps);
  Inputs dev = Inputs::Zero();  // u_k − ū_k
  Inputs at = u;
  constexpr double tol = 1e-7;  // mm (and stretch): the solver's rounding, far below any bound
  for (int k = 0; k < steps; ++k) {
    const Inputs move(h.insertion[k] + z[3 * k], z[3 * k + 1], z[3 * k + 2]);
    EXPECT_LE(std::abs(move[0]), s.max_insertion_step_mm + tol) << what << " step " << k;
    at += move;
    dev += z.segment<3>(3 * k);
    for (int a = 1; a <= 2; ++a) {
      EXPECT_LE(std::abs(at[a]), s.lateral_limit_mm + tol) << what << " step " << k;
      const double budget = a == 1 ? s.base_budget_mm : s.template_budget_mm;
      if (budget > 0.0) {
        EXPECT_LE(std::abs(at[a] - u0[a]), budget + tol) << what << " step " << k;
      }
    }
    if (s.min_stretch > 0.0) {  // NOLINT
      const StretchSensitivity& st = h.stretch[k + 1];
      EXPECT_GE(st.min_stretch + st.gradient.dot(dev), std::min(s.min_stretch, st.min_stretch) - tol)
          << what << " step " << k;
    }
  }
}

TEST_F(ModelHorizon, ConstraintsAreNeverViolatedInThePredictedTrajectory) {
  for (Task task : {Task::kPointStabilization, Task::kPathFollowing}) {
    ControllerSettings s = controllerByName("mpc+50");
    s.template_budget_mm = 0.5;
    s.base_budget_mm = 1.0;
    s.min_stretch = 0.97;
    s.lateral_limit_mm = 10.0;
    s.mpc_move_weight = 0.0;  // nothing but the constraints holds the plan back
    s.mpc_rate_weight = 0.0;
    ControlRun run(model, plan, task, s);
    PredictiveEstimator est(s, model.scene());
    est.setPlan(run.plan(), task);
    Plant probe(model);
    const MeasureTip none = [](TipState&) { return false; };
    bool moved = false;
    std::string why;
    ASSERT_TRUE(est.reset(probe, none, moved, why));
    const PredictiveLaw law(s);
    int bound = 0, checked = 0;
    for (int n = 0; n < 60 && !run.finished(); ++n) {
      Eigen::Matrix3d j;
      ASSERT_TRUE(est.jacobian(run.plant(), j, why)) << why;
      const TipState y = run.estimatedTip();
      const Eigen::Vector3d e = y - run.desired(n);
      const LawStep step = law.step({j, e, run.plant().inputs(), 0.0, run.initialInputs(),
                                     est.stretch(), n, &y, est.horizon()});
      ASSERT_FALSE(step.infeasible) << step.infeasible_reason;  // the nominal plan is feasible
      expectPlanWithinConstraints(law, *est.horizon(), s, run.plant().inputs(), run.initialInputs(),
                                  taskName(task));
      bound += step.base_budget_active || step.template_budget_active || step.stretch_active;
      ++checked;
      run.step();
    }
    EXPECT_GT(checked, 20);
    EXPECT_GT(bound, 0) << taskName(task) << ": the constraints never bound, the test tests nothing";
  }
}

TEST_F(ModelHorizon, AFeasiblePlanIsFoundWhenOneExists) {
  // Inputs that stand outside a budget set after they moved: the plan brings them back
  // (within one move, which has no lateral step bound) rather than giving up.
  ControllerSettings s = controllerByName("mpc-50");
  s.template_budget_mm = 0.5;
  s.base_budget_mm = 0.5;
  ControlRun run(model, plan, Task::kPointStabilization, s);
  for (int n = 0; n < 15; ++n) run.step();
  PredictiveEstimator est(s, model.scene());
  est.setPlan(run.plan(), Task::kPointStabilization);
  Plant probe(model);
  bool moved = false;
  std::string why;
  ASSERT_TRUE(est.reset(probe, [](TipState&) { return false; }, moved, why));
  Eigen::Matrix3d j;
  ASSERT_TRUE(est.jacobian(run.plant(), j, why)) << why;
  Inputs u = run.plant().inputs();
  const Inputs u0 = run.initialInputs();
  u[1] = u0[1] + 2.0;  // outside the base budget
  u[2] = u0[2] - 3.0;  // and the template's
  const TipState y = run.estimatedTip();
  const PredictiveLaw law(s);
  const LawStep step = law.step({j, y - run.desired(15), u, 0.0, u0, nullptr, 15, &y, est.horizon()});
  ASSERT_FALSE(step.infeasible) << step.infeasible_reason;
  EXPECT_LE(std::abs(u[1] + step.dx_applied[1] - u0[1]), 0.5 + 1e-9);
  EXPECT_LE(std::abs(u[2] + step.dx_applied[2] - u0[2]), 0.5 + 1e-9);
  // Where none exists (a budget entirely outside the workspace), it says so.
  ControllerSettings t = s;
  t.lateral_limit_mm = 1.0;
  const Inputs far(u[0], 5.0, 0.0), far0(u[0], 5.0, 0.0);
  const LawStep none = PredictiveLaw(t).step({j, y - run.desired(15), far, 0.0, far0, nullptr, 15,
                                              &y, est.horizon()});
  EXPECT_TRUE(none.infeasible);
}

// ---- Registry and runs ----------------------------------------------------------------------

TEST(PredictiveRegistry, NamesAndScalesAsTheMechanicsBasedOnes) {
  for (const auto& [name, scale] : std::vector<std::pair<std::string, double>>{
           {"mpc", 1.0}, {"mpc+50", 1.5}, {"mpc-50", 0.5}, {"mpc*1.25", 1.25}}) {
    const ControllerSettings s = controllerByName(name);
    EXPECT_EQ(s.kind, "mpc");
    EXPECT_DOUBLE_EQ(s.model_modulus_scale, scale);
    EXPECT_EQ(controllerName(s), name);
  }
  EXPECT_THROW(controllerByName("mpc-exact"), std::invalid_argument);
  EXPECT_THROW(controllerByName("mpc*0"), std::invalid_argument);
  EXPECT_EQ(controllerDisplayName(controllerByName("mpc-50")), "predictive, mechanics −50 %");
  ControllerSettings s = controllerByName("mpc");
  s.horizon_mm = 31.0;
  EXPECT_NE(validateControllerSettings(s).find("controller.horizon_mm"), std::string::npos);
}

TEST_F(ModelHorizon, ReachesTheTargetWithItsPlanRecorded) {
  for (Task task : {Task::kPathFollowing, Task::kPointStabilization}) {
    for (const char* name : {"mpc+50", "mpc-50"}) {
      ControlRun run(model, plan, task, controllerByName(name));
      EXPECT_EQ(run.runToEnd(), StopReason::kGoalReached) << name << " " << taskName(task) << ": "
                                                          << run.message();
      const StepRecord& first = run.history().front();
      ASSERT_EQ(first.predicted.count, 10);
      // The plan looks ahead: its tips advance in depth.
      EXPECT_GT(first.predicted.tips[9][0], first.predicted.tips[0][0] + 5.0);
    }
  }
}

}  // namespace
}  // namespace needlelab
