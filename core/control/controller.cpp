#include "control/controller.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace needlelab {

const char* taskName(Task t) { return t == Task::kPathFollowing ? "path" : "point"; }

const char* stopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kRunning: return "running";
    case StopReason::kGoalReached: return "goal";
    case StopReason::kStepLimit: return "step-limit";
    case StopReason::kSolverFailure: return "solver-failure";
    case StopReason::kSafetyAbort: return "safety-abort";
  }
  return "?";
}

ControllerSettings controllerByName(const std::string& name) {
  ControllerSettings s;
  s.name = name;
  if (name == "data") return s;
  if (name == "data-raw") {
    s.regulate = false;
    return s;
  }
  std::string base = name;
  const std::string exact = "-exact";
  if (base.size() > exact.size() && base.ends_with(exact)) {
    base.resize(base.size() - exact.size());
    s.jacobian = JacobianSource::kModelExact;
  } else {
    s.jacobian = JacobianSource::kModelCentralDifference;
  }
  if (base == "mech") return s;
  if (base == "mech+50") {
    s.model_modulus_scale = 1.5;
    return s;
  }
  if (base == "mech-50") {
    s.model_modulus_scale = 0.5;
    return s;
  }
  if (base.starts_with("mech*")) {
    try {
      std::size_t used = 0;
      const double scale = std::stod(base.substr(5), &used);
      if (used == base.size() - 5 && std::isfinite(scale) && scale > 0.0) {
        s.model_modulus_scale = scale;
        return s;
      }
    } catch (const std::exception&) {
    }
  }
  throw std::invalid_argument("unknown controller '" + name +
                              "' (accepted: data, data-raw, mech, mech+50, mech-50, mech*S with "
                              "S > 0, each mech one optionally with -exact)");
}

Effort effort(const Inputs& initial, const std::vector<StepRecord>& history, double x_goal_mm) {
  Effort e;
  for (const StepRecord& r : history) {
    e.p_base = std::max(e.p_base, std::abs(r.inputs[1] - initial[1]));
    e.p_template = std::max(e.p_template, std::abs(r.inputs[2] - initial[2]));
  }
  e.p_base *= 100.0 / x_goal_mm;
  e.p_template *= 100.0 / x_goal_mm;
  return e;
}

ControlRun::ControlRun(const NeedleModel& plant, TargetPlan plan, Task task,
                       ControllerSettings settings)
    : plant_(plant), plan_(std::move(plan)), task_(task), settings_(std::move(settings)) {
  if (settings_.jacobian != JacobianSource::kBroyden) {
    model_ = std::make_shared<const NeedleModel>(
        withScaledModuli(plant_.scene(), settings_.model_modulus_scale));
    model_ws_ = model_->makeWorkspace();
  }
  plant_ws_ = plant_.makeWorkspace();
  reset();
}

void ControlRun::reset() {
  plant_state_ = plant_.initialState(plan_.y_entry_mm);
  initial_inputs_ = plant_state_.inputs;
  history_.clear();
  stop_ = StopReason::kRunning;
  idle_ = StepRecord{};
  idle_.inputs = initial_inputs_;
  idle_.y = idle_.y_after = plant_.tip(plant_state_);
  broyden_.setZero();
  if (settings_.jacobian == JacobianSource::kBroyden) {
    // J⁽⁰⁾ from data: one small move per input on the plant, each undone before the next.
    const TipState y0 = plant_.tip(plant_state_);
    for (int j = 0; j < 3; ++j) {
      Inputs u = initial_inputs_;
      u[j] += settings_.probe_step_mm;
      SolveReport r = plant_.moveTo(u, plant_state_, plant_ws_);
      const TipState y1 = plant_.tip(plant_state_);
      SolveReport back = plant_.moveTo(initial_inputs_, plant_state_, plant_ws_);
      if (!r.converged || !back.converged) {
        stop_ = StopReason::kSolverFailure;
        idle_.stop = stop_;
        idle_.message = "exploratory move failed: " + (r.converged ? back.message : r.message);
        return;
      }
      broyden_.col(j) = (y1 - y0) / settings_.probe_step_mm;
    }
    plant_state_ = plant_.initialState(plan_.y_entry_mm);  // exactly the start configuration
  }
}

