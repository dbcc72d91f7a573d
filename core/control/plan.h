#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "phantom/phantom.h"
#include "phantom/plan_safety.h"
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

/// The planned tip path as points (x, y) mm: the entry at the skin, the waypoints, the goal.
[[nodiscard]] std::vector<std::array<double, 2>> plannedTipPath(const TargetPlan& plan);

/// A target's entry, template hole and warnings (organs at risk, biopsy organ).
struct TargetCheck {
  double y_entry_mm = 0.0;
  TemplateHole hole;
  std::vector<std::string> warnings;

  bool operator==(const TargetCheck&) const = default;
};

/// Every target's check from one nominal straight insertion (translation invariance: the
/// planned path of a target is that insertion's tip path shifted by its entry offset), with
/// tip positions every `spacing_mm`. Targets outside the tissue are left out, and so are
/// those beyond a depth where the insertion failed (the shallower ones keep their checks).
[[nodiscard]] std::map<int, TargetCheck> checkTargets(const Phantom& phantom, const NeedleModel& nominal,
                                                      double margin_mm, double spacing_mm = 1.0);

}  // namespace needlelab
