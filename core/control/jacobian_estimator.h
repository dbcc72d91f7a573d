#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "control/plant.h"
#include "control/task.h"

namespace needlelab {

struct HorizonPrediction;
struct TargetPlan;

/// Measures the plant's tip through the run's sensor; false when it saw nothing.
using MeasureTip = std::function<bool(TipState&)>;

/// Where a resolved-rate controller's Jacobian J = ∂y/∂u (outputs × inputs) comes from: an
/// estimate learned from data or a model of the needle. An estimator holds the controller's
/// memory (Broyden's J) and its scratch; reset() restores its initial state.
class JacobianEstimator {
 public:
  virtual ~JacobianEstimator() = default;

  /// The run (re)starts with the plant at its start configuration. Data-driven estimators
  /// may probe the plant (exploratory moves, measured through `measure`) and leave it where
  /// it started; if they moved it, `moved` is set so that the run restores the exact start.
  /// False with `why` on failure.
  virtual bool reset(Plant& plant, const MeasureTip& measure, bool& moved, std::string& why) = 0;

  /// The J for the step from the plant's current configuration. False with `why` if it
  /// cannot be had (a model that does not converge).
  virtual bool jacobian(const Plant& plant, Eigen::Matrix3d& j, std::string& why) = 0;

  /// After a move by dx (as applied) that changed the measurement by dy. Not called for a
  /// step without a measurement.
  virtual void update(const Eigen::Vector3d& dx, const Eigen::Vector3d& dy) {
    (void)dx;
    (void)dy;
  }

  /// With the bevel input (issue 28): the column ∂y/∂F of the bevel's fraction F, the change
  /// of the tip over the next step (an insertion of `insertion_mm`) when all its new contact
  /// points are placed turned rather than none. False with `why` if it cannot be had.
  virtual bool bevelColumn(const Plant& plant, double insertion_mm, Eigen::Vector3d& column,
                           std::string& why) {
    (void)plant;
    (void)insertion_mm;
    (void)why;
    column.setZero();
    return true;
  }
  /// After a step with the bevel input: the move dx, the fraction F it placed turned and the
  /// measured change dy (instead of update()).
  virtual void updateWithBevel(const Eigen::Vector3d& dx, double fraction, const Eigen::Vector3d& dy) {
    (void)fraction;
    update(dx, dy);
  }

  /// The data-driven estimate, for display; nullptr for model-based estimators.
  [[nodiscard]] virtual const Eigen::Matrix3d* estimate() const { return nullptr; }

  /// The controller model's minimum tissue stretch and its gradient at the configuration of
  /// the last jacobian() call, if this estimator has a model and was asked for it
  /// (needsStretchSensitivity); nullptr otherwise.
  [[nodiscard]] virtual const StretchSensitivity* stretch() const { return nullptr; }

  /// Predictive estimators: the run's plan and task (which they predict toward), given once
  /// before the first reset(); `plan` outlives the estimator.
  virtual void setPlan(const TargetPlan& plan, Task task) {
    (void)plan;
    (void)task;
  }
  /// Predictive estimators: the horizon predicted at the last jacobian() call; nullptr for
  /// the others.
  [[nodiscard]] virtual const HorizonPrediction* horizon() const { return nullptr; }
};

}  // namespace needlelab
