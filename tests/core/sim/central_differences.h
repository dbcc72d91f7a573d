#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "sim/needle_model.h"

namespace needlelab::testing {

/// The reference the exact Jacobians are checked against: central differences of the tip
/// with the rest path frozen (a supported layer's tissue still free to follow), as the
/// controllers take them.
inline Eigen::Matrix3d centralDifferences(const NeedleModel& model, const SimState& s, Workspace& ws,
                                          double eps) {
  Eigen::Matrix3d j;
  for (int c = 0; c < 3; ++c) {
    SimState p = s, m = s;
    Inputs up = s.inputs, um = s.inputs;
    up[c] += eps;
    um[c] -= eps;
    EXPECT_TRUE(model.moveTo(up, p, ws, ContactUpdate::kFreeze).converged);
    EXPECT_TRUE(model.moveTo(um, m, ws, ContactUpdate::kFreeze).converged);
    j.col(c) = (model.tip(p) - model.tip(m)) / (2.0 * eps);
  }
  return j;
}

}  // namespace needlelab::testing
