#include "control/step_fields.h"

namespace needlelab {

namespace {

using R = StepRecord;
using F = StepInFile;
using C = StepColumns;

// The table. Its order is the step CSV's column order (after the row number); the session
// file's keys are sorted by the JSON writer, so their order does not matter there.
const StepField kFields[] = {
    {"step", "Step", "", "0-based index n of the step (the CSV numbers its rows n + 1 instead)",
     &R::step, F::kRequired, C::kNone, "", false},
    {"y_after", "Tip after the move", "mm, mm, dy/dx", "The plant's true tip after the move",
     &R::y_after, F::kRequired, C::kAlways, "x_tip_mm,y_tip_mm,k_tip", true},
    {"measured", "Measured", "", "The sensor saw the tip after the move", &R::measured,
     F::kOptional, C::kEstimates, "measured", false},
    {"y_meas", "Measured tip", "mm, mm, dy/dx", "What the sensor measured (when it saw the tip)",
     &R::y_meas, F::kRequired, C::kMeasured, "x_meas_mm,y_meas_mm,k_meas", false},
    {"y_est", "Estimated tip", "mm, mm, dy/dx", "The controller's estimate after the move",
     &R::y_est, F::kOptional, C::kEstimates, "x_est_mm,y_est_mm,k_est", true},
    {"filter_nis", "Normalised innovation", "",
     "The Kalman filter's νᵀS⁻¹ν of the step's update: a χ² of 3 degrees of freedom (mean 3) "
     "when the filter is consistent; 0 without an update",
     &R::filter_nis, F::kWhenSet, C::kFilter, "filter_nis", false},
    {"y_desired", "Desired tip", "mm, mm, dy/dx", "y_d of the step", &R::y_desired, F::kRequired,
     C::kAlways, "x_d_mm,y_d_mm,k_d", false},
    {"inputs", "Inputs after the move", "mm", "x_base, y_base, y_template after the move",
     &R::inputs, F::kRequired, C::kAlways, "x_base_mm,y_base_mm,y_template_mm", true},
    {"err_mm", "Error", "mm", "‖(x, y) − goal‖ of the true tip after the move", &R::err_mm,
     F::kRequired, C::kAlways, "err_mm", true},
    {"target_est", "Aimed-at target", "mm, mm, dy/dx",
     "The target the step aimed at, as the target sensor's running estimate had it (zero with "
     "the ideal target sensor)",
     &R::target_est, F::kWhenSet, C::kTarget, "x_target_est_mm,y_target_est_mm,k_target_est", false},
    {"dx_applied", "Applied move", "mm", "The move after regulation and bounds", &R::dx_applied,
     F::kRequired, C::kAlways, "dx_base_mm,dy_base_mm,dy_template_mm", false},
    {"condition", "Condition", "", "cond₂(J) of the step's Jacobian (may be infinite)",
     &R::condition, F::kRequired, C::kAlways, "jacobian_condition", false},
    {"damped", "Damped", "", "Damped least squares (cond(J) past its bound)", &R::damped,
     F::kOptional, C::kAlways, "damped", false},
    {"regulated", "Regulated", "", "The lateral steps were scaled to their bound", &R::regulated,
     F::kOptional, C::kAlways, "regulated", false},
    {"insertion_clipped", "Insertion clipped", "", "The insertion step was clipped to its bound",
     &R::insertion_clipped, F::kOptional, C::kAlways, "insertion_clipped", false},
    {"lateral_limited", "Lateral limit", "", "The workspace's lateral limit held an input",
     &R::lateral_limited, F::kOptional, C::kAlways, "lateral_limited", false},
    {"min_stretch", "Minimum stretch", "", "Smallest tissue stretch λ after the move",
     &R::min_stretch, F::kRequired, C::kAlways, "min_stretch", true},
    {"ls_residual", "Least-squares residual", "",
     "Residual of the least-squares step (fewer inputs than outputs)", &R::ls_residual,
     F::kOptional, C::kLaw, "ls_residual", false},
    {"predicted_stretch", "Predicted stretch", "",
     "The model's minimum stretch λ predicted after the move (0: none)", &R::predicted_stretch,
     F::kOptional, C::kLaw, "predicted_stretch", false},
    {"base_budget_active", "Base budget binds", "", "The base budget constrained the step",
     &R::base_budget_active, F::kOptional, C::kLaw, "base_budget_active", false},
    {"template_budget_active", "Template budget binds", "",
     "The template budget constrained the step", &R::template_budget_active, F::kOptional,
     C::kLaw, "template_budget_active", false},
    {"stretch_active", "Stretch limit binds", "", "The minimum stretch constrained the step",
     &R::stretch_active, F::kOptional, C::kLaw, "stretch_active", false},
    // The bevel input (issue 28): written only when set, so sessions without it stay as they were.
    {"bevel_fraction", "Bevel fraction", "",
     "F: share of this step's new contact points placed turned, in [0, 1]", &R::bevel_fraction,
     F::kWhenSet, C::kBevel, "bevel_fraction", false},
    {"bevel_orientation", "Bevel orientation", "",
     "The bevel after the move (+1 as the phantom, -1 turned)", &R::bevel_orientation,
     F::kWhenSet, C::kBevel, "bevel_orientation", true},
    {"bevel_flips", "Bevel flips", "", "Flips of the bevel so far, after the move",
     &R::bevel_flips, F::kWhenSet, C::kBevel, "bevel_flips", true},
    {"stop", "Stop", "", "Why the run stopped after this step (running: it goes on)", &R::stop,
     F::kRequired, C::kAlways, "stop", true},
    // Not in the CSV.
    {"y", "Tip seen", "mm, mm, dy/dx", "y⁽ⁿ⁾ as the controller saw it before the move", &R::y,
     F::kRequired, C::kNone, "", false},
    {"y_true", "True tip", "mm, mm, dy/dx", "The plant's true tip before the move", &R::y_true,
     F::kRequired, C::kNone, "", false},
    {"error", "Tip error", "mm, mm, dy/dx", "y − y_d", &R::error, F::kRequired, C::kNone, "",
     false},
    {"jacobian", "Jacobian", "", "The J used for this step", &R::jacobian, F::kRequired, C::kNone,
     "", false},
    {"dx_raw", "Raw move", "mm", "−J⁺Kp(y − y_d), before regulation and bounds", &R::dx_raw,
     F::kRequired, C::kNone, "", false},
    {"filter_gain", "Filter gain", "", "Kalman gain of the step's update", &R::filter_gain,
     F::kOptional, C::kNone, "", false},
    {"filter_covariance", "Filter covariance", "", "Covariance of the estimate y_est",
     &R::filter_covariance, F::kOptional, C::kNone, "", false},
    {"newton_iterations", "Newton iterations", "", "The plant's Newton iterations of the move",
     &R::newton_iterations, F::kOptional, C::kNone, "", false},
    {"bevel_column", "Bevel column", "mm, mm, dy/dx",
     "dy/dF used for this step: the next step with its new points turned against none",
     &R::bevel_column, F::kWhenSet, C::kNone, "", false},
    {"message", "Message", "", "Why the run stopped, for failures", &R::message, F::kWhenSet,
     C::kNone, "", false},
};

}  // namespace

std::span<const StepField> stepRecordFields() { return kFields; }

}  // namespace needlelab
