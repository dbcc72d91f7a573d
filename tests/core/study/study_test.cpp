#include "study/study.h"

#include "io/study_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "control/plan.h"
#include "control/registry.h"
#include "io/phantom_file.h"
#include "io/plan_report_csv.h"
#include "sim/needle_model.h"
#include "study/plan_report.h"

namespace needlelab {
namespace {

Phantom prostate() { return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json"); }

TEST(Study, ResultsDoNotDependOnTheNumberOfJobs) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {9, 1, 5};
  spec.jobs = 1;
  const auto one = runStudy(p, spec);
  spec.jobs = 3;
  const auto three = runStudy(p, spec);
  ASSERT_EQ(one.size(), 3u * 2u * 4u);
  EXPECT_EQ(studySummaryCsv(one), studySummaryCsv(three));
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(runStepsCsv(one[i]), runStepsCsv(three[i]));
  // Ascending depth: target 1 first, 9 last.
  EXPECT_EQ(one.front().plan.target.id, 1);
  EXPECT_EQ(one.back().plan.target.id, 9);
}

TEST(Study, ASessionsTraceAndAStudysResultAreOneRun) {
  // A run kept in a session (RunTrace) and reported by a study (RunResult) convert both ways
  // without losing a step or changing a number the study computes from its steps.
  const Phantom p = prostate();
  const NeedleModel model(p.scene);
  StudySpec spec;
  spec.target_ids = {9};
  spec.controllers = {"mech+50"};
  spec.settings = {{"template_budget_mm", "0.5"}};  // the template's effort binds: not zero
  for (const RunResult& r : runStudy(p, spec)) {
    SCOPED_TRACE(taskName(r.task));
    ASSERT_GT(r.steps, 2);
    const RunTrace t = traceOf(r, "target 9 · mech+50");
    EXPECT_EQ(t.target_id, 9);
    EXPECT_EQ(t.steps, r.history);
    EXPECT_EQ(t.controller, r.settings);
    const RunResult back = resultOf(t, r.plan, r.controller, &model);
    EXPECT_EQ(back.history, r.history);
    EXPECT_EQ(back.steps, r.steps);
    EXPECT_EQ(back.stop, r.stop);
    EXPECT_EQ(back.message, r.message);
    EXPECT_EQ(back.final_err_mm, r.final_err_mm);
    EXPECT_EQ(back.min_stretch, r.min_stretch);
    EXPECT_GT(back.effort.p_template, 0.0);
    EXPECT_EQ(back.effort.p_base, r.effort.p_base);
    EXPECT_EQ(back.effort.p_template, r.effort.p_template);
    // The final shaft's slope is not in a trace: the tips' slope bounds it from below.
    EXPECT_LE(back.max_abs_slope, r.max_abs_slope);
    EXPECT_GT(back.max_abs_slope, 0.0);
    EXPECT_EQ(runStepsCsv(back), runStepsCsv(r));
    EXPECT_EQ(traceOf(back, t.label), t);
  }
}

TEST(Study, WritesSummaryAndRunFiles) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {2};
  spec.controllers = {"data", "mech-50"};
  const auto results = runStudy(p, spec);
  const auto dir = std::filesystem::temp_directory_path() / "needlelab_study_test";
  std::filesystem::remove_all(dir);
  writeStudy(results, dir);
  std::ifstream csv(dir / "summary.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"target", "depth_mm", "deflection_mm", "slope", "task", "controller",
                          "success", "steps", "final_err_mm", "p_base", "p_template",
                          "min_stretch", "stop_reason"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 4);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "2_path_data.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "2_point_mech-50.csv"));
  for (const RunResult& r : results) EXPECT_TRUE(r.success()) << runFileStem(r) << r.message;
  std::filesystem::remove_all(dir);
}

// The linearised ("-exact") mechanics-based controllers steer like the central-difference
// ones: every effort figure of the 12 targets × 2 tasks × ±50 % agrees to |ln P_e/P_cd| ≤ 0.02
// (the first version, whose insertion column was up to 1.8× too large, was off by up to 1.4).
TEST(Study, ExactJacobianControllersGiveTheCentralDifferenceEfforts) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.controllers = {"mech+50", "mech-50", "mech+50-exact", "mech-50-exact"};
  const auto results = runStudy(p, spec);
  ASSERT_EQ(results.size(), 12u * 2u * 4u);
  int figures = 0;
  for (std::size_t i = 0; i < results.size(); i += 4) {
    for (int c = 0; c < 2; ++c) {
      const RunResult& cd = results[i + c];
      const RunResult& exact = results[i + 2 + c];
      ASSERT_EQ(exact.controller, cd.controller + "-exact");
      ASSERT_EQ(exact.plan.target.id, cd.plan.target.id);
      EXPECT_EQ(exact.success(), cd.success());
      for (const auto& [pe, pc] : {std::pair{exact.effort.p_base, cd.effort.p_base},
                                   std::pair{exact.effort.p_template, cd.effort.p_template}}) {
        ASSERT_GT(pc, 0.0);
        EXPECT_LE(std::abs(std::log(pe / pc)), 0.02) << runFileStem(exact) << ": " << pe
                                                     << " against " << pc;
        ++figures;
      }
    }
  }
  EXPECT_EQ(figures, 96);
}

