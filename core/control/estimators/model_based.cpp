#include "control/estimators/model_based.h"

namespace needlelab {

bool centralTipColumn(const NeedleModel& model, const SimState& at, int c, double eps_mm,
                      Workspace& ws, SimState (&probe)[2], Eigen::Vector3d& column, std::string& why) {
  for (int side = 0; side < 2; ++side) {
    SimState& s = probe[side];
    s = at;
    Inputs up = at.inputs;
    up[c] += side == 0 ? eps_mm : -eps_mm;
    const SolveReport r = model.moveTo(up, s, ws, ContactUpdate::kFreeze);
    if (!r.converged) {
      why = "model probe failed: " + r.message;
      return false;
    }
  }
  column = (model.tip(probe[0]) - model.tip(probe[1])) / (2.0 * eps_mm);
  return true;
}

namespace {
/// The model's equilibrium at `at`'s configuration (inputs, needle, rest path), into `out`.
bool modelEquilibrium(const NeedleModel& model, const SimState& at, Workspace& ws, SimState& out,
                      std::string& why) {
  out = at;
  const SolveReport r = model.solveAt(at.inputs, out, ws);
  if (!r.converged) why = "model equilibrium failed: " + r.message;
  return r.converged;
}
}  // namespace

bool exactTipJacobian(const NeedleModel& model, const SimState& at, double eps_mm, Workspace& ws,
                      SimState& probe, Eigen::Matrix3d& j, StretchSensitivity* stretch,
                      std::string& why) {
  if (!modelEquilibrium(model, at, ws, probe, why)) return false;
  if (!model.tipJacobian(probe, ws, j, eps_mm, stretch)) {
    why = "model tangent not positive definite";
    return false;
  }
  return true;
}

void ModelBasedEstimator::sensedStretch(const Plant& plant) {
  // λ_min is geometric (1 − |v − r|/t_ref): from the needle's shape as the plant has it; the
  // model supplies only its change with the inputs.
  const StretchSummary now = model_.stretchSummary(plant.state());
  stretch_.min_stretch = now.min_stretch;
  stretch_.x_mm = now.x_mm;
}

bool ModelBasedEstimator::bevelColumn(const Plant& plant, double insertion_mm,
                                      Eigen::Vector3d& column, std::string& why) {
  // The next step predicted twice, the tissue's memory tracked: every new point turned, none.
  TipState tips[2];
  for (int side = 0; side < 2; ++side) {
    SimState& s = probe_[side];
    s = plant.state();
    s.bevel.turned_fraction = side == 0 ? 1.0 : 0.0;
    s.bevel.diffusion_error = 0.0;
    Inputs up = plant.inputs();
    up[0] += insertion_mm;
    const SolveReport r = model_.moveTo(up, s, ws_, ContactUpdate::kTrack);
    if (!r.converged) {
      why = "model bevel probe failed: " + r.message;
      return false;
    }
    tips[side] = model_.tip(s);
  }
  column = tips[0] - tips[1];
  return true;
}

bool CentralDifferenceEstimator::jacobian(const Plant& plant, Eigen::Matrix3d& j,
                                          std::string& why) {
  // Central differences of the model around its own equilibrium at the plant's configuration,
  // rest path frozen. From there each probe is one small move (one Newton iteration, mostly);
  // from the plant's state each would first have to move the needle to the model's moduli.
  // (solver.probes_from_plant_state: from the plant's state itself.)
  const Inputs& u = plant.inputs();
  if (model_.scene().solver.probes_from_plant_state) {
    equilibrium_ = plant.state();
  } else if (!modelEquilibrium(model_, plant.state(), ws_, equilibrium_, why)) {
    return false;
  }
  double lambda[2] = {1.0, 1.0};
  for (int c = 0; c < 3; ++c) {
    if (!inputs_[c]) {
      j.col(c).setZero();
      stretch_.gradient[c] = 0.0;
      continue;
    }
    Eigen::Vector3d column;
    if (!centralTipColumn(model_, equilibrium_, c, eps_mm_, ws_, probe_, column, why)) return false;
    j.col(c) = column;
    if (want_stretch_) {
      for (int side = 0; side < 2; ++side) lambda[side] = model_.stretchSummary(probe_[side]).min_stretch;
      stretch_.gradient[c] = (lambda[0] - lambda[1]) / (2.0 * eps_mm_);
    }
  }
  if (want_stretch_ && inputs_[0]) {
    // The insertion column over the wide secant of NeedleModel::kStretchSecantMm: λ_min is
    // a minimum over quadrature points, rough at the scale of ε (see tipJacobian).
    const double h = NeedleModel::kStretchSecantMm;
    for (int side = 0; side < 2; ++side) {
      SimState& s = probe_[side];
      s = equilibrium_;
      Inputs up = u;
      up[0] += side == 0 ? h : -h;
      const SolveReport r = model_.moveTo(up, s, ws_, ContactUpdate::kFreeze);
      if (!r.converged) {
        why = "model stretch probe failed: " + r.message;
        return false;
      }
      lambda[side] = model_.stretchSummary(s).min_stretch;
    }
    stretch_.gradient[0] = (lambda[0] - lambda[1]) / (2.0 * h);
  }
  if (want_stretch_) sensedStretch(plant);
  return true;
}

bool ExactJacobianEstimator::jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) {
  // Equilibrium of the controller's model at the plant's configuration, then linearise.
  if (!exactTipJacobian(model_, plant.state(), eps_mm_, ws_, probe_[0], j,
                        want_stretch_ ? &stretch_ : nullptr, why)) {
    return false;
  }
  if (want_stretch_) sensedStretch(plant);
  return true;
}

}  // namespace needlelab
