#include "control/control_run.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/estimators/broyden.h"
#include "control/registry.h"

namespace needlelab {

namespace {

/// History storage reserved at reset, so that steps do not reallocate it (longer runs grow
/// it geometrically past this).
constexpr int kReservedSteps = 4096;

ControllerSettings validated(ControllerSettings s) {
  if (const std::string err = validateControllerSettings(s); !err.empty()) {
    throw std::invalid_argument(err);
  }
  return s;
}

/// The exploratory move: the setting, or with 0 the one the sensor's lateral noise at the
/// start configuration gives (exploratoryMoveMm).
double resolvedExploratoryMove(const ControllerSettings& s, const Sensor& sensor, Plant& plant,
                               double y_entry_mm) {
  if (s.probe_step_mm > 0.0) return s.probe_step_mm;
  plant.reset(y_entry_mm);
  return exploratoryMoveMm(0.0, sensor.lateralSigmaMm(plant));
}

ControllerSettings withProbe(ControllerSettings s, double probe_mm) {
  s.probe_step_mm = probe_mm;
  return s;
}

/// The target sensor's stream: the run's seed, spread apart from the tip sensor's.
std::uint64_t targetSeed(std::uint64_t seed) { return splitMix64(seed ^ 0x7461726765745F73ull); }

TipFilter makeFilter(const ControllerSettings& s) {
  return TipFilter(*tipFilterKind(s.filter),
                   Eigen::Vector3d(s.process_noise_mm, s.process_noise_mm, s.process_noise_slope));
}

}  // namespace

Effort effort(const Inputs& initial, const std::vector<StepRecord>& history, double x_goal_mm,
              const NeedleModel* plant) {
  Effort e;
  e.template_held = !plant || plant->templateActive(initial);
  for (const StepRecord& r : history) {
    e.p_base = std::max(e.p_base, std::abs(r.inputs[1] - initial[1]));
    if (plant && !plant->templateActive(r.inputs)) continue;
    e.template_held = true;
    e.p_template = std::max(e.p_template, std::abs(r.inputs[2] - initial[2]));
  }
  e.p_base *= 100.0 / x_goal_mm;
  e.p_template *= 100.0 / x_goal_mm;
  if (!history.empty()) e.flips = history.back().bevel_flips;
  if (plant) e.p_bevel = e.flips * plant->scene().bevel.flip_cost;
  return e;
}

ControlRun::ControlRun(const NeedleModel& plant_model, TargetPlan plan, Task task,
                       ControllerSettings settings, const Scene* nominal,
                       std::unique_ptr<Law> law)
    : plan_(std::move(plan)),
      task_(task),
      settings_(validated(std::move(settings))),
      bevel_input_(selectsBevel(settings_.inputs)),
      plant_(plant_model),
      sensor_(makeSensor(settings_.sensor)),
      exploratory_move_mm_(resolvedExploratoryMove(settings_, *sensor_, plant_, plan_.y_entry_mm)),
      estimator_(makeEstimator(withProbe(settings_, exploratory_move_mm_),
                               nominal ? *nominal : plant_model.scene())),
      law_(law ? std::move(law) : makeLaw(settings_)),
      measure_([this](TipState& y) {
        TipMeasurement m;
        const bool seen = sensor_->measure(plant_, rng_, m);
        y = m.y;
        return seen;
      }),
      filter_(makeFilter(settings_)),
      target_noise_mm_(targetSensorNoiseMm(settings_.target_sensor)),
      target_(target_noise_mm_) {
  estimator_->setPlan(plan_, task_);
  reset();
}

ControlRun::~ControlRun() = default;

void ControlRun::reset() {
  plant_.reset(plan_.y_entry_mm);
  moved_plan_ = plan_;
  initial_inputs_ = plant_.inputs();
  rng_.seed(settings_.seed);
  target_rng_.seed(targetSeed(settings_.seed));
  history_.clear();
  history_.reserve(static_cast<std::size_t>(std::min(settings_.max_steps, kReservedSteps)) + 1);
  stop_ = StopReason::kRunning;
  awaiting_ = false;
  message_.clear();
  idle_ = StepRecord{};
  idle_.inputs = initial_inputs_;
  idle_.y = idle_.y_true = idle_.y_after = idle_.y_meas = plant_.tip();
  // The estimator's start (Broyden probes the plant), then the first measurement.
  bool moved = false;
  std::string why;
  if (!estimator_->reset(plant_, measure_, moved, why)) {
    stop_ = idle_.stop = StopReason::kSolverFailure;
    message_ = idle_.message = why;
    observeTarget(true);  // no estimate of the run before stays
    return;
  }
  if (moved) plant_.reset(plan_.y_entry_mm);  // exactly the start configuration
  // The first estimate: the first measurement, or, if the tip was not seen, the start
  // configuration the robot set (the straight needle at the skin), known exactly.
  TipMeasurement m;
  idle_.measured = sensor_->measure(plant_, rng_, m);
  if (idle_.measured) {
    filter_.reset(m.y, m.covariance);
    idle_.y_meas = m.y;
  } else {
    filter_.reset(plant_.tip(), Eigen::Matrix3d::Zero());
  }
  idle_.y = idle_.y_est = filter_.estimate();
  idle_.filter_covariance = filter_.covariance();
  observeTarget(true);
}

void ControlRun::observeTarget(bool first) {
  if (target_noise_mm_ <= 0.0) return;
  const TipState g = goal();
  Eigen::Vector2d z(g[0], g[1]);
  for (int i = 0; i < 2; ++i) z[i] += target_noise_mm_ * standardNormal(target_rng_);
  if (first) {
    target_.reset(z);
  } else {
    target_.observe(z);
  }
}

TipState ControlRun::desired(int n) const {
  const TipState planned = desiredTip(plan_, task_ == Task::kPathFollowing, n);
  TipState out = planned;
  if (plant_.state().motion.active()) {
    // Path following's path and the goal are material: they move with the tissue they lie in.
    const std::array<double, 2> p = plant_.model().movedPoint(plant_.state(), planned[0], planned[1]);
    out = {p[0], p[1], planned[2]};
  }
  if (target_noise_mm_ > 0.0) {
    // A target seen through a sensor: the path is carried by the estimate's offset from the
    // target, so that it ends where the controller believes the target is.
    const TipState offset = aimedGoal() - goal();
    out[0] += offset[0];
    out[1] += offset[1];
  }
  return out;
}

TipState ControlRun::aimedGoal() const {
  if (target_noise_mm_ <= 0.0) return goal();
  return {target_.estimate()[0], target_.estimate()[1], plan_.goal[2]};
}

double ControlRun::aimedGoalError(const TipState& y) const {
  if (target_noise_mm_ <= 0.0) return goalError(y);
  const TipState g = aimedGoal();
  return std::hypot(y[0] - g[0], y[1] - g[1]);
}

TipState ControlRun::goal() const {
  if (!plant_.state().motion.active()) return plan_.goal;
  const std::array<double, 2> p = plant_.model().movedPoint(plant_.state(), plan_.goal[0], plan_.goal[1]);
  return {p[0], p[1], plan_.goal[2]};
}

Effort ControlRun::effort() const {
  return needlelab::effort(initial_inputs_, history_, plan_.goal[0], &plant_.model());
}

double ControlRun::goalError(const TipState& y) const {
  const TipState g = goal();
  return std::hypot(y[0] - g[0], y[1] - g[1]);
}

bool ControlRun::currentJacobian(Eigen::Matrix3d& j, std::string* why) {
  std::string reason;
  const bool ok = estimator_->jacobian(plant_, j, reason);
  if (why) *why = reason;
  return ok;
}

const StepRecord& ControlRun::finish(StepRecord& r, StopReason why, std::string message) {
  r.stop = why;
  r.message = std::move(message);
  stop_ = why;
  message_ = r.message;
  return r;
}

const StepRecord& ControlRun::stopUnmoved(StepRecord& r, StopReason why, std::string message) {
  r.y_after = r.y_true;
  r.y_est = r.y;
  r.err_mm = goalError(r.y_true);
  return finish(r, why, std::move(message));
}

const StepRecord& ControlRun::step() {
  if (finished()) return history_.empty() ? idle_ : history_.back();
  const StepRecord& r = command();
  if (!awaiting_) return r;
  TipMeasurement m;
  const bool seen = sensor_->measure(plant_, rng_, m);
  return observe(seen ? &m : nullptr);
}

const StepRecord& ControlRun::command() {
  if (finished()) return history_.empty() ? idle_ : history_.back();
  if (awaiting_) return history_.back();
  StepRecord& r = history_.emplace_back();
  r.step = static_cast<int>(history_.size()) - 1;
  r.y = filter_.estimate();
  r.y_true = plant_.tip();
  r.inputs = plant_.inputs();
  r.bevel_orientation = plant_.state().bevel.orientation;
  r.bevel_flips = plant_.state().bevel.flips;
  r.y_desired = desired(r.step);
  if (target_noise_mm_ > 0.0) r.target_est = aimedGoal();
  // Already there (e.g. a target at the skin): stop without moving.
  if (aimedGoalError(r.y) <= settings_.goal_tolerance_mm) {
    r.y_after = r.y_true;
    r.measured = true;
    r.y_meas = r.y_est = r.y;
    r.filter_covariance = filter_.covariance();
    r.err_mm = goalError(r.y_true);
    return finish(r, StopReason::kGoalReached);
  }
  r.error = r.y - r.y_desired;

  // Jacobian: the data-driven estimate or the controller's model.
  std::string why;
  if (!estimator_->jacobian(plant_, r.jacobian, why)) {
    return stopUnmoved(r, StopReason::kSolverFailure, std::move(why));
  }

  // The bevel's column (issue 28): the next step with its new points turned against none.
  if (bevel_input_ &&
      !estimator_->bevelColumn(plant_, settings_.max_insertion_step_mm, r.bevel_column, why)) {
    return stopUnmoved(r, StopReason::kSolverFailure, std::move(why));
  }

  // The law: resolved rate, regulation, per-axis bounds, workspace.
  const double goal_base_x = (law_->followsPlan() ? plan_.goal[0] : aimedGoal()[0]) - plant_.model().lengthMm();
  const StretchSensitivity* stretch = estimator_->stretch();
  const HorizonPrediction* horizon = estimator_->horizon();
  if (horizon && (plant_.state().motion.active() || target_noise_mm_ > 0.0)) {
    // The goal and the path are material (as desired() and goal() say): the predictive law
    // plans towards where the tissue has carried them, not where they were planned, and with
    // a target sensor towards where the controller believes the target is.
    moved_horizon_ = *horizon;
    moved_plan_.goal = aimedGoal();
    const TipState offset = moved_plan_.goal - goal();
    for (std::size_t i = 0; i < moved_plan_.waypoints.size(); ++i) {
      const TipState& w = plan_.waypoints[i];
      const std::array<double, 2> p = plant_.model().movedPoint(plant_.state(), w[0], w[1]);
      moved_plan_.waypoints[i] = {p[0] + offset[0], p[1] + offset[1], w[2]};
    }
    moved_horizon_.plan = &moved_plan_;
    moved_horizon_.goal_base_x_mm = moved_plan_.goal[0] - plant_.model().lengthMm();
    horizon = &moved_horizon_;
  }
  const LawStep law = law_->step({r.jacobian, r.error, plant_.inputs(), goal_base_x,
                                  initial_inputs_, stretch, r.step, &r.y, horizon,
                                  bevel_input_ ? &r.bevel_column : nullptr});
  r.bevel_fraction = law.bevel;
  r.dx_raw = law.dx_raw;
  r.dx_applied = law.dx_applied;
  r.condition = law.condition;
  r.damped = law.damped;
  r.regulated = law.regulated;
  r.insertion_clipped = law.insertion_clipped;
  r.lateral_limited = law.lateral_limited;
  r.ls_residual = law.ls_residual;
  r.predicted_stretch = law.predicted_stretch;
  r.base_budget_active = law.base_budget_active;
  r.template_budget_active = law.template_budget_active;
  r.stretch_active = law.stretch_active;
  r.predicted = law.predicted;
  if (!law.failure.empty()) {  // an external law could not decide
    r.dx_applied.setZero();  // the law's move is not made
    r.min_stretch = plant_.stretch().min_stretch;
    return stopUnmoved(r, StopReason::kControllerError, law.failure);
  }
  if (law.infeasible) {
    r.dx_applied.setZero();  // the law's move is not made
    r.min_stretch = plant_.stretch().min_stretch;
    return stopUnmoved(r, StopReason::kInfeasible, law.infeasible_reason);
  }

  // Apply to the plant.
  const Inputs before = plant_.inputs();
  if (bevel_input_) plant_.setBevelTurnedFraction(law.bevel);
  const SolveReport rep = plant_.moveTo(before + law.dx_applied);
  r.bevel_orientation = plant_.state().bevel.orientation;
  r.bevel_flips = plant_.state().bevel.flips;
  r.newton_iterations = rep.newton_iterations;
  r.inputs = plant_.inputs();
  r.y_after = plant_.tip();
  r.err_mm = goalError(r.y_after);
  const StretchSummary st = plant_.stretch();
  r.min_stretch = st.min_stretch;
  if (plant_.state().motion.active()) r.motion = plant_.model().layerShifts(plant_.state());
  if (!rep.converged) {
    r.y_est = r.y;
    return finish(r, StopReason::kSolverFailure, "plant: " + rep.message);
  }

  pending_before_ = before;
  pending_goal_base_x_ = goal_base_x;
  awaiting_ = true;
  return r;
}

const StepRecord& ControlRun::observe(const TipMeasurement* m) {
  if (!awaiting_) return history_.empty() ? idle_ : history_.back();
  awaiting_ = false;
  StepRecord& r = history_.back();
  const double goal_base_x = pending_goal_base_x_;
  const StretchSensitivity* stretch = estimator_->stretch();
  const StretchSummary st = plant_.stretch();

  // Predict (the insertion kinematics and the lateral inputs' predicted effect, TipFilter),
  // correct with the measurement, and let the estimator learn.
  const Eigen::Vector3d dx = plant_.inputs() - pending_before_;
  const Eigen::Vector3d effect = r.jacobian.rightCols<2>() * dx.tail<2>();
  const Eigen::Vector3d turn =
      bevel_input_ ? Eigen::Vector3d(r.bevel_column * r.bevel_fraction) : Eigen::Vector3d::Zero();
  filter_.predict(dx, effect, turn);
  r.measured = m != nullptr;
  if (r.measured) {
    r.y_meas = m->y;
    filter_.update(*m);
    const Eigen::Vector3d dy = filter_.estimate() - r.y;
    if (bevel_input_) {
      estimator_->updateWithBevel(dx, r.bevel_fraction, dy);
    } else {
      estimator_->update(dx, dy);
    }
  }
  r.y_est = filter_.estimate();
  r.filter_gain = filter_.gain();
  r.filter_covariance = filter_.covariance();
  r.filter_nis = r.measured ? filter_.nis() : 0.0;

  // The target seen again after the move (a target sensor).
  observeTarget(false);

  // Stopping: goal (as estimated), safety, step limit, an open-loop law at its depth.
  const bool law_done =
      law_->done({r.jacobian, r.error, plant_.inputs(), goal_base_x, initial_inputs_, stretch});
  if (aimedGoalError(r.y_est) <= settings_.goal_tolerance_mm) {
    finish(r, StopReason::kGoalReached);
  } else if (st.min_stretch < settings_.safety_min_stretch) {
    finish(r, StopReason::kSafetyAbort,
           "tissue over-compressed: stretch " + std::to_string(st.min_stretch) + " at x = " +
               std::to_string(st.x_mm) + " mm");
  } else if (r.y_after[0] > goal()[0] + settings_.max_overshoot_mm) {
    finish(r, StopReason::kSafetyAbort, "tip passed the goal depth by more than " +
                                            std::to_string(settings_.max_overshoot_mm) + " mm");
  } else if (law_done) {
    finish(r, StopReason::kAtDepth, "at the target's depth without steering");
  } else if (r.step + 1 >= settings_.max_steps) {
    finish(r, StopReason::kStepLimit,
           "no success within " + std::to_string(settings_.max_steps) + " steps");
  }
  return r;
}

void ControlRun::observeStart(const TipMeasurement& m) {
  if (!history_.empty() || finished()) return;
  filter_.reset(m.y, m.covariance);
  idle_.measured = true;
  idle_.y_meas = m.y;
  idle_.y = idle_.y_est = filter_.estimate();
  idle_.filter_covariance = filter_.covariance();
}

void ControlRun::stopExternally(StopReason why, std::string message) {
  if (finished()) return;
  if (history_.empty()) {
    finish(idle_, why, std::move(message));
    return;
  }
  StepRecord& r = history_.back();
  if (awaiting_) {
    // The move was commanded but never measured: the estimate stays the prediction's start.
    awaiting_ = false;
    r.measured = false;
    r.y_est = r.y;
    r.filter_covariance = filter_.covariance();
  }
  finish(r, why, std::move(message));
}

StopReason ControlRun::runToEnd() {
  while (!finished()) step();
  return stop_;
}

}  // namespace needlelab