TEST(Study, TheSummaryNotesRunsOutsideTheModelAndInputsWithoutEffect) {
  // The default study stays within the small-deflection model, and its template holds the
  // needle: the summary has neither note.
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {9};
  spec.controllers = {"data"};
  std::vector<RunResult> runs = runStudy(p, spec);
  ASSERT_EQ(runs.size(), 2u);
  for (const RunResult& r : runs) {
    EXPECT_GT(r.max_abs_slope, 0.0);
    EXPECT_LE(r.max_abs_slope, kSmallDeflectionMaxSlope);
    EXPECT_TRUE(r.effort.template_held);
  }
  std::string md = studySummaryMarkdown(runs);
  EXPECT_EQ(md.find("Outside the model's validity"), std::string::npos) << md;
  EXPECT_EQ(md.find("n/a"), std::string::npos) << md;
  // A run that got steeper than 0.2 is listed; a template that never held the needle has no
  // effort, shown as n/a.
  runs[0].max_abs_slope = 0.71;
  runs[1].effort.template_held = false;
  runs[1].effort.p_template = 0.0;
  md = studySummaryMarkdown(runs);
  EXPECT_NE(md.find("Outside the model's validity (MODEL.md §2, small deflection: |slope| <= 0.20"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- target 9, path, data: slope up to 0.710"), std::string::npos) << md;
  EXPECT_NE(md.find(" / n/a |"), std::string::npos) << md;
  EXPECT_NE(md.find("T n/a: in 1 run(s) the template never held the needle"), std::string::npos)
      << md;
}

TEST(Study, RejectsUnknownTargetsAndControllers) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.target_ids = {42};
  try {
    validateStudySpec(p, spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target 42 is not in phantom"), std::string::npos);
  }
  spec.target_ids = {};
  spec.controllers = {"data", "magic"};
  EXPECT_THROW(validateStudySpec(p, spec), std::invalid_argument);
}

TEST(Study, CancelStopsARunningStudy) {
  // Cancel from the progress callback once a few runs are done: the study stops with the
  // finished runs only (the first version's test cancelled before it started).
  const Phantom p = prostate();
  std::atomic<bool> cancel{false};
  std::atomic<int> seen{0};
  StudySpec spec;
  spec.jobs = 2;
  const auto results = runStudy(
      p, spec,
      [&](int done, int) {
        seen = done;
        if (done >= 12 + 5) cancel = true;  // 12 plans, then 5 runs
      },
      &cancel);
  EXPECT_TRUE(cancel.load());
  EXPECT_GE(results.size(), 5u);
  EXPECT_LT(results.size(), 96u / 2);
  for (const RunResult& r : results) EXPECT_NE(r.stop, StopReason::kRunning);
}

}  // namespace
}  // namespace needlelab

