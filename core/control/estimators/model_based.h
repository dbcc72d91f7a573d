#pragma once

#include "control/jacobian_estimator.h"
#include "control/settings.h"

namespace needlelab {

/// The central difference of the tip over ±eps_mm of input c at `at`, rest path frozen (the
/// mechanics-based controllers' column), into `column`; the two probes' states stay in `probe`
/// (the stretch gradient reads them). False with `why` if a probe does not converge. Shared by
/// the estimators and the Python module's Model.tip_jacobian.
bool centralTipColumn(const NeedleModel& model, const SimState& at, int c, double eps_mm,
                      Workspace& ws, SimState (&probe)[2], Eigen::Vector3d& column, std::string& why);
/// The model's equilibrium at `at`'s inputs (into `probe`), then its exact tip Jacobian
/// (NeedleModel::tipJacobian, with the stretch's when `stretch` is given). False with `why`.
bool exactTipJacobian(const NeedleModel& model, const SimState& at, double eps_mm, Workspace& ws,
                      SimState& probe, Eigen::Matrix3d& j, StretchSensitivity* stretch,
                      std::string& why);

/// The mechanics-based controller's own model of the needle (MODEL.md §7): the nominal
/// scene with every layer's μ scaled by model_modulus_scale, evaluated at the plant's
/// current configuration (inputs, needle shape and tissue rest path as tracked), so that its
/// J differs from the plant's by the model error alone.
class ModelBasedEstimator : public JacobianEstimator {
 public:
  ModelBasedEstimator(const ControllerSettings& s, const Scene& nominal)
      : model_(withScaledModuli(nominal, s.model_modulus_scale)),
        ws_(model_.makeWorkspace()),
        eps_mm_(s.fd_epsilon_mm),
        want_stretch_(needsStretchSensitivity(s)) {
    std::string why;
    inputs_ = parseInputSelection(s.inputs, why).value_or(AxisMask{true, true, true});
  }

  bool reset(Plant& plant, const MeasureTip&, bool&, std::string&) override {
    // Scratch states that hold the plant's whole rest path without reallocating.
    const std::size_t capacity = plant.state().rest_path.capacity();
    for (SimState* s : {&probe_[0], &probe_[1], &equilibrium_}) {
      s->dofs.resize(model_.dofCount());
      s->rest_path.reserve(capacity);
      s->bevel.flip_x_mm.reserve(plant.state().bevel.flip_x_mm.capacity());
    }
    return true;
  }
  [[nodiscard]] const NeedleModel& model() const { return model_; }
  /// The model moved on by the step twice from the plant's configuration, tissue tracked:
  /// all new contact points turned, then none; the column is the difference of the tips.
  bool bevelColumn(const Plant& plant, double insertion_mm, Eigen::Vector3d& column,
                   std::string& why) override;
  [[nodiscard]] const StretchSensitivity* stretch() const override {
    return want_stretch_ ? &stretch_ : nullptr;
  }

 protected:
  /// The stretch now from the plant's needle shape (the configuration this estimator
  /// already evaluates its model at), keeping the model's gradient.
  void sensedStretch(const Plant& plant);

  NeedleModel model_;
  Workspace ws_;
  double eps_mm_;
  bool want_stretch_;
  AxisMask inputs_{true, true, true};  ///< Columns of J the law uses; the others are left 0.
  StretchSensitivity stretch_;
  SimState probe_[2];  ///< Copies of the plant's state for the model to move.
  SimState equilibrium_;  ///< The model's own equilibrium at the plant's configuration.
};

/// J by central differences of the model, J_ij = (f_i(u + ε e_j) − f_i(u − ε e_j)) / 2ε, at
/// the plant's configuration with the rest path frozen: each probe solved from the model's own
/// equilibrium there (the same equilibria as from the plant's state, to the solver's
/// tolerance, in about half the Newton iterations); the stretch
/// gradient ∂λ_min/∂u_j by the same differences (the insertion column over ±kStretchSecantMm).
class CentralDifferenceEstimator final : public ModelBasedEstimator {
 public:
  using ModelBasedEstimator::ModelBasedEstimator;
  bool jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) override;
};

/// J by linearising the model's equilibrium at the plant's configuration
/// (NeedleModel::tipJacobian, insertion derivative over ±ε like central differences), and
/// the stretch sensitivity from the same factorisation.
class ExactJacobianEstimator final : public ModelBasedEstimator {
 public:
  using ModelBasedEstimator::ModelBasedEstimator;
  bool jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) override;
};

}  // namespace needlelab
