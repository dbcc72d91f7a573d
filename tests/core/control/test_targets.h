#pragma once

#include "phantom/phantom.h"

namespace needlelab::testing {

/// A target at (depth, y) mm.
inline Target target(int id, double depth_mm, double y_mm) {
  Target t;
  t.id = id;
  t.depth_mm = depth_mm;
  t.y_mm = y_mm;
  return t;
}

}  // namespace needlelab::testing