namespace needlelab {
namespace {

// The paper's future work: input subsets, budgets and the stretch limit over the 12 targets.

TEST(StudyBeyondThePaper, InputsLeftOutNeverMoveInAnyStep) {
  const Phantom p = prostate();
  for (const auto& [inputs, fixed] : {std::pair{"insert,template", 1}, std::pair{"insert,base", 2}}) {
    StudySpec spec;
    spec.target_ids = {1, 9};
    spec.settings = {{"inputs", inputs}};
    const auto results = runStudy(p, spec);
    ASSERT_EQ(results.size(), 2u * 2u * 4u);
    for (const RunResult& r : results) {
      ASSERT_FALSE(r.history.empty());
      for (const StepRecord& st : r.history) {
        ASSERT_EQ(st.inputs[fixed], r.initial_inputs[fixed]) << inputs << " " << runFileStem(r);
        ASSERT_EQ(st.dx_applied[fixed], 0.0);
      }
    }
  }
}

TEST(StudyBeyondThePaper, BudgetsAreNeverExceededAndTheyBind) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.settings = {{"template_budget_mm", "10"}, {"base_budget_mm", "25"}};
  const auto results = runStudy(p, spec);
  int bound = 0;
  for (const RunResult& r : results) {
    for (const StepRecord& st : r.history) {
      EXPECT_LE(std::abs(st.inputs[2] - r.initial_inputs[2]), 10.0 + 1e-9) << runFileStem(r);
      EXPECT_LE(std::abs(st.inputs[1] - r.initial_inputs[1]), 25.0 + 1e-9) << runFileStem(r);
      bound += st.template_budget_active || st.base_budget_active;
    }
    // The run CSV carries the constraint columns.
    EXPECT_NE(runStepsCsv(r).find("template_budget_active"), std::string::npos);
  }
  EXPECT_GT(bound, 20);  // data-raw's pivoting on the deep targets meets the budgets
}

TEST(StudyBeyondThePaper, TheStretchLimitHoldsWithinItsLinearisation) {
  // The exact model (scale 1): the only error left is the linearisation over one step, and
  // the first step into tissue (whose gradient is 0 before any tissue is loaded).
  const Phantom p = prostate();
  StudySpec spec;
  spec.controllers = {"mech", "mech-exact"};
  spec.settings = {{"min_stretch", "0.95"}};
  const auto results = runStudy(p, spec);
  StudySpec free = spec;
  free.settings.clear();
  const auto unconstrained = runStudy(p, free);
  double worst = 1.0, worst_free = 1.0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_TRUE(results[i].success()) << runFileStem(results[i]) << ": " << results[i].message;
    worst = std::min(worst, results[i].min_stretch);
    worst_free = std::min(worst_free, unconstrained[i].min_stretch);
    for (const StepRecord& st : results[i].history) {
      // Where the limit bound, the tissue ends within the linearisation of it.
      if (st.stretch_active) {
        EXPECT_GE(st.min_stretch, 0.95 - 0.003) << runFileStem(results[i]);
      }
    }
  }
  EXPECT_LT(worst_free, 0.93);     // unconstrained, the deep point tasks compress to 0.926
  EXPECT_GE(worst, 0.95 - 0.003);  // constrained, within the linearisation (0.947)
}

TEST(StudyBeyondThePaper, AnImpossibleBudgetStopsAsInfeasible) {
  // The paper's targets lie on their planned straight insertions, which need no lateral
  // move at all; a lesion found 4 mm off its plan does. Budgets of 0.5 mm cannot reach it.
  const Phantom p = prostate();
  const NeedleModel plant(p.scene);
  TargetPlan plan = planTarget(plant, *p.findTarget(9));
  plan.goal[1] -= 4.0;
  for (const char* name : {"data", "data-raw", "mech+50", "mech-50"}) {
    ControllerSettings s = controllerByName(name);
    s.template_budget_mm = 0.5;
    s.base_budget_mm = 0.5;
    ControlRun run(plant, plan, Task::kPointStabilization, s);
    EXPECT_EQ(run.runToEnd(), StopReason::kInfeasible) << name << ": " << stopReasonName(run.stopReason());
    EXPECT_NE(run.message().find("constraints hold the tip away"), std::string::npos) << run.message();
    EXPECT_GT(run.history().back().err_mm, 1.0);
    // Unconstrained, the same controller reaches it.
    ControllerSettings free = controllerByName(name);
    ControlRun reach(plant, plan, Task::kPointStabilization, free);
    EXPECT_EQ(reach.runToEnd(), StopReason::kGoalReached) << name;
  }
}

