#pragma once

// Structs with every field set to a value other than its default, for round-trip tests:
// write → read must give each back equal. The field counts asserted beside them make a
// field added later (and not set here, not written by the file format) fail the tests.

#include <limits>

#include "calibrate/measurements.h"
#include "control/plan.h"
#include "phantom/phantom.h"
#include "session/session.h"
#include "support/field_count.h"

namespace needlelab::testing {

static_assert(fieldCount<NeedleParams>() == 5, "NeedleParams changed: update the fixture and the phantom file");
static_assert(fieldCount<TemplateParams>() == 5, "TemplateParams changed: update the fixture and the phantom file");
static_assert(fieldCount<BevelParams>() == 4, "BevelParams changed: update the fixture and the phantom file");
static_assert(fieldCount<SolverParams>() == 10, "SolverParams changed: update the fixture and the phantom file");
static_assert(fieldCount<Layer>() == 6, "Layer changed: update the fixture and the phantom file");
static_assert(fieldCount<TissueParams>() == 3, "TissueParams changed: update the fixture and the phantom file");
static_assert(fieldCount<Scene>() == 5, "Scene changed: update the fixture and the phantom file");
static_assert(fieldCount<Target>() == 6, "Target changed: update the fixture and the phantom file");
static_assert(fieldCount<Organ>() == 4, "Organ changed: update the fixture and the phantom file");
static_assert(fieldCount<BackgroundImage>() == 5, "BackgroundImage changed: update the fixture and the phantom file");
static_assert(fieldCount<PlanningParams>() == 1,
              "PlanningParams changed: update the fixture and the phantom file");
static_assert(fieldCount<Phantom>() == 7,
              "Phantom changed: update the fixture and the phantom file");
static_assert(fieldCount<TargetPlan>() == 8,
              "TargetPlan changed: update the targets table, the plan report, plan.csv and the "
              "Python plan()");
static_assert(fieldCount<ControllerSettings>() == 31,
              "ControllerSettings changed: add the field to controllerSettingFields() and the fixture");
static_assert(fieldCount<StepRecord>() == 34, "StepRecord changed: update the fixture and the session file");
static_assert(fieldCount<RunTrace>() == 8, "RunTrace changed: update the fixture and the session file");
static_assert(fieldCount<Session>() == 6, "Session changed: update the fixture and the session file");
static_assert(fieldCount<Measurement>() == 9, "Measurement changed: update the fixture and the CSV format");
static_assert(fieldCount<MeasurementSet>() == 2, "MeasurementSet changed: update the fixture and the CSV format");

/// A valid phantom in which no field has its default value.
inline Phantom everyFieldPhantom() {
  Phantom p;
  p.name = "fixture phantom";
  p.description = "every field set";
  Scene& s = p.scene;
  s.needle = {150.0, 1.1, 0.4, 190e3, 0.75};
  s.needle_template = {-25.5, false, 2.5, 4.0, 1.5};
  s.bevel = {0.35, 0.45, 0.3, 0.5};
  s.tissue.layers = {{"outer", 0.5, 3.0, 150.0, 1.5, 40.0}, {"inner", 3.0, 60.0, 2500.0, -0.5, 45.0}};
  s.tissue.lambda_min = 0.07;
  s.tissue.lambda_warn = 0.6;
  s.solver.residual_tol = 2e-9;
  s.solver.constraint_tol_mm = 3e-10;
  s.solver.rounding_floor_factor = 8.0;
  s.solver.rounding_floor_load_fraction = 2e-4;
  s.solver.rounding_step_tol_mm = 3e-7;
  s.solver.max_newton_iterations = 30;
  s.solver.max_halvings = 7;
  s.solver.gauss_points = 4;
  s.solver.split_at_contact_points = true;
  s.solver.contact_tolerance_mm = 2e-9;
  p.targets = {{3, "apex", 40.0, -1.25, -0.031, true}, {7, "", 20.5, 0.5, 0.0, false}};
  p.organs = {{"gland", {{{10.0, -5.0}}, {{50.0, -5.0}}, {{30.0, 8.0}}}, false, true},
              {"duct", {{{10.0, 9.0}}, {{50.0, 9.0}}, {{30.0, 12.0}}}, true, false}};
  p.background = BackgroundImage{"/tmp/needlelab-fixture/slice.png", true, {{0.125, 0.25}}, {{-3.5, 21.0}}, 0.4};
  p.planning.entry = EntryMode::kHole;
  return p;
}

/// Controller settings in which no field has its default value.
inline ControllerSettings everyFieldSettings() {
  ControllerSettings c;
  c.kind = "mech-exact";
  c.name = "my controller";
  c.kp = Eigen::Vector3d(0.4, 0.9, 0.2);
  c.regulate = false;
  c.regulation_bound_mm = 0.7;
  c.probe_step_mm = 0.05;
  c.broyden_min_step_mm = 2e-9;
  c.model_modulus_scale = 1.25;
  c.fd_epsilon_mm = 5e-4;
  c.max_insertion_step_mm = 0.8;
  c.lateral_limit_mm = 30.0;
  c.condition_bound = 1e5;
  c.goal_tolerance_mm = 0.3;
  c.max_steps = 250;
  c.safety_min_stretch = 0.15;
  c.max_overshoot_mm = 8.0;
  c.sensor = "ultrasound:1.2:0.1";
  c.seed = 123456789012345ull;
  c.filter = "kalman";
  c.process_noise_mm = 0.07;
  c.process_noise_slope = 0.003;
  c.inputs = "template,bevel,insert";
  c.outputs = "y,x";
  c.output_weights = Eigen::Vector3d(0.25, 2.0, 0.0);
  c.redundancy = "max-stretch";
  c.nullspace_gain = 0.35;
  c.stretch_ascent_mm = 0.15;
  c.base_budget_mm = 12.5;
  c.template_budget_mm = 7.5;
  c.min_stretch = 0.9;
  c.stretch_trust_region_mm = 0.5;
  return c;
}

/// A step record in which no field has its default value.
inline StepRecord everyFieldStep(int n) {
  StepRecord r;
  r.step = n;
  r.y = TipState(1.0 + n, -0.2, -0.01);
  r.y_true = TipState(1.01 + n, -0.21, -0.011);
  r.y_desired = TipState(2.0 + n, -0.3, -0.02);
  r.error = r.y - r.y_desired;
  r.jacobian << 1.0, 0.0, 0.0, -0.003, -0.4, 1.2, -0.0001, -0.01, 0.012;
  r.condition = n == 1 ? std::numeric_limits<double>::infinity() : 1234.5;
  r.dx_raw = Eigen::Vector3d(1.5, -0.2, 0.3);
  r.dx_applied = Eigen::Vector3d(1.0, -0.1, 0.15);
  r.damped = r.regulated = r.insertion_clipped = r.lateral_limited = true;
  r.ls_residual = 0.0125;
  r.predicted_stretch = 0.91;
  r.base_budget_active = r.template_budget_active = r.stretch_active = true;
  r.inputs = Inputs(-168.0 + n, -0.4, -0.25);
  r.y_after = TipState(2.0 + n, -0.31, -0.021);
  r.measured = n % 2 == 0;  // false is the non-default of a step that saw the tip
  r.y_meas = TipState(2.02 + n, -0.3, -0.02);
  r.y_est = TipState(2.01 + n, -0.305, -0.0205);
  r.filter_gain << 0.5, 0.0, 0.0, 0.0, 0.4, 0.01, 0.0, 0.01, 0.3;
  r.filter_covariance << 0.02, 0.0, 0.0, 0.0, 0.03, 1e-4, 0.0, 1e-4, 2e-5;
  r.err_mm = 12.5;
  r.min_stretch = 0.93;
  r.newton_iterations = 9;
  r.bevel_fraction = 0.375;
  r.bevel_column = Eigen::Vector3d(0.01, 0.2, 0.004);
  r.bevel_orientation = -1;
  r.bevel_flips = 3 + n;
  r.stop = StopReason::kSafetyAbort;
  r.message = "tissue over-compressed";
  return r;
}

/// A session in which no field has its default value, with one kept run of three steps.
inline Session everyFieldSession() {
  Session s;
  s.phantom = everyFieldPhantom();
  s.selected_target = 7;
  s.task = Task::kPathFollowing;
  s.controller = everyFieldSettings();
  RunTrace t;
  t.label = "target 3 · mechanics +25 %";
  t.target_id = 3;
  t.task = Task::kPathFollowing;
  t.controller = everyFieldSettings();
  t.controller.name = "the kept run's own controller";
  t.stop = StopReason::kStepLimit;
  t.message = "no success within 3 steps";
  t.initial_inputs = Inputs(-150.0, 0.2, 0.3);
  t.steps = {everyFieldStep(0), everyFieldStep(1), everyFieldStep(2)};
  s.runs = {t};
  s.notes = "Two paragraphs of notes, with \"quotes\" and a unicode λ.\n\nThe second one.";
  return s;
}

/// Measurements in which every field has a non-default value in some point (lines as the
/// CSV writer numbers them: header on line 1).
inline MeasurementSet everyFieldMeasurements() {
  MeasurementSet m;
  m.source = "fixture.csv";
  m.points = {{2, 1, 0.5, 30.0, true, 10.0, -0.4, true, -0.02},
              {3, 2, -0.25, 41.5, false, 0.0, -1.1, false, 0.0}};
  return m;
}

}  // namespace needlelab::testing
