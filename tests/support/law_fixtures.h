#pragma once

// Shared by the law's tests: settings without bounds in the way, and a well-conditioned
// Jacobian shaped like the needle's (insertion moves x; base and template move y and slope).

#include <Eigen/Core>

#include "control/settings.h"

namespace needlelab::testing {

inline ControllerSettings unbounded() {
  ControllerSettings s;
  s.regulate = false;
  s.max_insertion_step_mm = 20.0;
  s.lateral_limit_mm = 500.0;
  return s;
}

inline Eigen::Matrix3d wellConditioned() {
  Eigen::Matrix3d j;
  j << 1.0, 0.0, 0.0,  //
      -0.03, -0.45, 1.3,  //
      -0.001, -0.012, 0.011;
  return j;
}

}  // namespace needlelab::testing