TipState ControlRun::desired(int n) const {
  if (task_ == Task::kPathFollowing && n >= 0 && n < static_cast<int>(plan_.waypoints.size())) {
    return plan_.waypoints[n];
  }
  return plan_.goal;
}

Effort ControlRun::effort() const { return needlelab::effort(initial_inputs_, history_, plan_.goal[0]); }

bool ControlRun::computeModelJacobian(Eigen::Matrix3d& j, std::string& why) const {
  const NeedleModel& model = model_ ? *model_ : plant_;
  Workspace& ws = model_ ? model_ws_ : plant_ws_;
  const Inputs u = plant_state_.inputs;
  if (settings_.jacobian == JacobianSource::kModelExact) {
    // Equilibrium of the controller's model at the plant's configuration, then linearise.
    SimState s = plant_state_;
    const SolveReport r = model.solveAt(u, s, ws);
    if (!r.converged) {
      why = "model equilibrium failed: " + r.message;
      return false;
    }
    if (!model.tipJacobian(s, ws, j, settings_.fd_epsilon_mm)) {
      why = "model tangent not positive definite";
      return false;
    }
    return true;
  }
  // Central differences of the model around the current state, rest path frozen.
  const double eps = settings_.fd_epsilon_mm;
  for (int c = 0; c < 3; ++c) {
    TipState f[2];
    for (int side = 0; side < 2; ++side) {
      SimState s = plant_state_;
      Inputs up = u;
      up[c] += side == 0 ? eps : -eps;
      const SolveReport r = model.moveTo(up, s, ws, ContactUpdate::kFreeze);
      if (!r.converged) {
        why = "model probe failed: " + r.message;
        return false;
      }
      f[side] = model.tip(s);
    }
    j.col(c) = (f[0] - f[1]) / (2.0 * eps);
  }
  return true;
}

bool ControlRun::modelJacobian(Eigen::Matrix3d& j) const {
  std::string why;
  return computeModelJacobian(j, why);
}

void ControlRun::finish(StepRecord& r, StopReason why, std::string message) {
  r.stop = why;
  r.message = std::move(message);
  stop_ = why;
}

