#pragma once

#include <vector>

#include "phantom/phantom.h"
#include "sim/needle_model.h"

namespace needlelab {

/// The nominal plan of one target (MODEL.md §8): where to enter so that a straight,
/// unmanipulated insertion under the nominal phantom reaches the target, and the tip path
/// that insertion follows.
struct TargetPlan {
  Target target;
  double y_entry_mm = 0.0;        ///< y_goal − δ(x_goal).
  double deflection_mm = 0.0;     ///< δ(x_goal), the nominal forward deflection.
  TipState goal = TipState::Zero();  ///< (x_goal, y_goal, k_goal), k_goal the nominal slope.
  std::vector<TipState> waypoints;   ///< Nominal tip every `spacing` mm (first at spacing).

  bool operator==(const TargetPlan&) const = default;
};

/// Plans a target by straight insertions of the nominal model (translation invariance makes
/// one insertion from y = 0 enough). Throws std::runtime_error if an insertion fails or
/// std::invalid_argument if the target is outside the tissue.
[[nodiscard]] TargetPlan planTarget(const NeedleModel& nominal, const Target& target,
                                    double waypoint_spacing_mm = 1.0);

}  // namespace needlelab
