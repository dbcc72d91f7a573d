#pragma once

// Structs with every field set to a value other than its default, for round-trip tests:
// write → read must give each back equal. The field counts asserted beside them make a
// field added later (and not set here, not written by the file format) fail the tests.

#include <limits>
#include <string>
#include <type_traits>
#include <variant>

#include "calibrate/measurements.h"
#include "control/plan.h"
#include "control/step_fields.h"
#include "phantom/phantom.h"
#include "session/session.h"
#include "support/field_count.h"

namespace needlelab::testing {

// The records with field tables (StepRecord, the layer, needle, template, bevel, tissue model
// and solver) are counted against their tables instead (step_fields_test, scene_fields_test).
static_assert(fieldCount<Scene>() == 6, "Scene changed: update the fixture and the phantom file");
static_assert(fieldCount<LayerMotion>() == 6, "LayerMotion changed: update the fixture and the phantom file");
static_assert(fieldCount<LayerShift>() == 4, "LayerShift changed: update the fixture and the session file");
static_assert(fieldCount<Target>() == 6, "Target changed: update the fixture and the phantom file");
static_assert(fieldCount<Organ>() == 4, "Organ changed: update the fixture and the phantom file");
static_assert(fieldCount<BackgroundImage>() == 6, "BackgroundImage changed: update the fixture and the phantom file");
static_assert(fieldCount<PlanningParams>() == 1,
              "PlanningParams changed: update the fixture and the phantom file");
static_assert(fieldCount<Phantom>() == 7,
              "Phantom changed: update the fixture and the phantom file");
static_assert(fieldCount<TargetPlan>() == 8,
              "TargetPlan changed: update the targets table, the plan report, plan.csv and the "
              "Python plan()");
static_assert(fieldCount<ControllerSettings>() == 35,
              "ControllerSettings changed: add the field to controllerSettingFields() and the fixture");
static_assert(fieldCount<RunTrace>() == 9, "RunTrace changed: update the fixture and the session file");
static_assert(fieldCount<Session>() == 8, "Session changed: update the fixture and the session file");
static_assert(fieldCount<StudyResultRow>() == 8, "StudyResultRow changed: update the fixture and the session file");
static_assert(fieldCount<CampaignResultRow>() == 11,
              "CampaignResultRow changed: update the fixture and the session file");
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
  s.motion = {{"inner", 1.5, 2.0, 10.0, 30.0, std::nullopt}, {"outer", 0.0, 0.0, 0.0, 0.0, 12.5}};
  p.targets = {{3, "apex", 40.0, -1.25, -0.031, true}, {7, "", 20.5, 0.5, 0.0, false}};
  p.organs = {{"gland", {{{10.0, -5.0}}, {{50.0, -5.0}}, {{30.0, 8.0}}}, false, true},
              {"duct", {{{10.0, 9.0}}, {{50.0, 9.0}}, {{30.0, 12.0}}}, true, false}};
  p.background = BackgroundImage{"/tmp/needlelab-fixture/slice.png", true, {{0.125, 0.25}}, {{-3.5, 21.0}}, 0.4, 3};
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
  c.target_sensor = "ultrasound:0.7";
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
  c.horizon_mm = 12.0;
  c.mpc_move_weight = 0.02;
  c.mpc_rate_weight = 0.3;
  return c;
}

/// A step record in which every field of stepRecordFields() has a value of its own: none
/// its default, none another field's, and different in each n. Made from the table, so a
/// field added with its row needs nothing here (step_fields_test checks that the table
/// holds every field).
inline StepRecord everyFieldStep(int n) {
  const StepRecord defaults;
  StepRecord r;
  double k = 10.0 * n;
  for (const StepField& f : stepRecordFields()) {
    k += 1.0;
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(r.*m)>;
          if constexpr (std::is_same_v<T, double>) {
            r.*m = k + 0.25;
          } else if constexpr (std::is_same_v<T, int>) {
            r.*m = static_cast<int>(k) + 1000;
          } else if constexpr (std::is_same_v<T, bool>) {
            r.*m = !(defaults.*m);
          } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
            r.*m = Eigen::Vector3d(k + 0.5, -k - 0.125, k / 64.0);
          } else if constexpr (std::is_same_v<T, Eigen::Matrix3d>) {
            for (int i = 0; i < 9; ++i) (r.*m)(i / 3, i % 3) = k + i / 16.0;
          } else if constexpr (std::is_same_v<T, std::string>) {
            r.*m = std::string("λ ") + f.key + ", \"" + std::to_string(n) + "\"";
          } else {
            static_assert(std::is_same_v<T, StopReason>);
            r.*m = StopReason::kSafetyAbort;
          }
        },
        f.member);
  }
  r.step = n;
  r.condition = n == 1 ? std::numeric_limits<double>::infinity() : r.condition;
  r.measured = n % 2 == 0;  // false is the non-default of a step that saw the tip
  // The bevel input's values must lie in their ranges (the session reader checks them).
  r.bevel_fraction = 0.375 + n / 64.0;
  r.bevel_orientation = -1;
  // The structured fields (kStructuredStepFields) have no row: set by hand.
  r.motion = {{"inner", 0.75, 1.0, std::nullopt}, {"outer", -0.25, 0.0, -3.125}};
  r.predicted.count = 2;
  r.predicted.tips[0] = TipState(3.0 + n, -0.32, -0.022);
  r.predicted.tips[1] = TipState(4.0 + n, -0.35, -0.024);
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
  t.scene = s.phantom.scene;  // made before an edit of the inner layer's μ
  t.scene->tissue.layers[1].mu_pa = 1234.5;
  s.runs = {t};
  s.notes = "Two paragraphs of notes, with \"quotes\" and a unicode λ.\n\nThe second one.";
  s.study = {{1, 40.5, -2.25, Task::kPathFollowing, "mech*0.75-exact", 1.5, 0.625, StopReason::kStepLimit}};
  s.campaign = {{1, Task::kPathFollowing, "data-raw", 7, 0.5, 0.25, 1.75, 3.5, 2.0, 1.25, 0.875}};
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