const StepRecord& ControlRun::step() {
  if (finished()) return history_.empty() ? idle_ : history_.back();
  StepRecord r;
  r.step = static_cast<int>(history_.size());
  r.y = plant_.tip(plant_state_);
  r.inputs = plant_state_.inputs;
  auto goalError = [this](const TipState& y) {
    return std::hypot(y[0] - plan_.goal[0], y[1] - plan_.goal[1]);
  };
  r.y_desired = desired(r.step);
  // Already there (e.g. a target at the skin): stop without moving.
  if (goalError(r.y) <= settings_.goal_tolerance_mm) {
    r.y_after = r.y;
    r.err_mm = goalError(r.y);
    finish(r, StopReason::kGoalReached);
    history_.push_back(r);
    return history_.back();
  }
  r.error = r.y - r.y_desired;

  // Jacobian: the data-driven estimate or the model's.
  if (settings_.jacobian == JacobianSource::kBroyden) {
    r.jacobian = broyden_;
  } else {
    std::string why;
    if (!computeModelJacobian(r.jacobian, why)) {
      r.y_after = r.y;
      r.err_mm = goalError(r.y);
      finish(r, StopReason::kSolverFailure, why);
      history_.push_back(r);
      return history_.back();
    }
  }

  // Resolved rate: Δx = −J⁻¹·Kp·(y − y_d), damped least squares past the condition bound.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r.jacobian, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sigma = svd.singularValues();
  r.condition = sigma[2] > 0.0 ? sigma[0] / sigma[2] : std::numeric_limits<double>::infinity();
  const Eigen::Vector3d v = settings_.kp.cwiseProduct(r.error);
  const Eigen::Vector3d utv = svd.matrixU().transpose() * v;
  const double lambda = r.condition > settings_.condition_bound ? sigma[0] / settings_.condition_bound : 0.0;
  r.damped = lambda > 0.0;
  Eigen::Vector3d coeff;
  for (int i = 0; i < 3; ++i) {
    const double denom = sigma[i] * sigma[i] + lambda * lambda;
    coeff[i] = denom > 0.0 ? sigma[i] / denom * utv[i] : 0.0;
  }
  r.dx_raw = -(svd.matrixV() * coeff);
  Eigen::Vector3d dx = r.dx_raw;

  // Regulation of the data-driven lateral step ("thresholding").
  if (settings_.jacobian == JacobianSource::kBroyden && settings_.regulate) {
    const double m = std::max(std::abs(dx[1]), std::abs(dx[2]));
    if (m > settings_.regulation_bound_mm) {
      dx.tail<2>() *= settings_.regulation_bound_mm / m;
      r.regulated = true;
    }
  }
  // Per-axis bounds: insertion step, lateral workspace.
  if (std::abs(dx[0]) > settings_.max_insertion_step_mm) {
    dx[0] = std::copysign(settings_.max_insertion_step_mm, dx[0]);
    r.insertion_clipped = true;
  }
  Inputs target = plant_state_.inputs + dx;
  for (int a = 1; a <= 2; ++a) {
    const double clamped =
        std::clamp(target[a], -settings_.lateral_limit_mm, settings_.lateral_limit_mm);
    if (clamped != target[a]) r.lateral_limited = true;
    target[a] = clamped;
  }
  r.dx_applied = target - plant_state_.inputs;

  // Apply to the plant and measure again.
  const Inputs before = plant_state_.inputs;
  const SolveReport rep = plant_.moveTo(target, plant_state_, plant_ws_);
  r.newton_iterations = rep.newton_iterations;
  r.inputs = plant_state_.inputs;
  r.y_after = plant_.tip(plant_state_);
  r.err_mm = goalError(r.y_after);
  const StretchSummary st = plant_.stretchSummary(plant_state_);
  r.min_stretch = st.min_stretch;
  if (!rep.converged) {
    finish(r, StopReason::kSolverFailure, "plant: " + rep.message);
    history_.push_back(r);
    return history_.back();
  }

  // Broyden update: J ← J + (Δy − J·Δx)·Δxᵀ/‖Δx‖².
  if (settings_.jacobian == JacobianSource::kBroyden) {
    const Eigen::Vector3d dxa = plant_state_.inputs - before;
    const double n2 = dxa.squaredNorm();
    if (std::sqrt(n2) > settings_.broyden_min_step_mm) {
      broyden_ += (r.y_after - r.y - broyden_ * dxa) * dxa.transpose() / n2;
    }
  }

  // Stopping: goal, safety, step limit.
  if (r.err_mm <= settings_.goal_tolerance_mm) {
    finish(r, StopReason::kGoalReached);
  } else if (st.min_stretch < settings_.safety_min_stretch) {
    finish(r, StopReason::kSafetyAbort,
           "tissue over-compressed: stretch " + std::to_string(st.min_stretch) + " at x = " +
               std::to_string(st.x_mm) + " mm");
  } else if (r.y_after[0] > plan_.goal[0] + settings_.max_overshoot_mm) {
    finish(r, StopReason::kSafetyAbort, "tip passed the goal depth by more than " +
                                            std::to_string(settings_.max_overshoot_mm) + " mm");
  } else if (r.step + 1 >= settings_.max_steps) {
    finish(r, StopReason::kStepLimit,
           "no success within " + std::to_string(settings_.max_steps) + " steps");
  }
  history_.push_back(r);
  return history_.back();
}

StopReason ControlRun::runToEnd() {
  while (!finished()) step();
  return stop_;
}

}  // namespace needlelab
