#include "control/estimators/predictive.h"

#include <algorithm>
#include <cmath>

#include "control/plan.h"
#include "sim/insertion.h"

namespace needlelab {

int PredictiveEstimator::horizonSteps(const ControllerSettings& s) {
  // A hair of tolerance so that 10 mm of 1 mm steps is 10 steps, not 11.
  const double steps = std::ceil(s.horizon_mm / s.max_insertion_step_mm - 1e-9);
  return std::clamp(static_cast<int>(steps), 1, kMaxHorizonSteps);
}

PredictiveEstimator::PredictiveEstimator(const ControllerSettings& s, const Scene& nominal)
    : ModelBasedEstimator(s, nominal),
      steps_(horizonSteps(s)),
      step_mm_(s.max_insertion_step_mm),
      bevel_input_(selectsBevel(s.inputs)) {
  h_.steps = steps_;
}

void PredictiveEstimator::setPlan(const TargetPlan& plan, Task task) {
  h_.plan = &plan;
  h_.task = task;
  h_.goal_base_x_mm = plan.goal[0] - model_.lengthMm();
  // The model's straight insertion from the skin to the target's depth (and a little past,
  // for targets the tip overshoots), once per run.
  const double last = std::min(plan.goal[0] + 5.0, model_.lengthMm() - 1.0);
  std::vector<double> depths;
  for (double d = kProfileSpacingMm; d <= last + 1e-9; d += kProfileSpacingMm) depths.push_back(d);
  profile_.assign(1, Eigen::Vector2d::Zero());
  if (depths.empty()) return;
  Workspace ws = model_.makeWorkspace();
  const InsertionTrace t = traceStraightInsertion(model_, depths, 0.0, ws);
  for (const TipState& y : t.tips) profile_.emplace_back(y[1], y[2]);
}

Eigen::Vector2d PredictiveEstimator::straightAt(double depth_mm) const {
  const double u = std::max(0.0, depth_mm) / kProfileSpacingMm;
  const std::size_t i = static_cast<std::size_t>(u);
  if (i + 1 >= profile_.size()) return profile_.back();
  const double w = u - static_cast<double>(i);
  return (1.0 - w) * profile_[i] + w * profile_[i + 1];
}

bool PredictiveEstimator::jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) {
  // The target's depth now: a tissue pushed deeper carries its target with it, and the
  // nominal rollout inserts towards where it is (ControlRun gives the law the moved plan).
  if (h_.plan && plant.state().motion.active()) {
    const std::array<double, 2> g = plant.model().movedPoint(plant.state(), h_.plan->goal[0], h_.plan->goal[1]);
    h_.goal_base_x_mm = g[0] - model_.lengthMm();
  }
  // 1. The model's equilibrium at the plant's configuration, linearised.
  SimState& s = probe_[0];
  s = plant.state();
  const SolveReport r = model_.solveAt(plant.inputs(), s, ws_);
  if (!r.converged) {
    why = "model equilibrium failed: " + r.message;
    return false;
  }
  if (!model_.tipJacobian(s, ws_, h_.jacobian[0], eps_mm_, want_stretch_ ? &stretch_ : nullptr)) {
    why = "model tangent not positive definite";
    return false;
  }
  j = h_.jacobian[0];
  for (int c = 0; c < 3; ++c) {
    if (!inputs_[c]) j.col(c).setZero();
  }
  if (want_stretch_) {
    h_.stretch[0] = stretch_;
    sensedStretch(plant);
  }
  h_.tip[0] = model_.tip(s);

  // 2–3. The nominal rollout, tissue memory tracked, linearised at every step. With the bevel
  // as an input the nominal plan turns nothing (F = 0): the law's bevel column is the
  // difference a turned step makes against that.
  if (bevel_input_) {
    s.bevel.turned_fraction = 0.0;
    s.bevel.diffusion_error = 0.0;
  }
  h_.terminal = steps_;
  bool terminal_found = false;
  for (int k = 0; k < steps_; ++k) {
    const double d = inputs_[0] ? std::clamp(h_.goal_base_x_mm - s.inputs[0], -step_mm_, step_mm_) : 0.0;
    h_.insertion[static_cast<std::size_t>(k)] = d;
    const std::size_t next = static_cast<std::size_t>(k) + 1;
    if (d != 0.0) {
      Inputs u = s.inputs;
      u[0] += d;
      const SolveReport m = model_.moveTo(u, s, ws_);
      if (!m.converged) {
        why = "model prediction failed: " + m.message;
        return false;
      }
      const bool need_j = next < static_cast<std::size_t>(steps_);
      if ((need_j || want_stretch_) &&
          !model_.tipJacobian(s, ws_, need_j ? h_.jacobian[next] : probe_jacobian_, eps_mm_,
                              want_stretch_ ? &h_.stretch[next] : nullptr)) {
        why = "model tangent not positive definite along the prediction";
        return false;
      }
    } else {
      // Nothing moves: the state, and so its linearisation, stays.
      if (next < static_cast<std::size_t>(steps_)) h_.jacobian[next] = h_.jacobian[next - 1];
      h_.stretch[next] = h_.stretch[next - 1];
    }
    h_.tip[next] = model_.tip(s);
    if (!terminal_found && std::abs(h_.goal_base_x_mm - s.inputs[0]) <= 1e-9) {
      h_.terminal = k + 1;
      terminal_found = true;
    }
  }

  // The terminal prediction's tail: from the terminal tip to the target's depth, the bend
  // that the model's own straight insertion makes beyond its tangent over that depth.
  const TipState& end = h_.tip[static_cast<std::size_t>(h_.terminal)];
  const double x_goal = h_.plan ? h_.plan->goal[0] : end[0];
  h_.tail_length_mm = std::max(0.0, x_goal - end[0]);
  const Eigen::Vector2d from = straightAt(end[0]);
  const Eigen::Vector2d to = straightAt(end[0] + h_.tail_length_mm);
  h_.tail_bend_mm = to[0] - from[0] - from[1] * h_.tail_length_mm;
  h_.tail_bend_slope = to[1] - from[1];
  return true;
}

}  // namespace needlelab
