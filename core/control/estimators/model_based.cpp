#include "control/estimators/model_based.h"

namespace needlelab {

bool CentralDifferenceEstimator::jacobian(const Plant& plant, Eigen::Matrix3d& j,
                                          std::string& why) {
  // Central differences of the model around the plant's state, rest path frozen.
  const Inputs& u = plant.inputs();
  for (int c = 0; c < 3; ++c) {
    for (int side = 0; side < 2; ++side) {
      SimState& s = probe_[side];
      s = plant.state();
      Inputs up = u;
      up[c] += side == 0 ? eps_mm_ : -eps_mm_;
      const SolveReport r = model_.moveTo(up, s, ws_, ContactUpdate::kFreeze);
      if (!r.converged) {
        why = "model probe failed: " + r.message;
        return false;
      }
    }
    j.col(c) = (model_.tip(probe_[0]) - model_.tip(probe_[1])) / (2.0 * eps_mm_);
  }
  return true;
}

bool ExactJacobianEstimator::jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) {
  // Equilibrium of the controller's model at the plant's configuration, then linearise.
  SimState& s = probe_[0];
  s = plant.state();
  const SolveReport r = model_.solveAt(plant.inputs(), s, ws_);
  if (!r.converged) {
    why = "model equilibrium failed: " + r.message;
    return false;
  }
  if (!model_.tipJacobian(s, ws_, j, eps_mm_)) {
    why = "model tangent not positive definite";
    return false;
  }
  return true;
}

}  // namespace needlelab