TEST(StudyBeyondThePaper, BadSettingsAreRefusedNamingTheSetting) {
  const Phantom p = prostate();
  StudySpec spec;
  spec.settings = {{"min_stretch", "0.95"}};  // the data-driven controllers have no model
  try {
    validateStudySpec(p, spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller data: min_stretch: needs a mechanics-based"),
              std::string::npos)
        << e.what();
  }
  spec.settings = {{"inputs", "insert,elbow"}};
  EXPECT_THROW(validateStudySpec(p, spec), std::invalid_argument);
}

TEST(PlanReport, EveryTargetHasItsHoleEffortStretchAndWarnings) {
  Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  p.targets.push_back({40, "near urethra", 40.0, 9.0, 0.0, false});
  const PlanReport r = makePlanReport(p, controllerByName("mech-50"), kDefaultOrganMarginMm, 2);
  ASSERT_EQ(r.rows.size(), 13u);
  double depth = 0.0;
  for (const PlanReportRow& row : r.rows) {
    EXPECT_GE(row.target.depth_mm, depth);  // the study's order: ascending in depth
    depth = row.target.depth_mm;
    EXPECT_EQ(row.check.hole, templateHole(p.scene.needle_template, row.check.y_entry_mm));
    EXPECT_NEAR(row.check.y_entry_mm, row.target.y_mm - row.deflection_mm, 1e-12);
    EXPECT_EQ(row.path.controller, "mech-50");
    EXPECT_EQ(row.path.task, Task::kPathFollowing);
    EXPECT_EQ(row.point.task, Task::kPointStabilization);
    EXPECT_GT(row.path.steps, 0);
    // The planned straight insertion reaches the target in the model up to its step size.
    EXPECT_LT(row.unsteered_error_mm, 0.5) << row.target.id;
    EXPECT_EQ(row.check.warnings.empty(), row.target.id != 40) << row.target.id;
  }
  const std::string csv = planReportCsv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 14);
  EXPECT_NE(csv.find("40,\"near urethra\",40,9,"), std::string::npos);
  EXPECT_NE(csv.find("urethra (x"), std::string::npos);
  ControllerSettings bad = controllerByName("data");
  bad.goal_tolerance_mm = -1.0;
  EXPECT_THROW((void)makePlanReport(p, bad), std::invalid_argument);
  EXPECT_THROW((void)makePlanReport(p, controllerByName("data"), -1.0), std::invalid_argument);
}

TEST(PlanReport, RunsTheControllerWithEverySettingAsGiven) {
  // A session's controller with a constraint, a sensor and a filter (example 5's lesson): the
  // report's row is the run of exactly those settings, not of the controller's name.
  const Phantom p = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  ControllerSettings s = controllerByName("mech");
  s.min_stretch = 0.95;
  s.sensor = "gaussian:0.2";
  s.filter = "kalman";
  s.seed = 7;
  Phantom one = p;
  one.targets = {*p.findTarget(8)};
  const PlanReport r = makePlanReport(one, s, kDefaultOrganMarginMm, 1);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.controller, s);
  EXPECT_EQ(r.controller_name, "mech");
  const NeedleModel plant(p.scene);
  const TargetPlan plan = planTarget(plant, *p.findTarget(8));
  for (const Task task : {Task::kPathFollowing, Task::kPointStabilization}) {
    ControlRun run(plant, plan, task, s);
    run.runToEnd();
    const RunResult& row = task == Task::kPathFollowing ? r.rows[0].path : r.rows[0].point;
    EXPECT_EQ(row.settings, s);
    EXPECT_EQ(row.steps, static_cast<int>(run.history().size()));
    EXPECT_EQ(row.history, run.history());
    EXPECT_EQ(row.effort.p_base, run.effort().p_base);
  }
  // The unconstrained controller of the same name gives another run (the bug this guards).
  const PlanReport plain = makePlanReport(one, controllerByName("mech"), kDefaultOrganMarginMm, 1);
  EXPECT_NE(plain.rows[0].point.history, r.rows[0].point.history);
  // The CSV names the settings that differ from the kind's defaults.
  const std::string csv = planReportCsv(r);
  EXPECT_NE(csv.find("sensor=gaussian:0.2; seed=7; filter=kalman; min_stretch=0.95"), std::string::npos) << csv;
}

}  // namespace
}  // namespace needlelab
