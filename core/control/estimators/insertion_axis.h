#pragma once

#include "control/jacobian_estimator.h"

namespace needlelab {

/// The `none` controller's Jacobian: the insertion axis only (x_tip moves with x_base; the
/// lateral response is not modelled). It steers nothing; a filter predicts with it.
class InsertionAxisEstimator final : public JacobianEstimator {
 public:
  bool reset(Plant&, const MeasureTip&, bool&, std::string&) override { return true; }
  bool jacobian(const Plant&, Eigen::Matrix3d& j, std::string&) override {
    j.setZero();
    j(0, 0) = 1.0;
    return true;
  }
};

}  // namespace needlelab
