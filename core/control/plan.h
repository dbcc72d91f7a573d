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
/// that insertion follows. Entering through a template hole (EntryMode::kHole), the entry is
/// the centre of the hole nearest to that free entry, and the straight insertion from it
/// misses the target by straight_error_mm; the desired path then starts on the hole's
/// straight insertion and blends into the free one (plannedOffsetMm), reaching the target.
struct TargetPlan {
  Target target;
  EntryMode entry = EntryMode::kFree;
  /// Where base and template start, mm: the free entry y_goal − δ(x_goal), or the centre
  /// of the hole nearest to it.
  double y_entry_mm = 0.0;
  TemplateHole hole;  ///< The template hole of y_entry_mm (offset 0 through a hole).
  /// y_goal minus the tip of the straight insertion from y_entry_mm at x_goal, mm: 0 for a
  /// free entry, the free entry minus the hole's centre (|·| ≤ pitch/2) through a hole.
  double straight_error_mm = 0.0;
  double deflection_mm = 0.0;     ///< δ(x_goal), the nominal forward deflection.
  TipState goal = TipState::Zero();  ///< (x_goal, y_goal, k_goal), k_goal the nominal slope.
  /// The desired tip every `spacing` mm (first at spacing): the nominal insertion from the
  /// entry plus plannedOffsetMm (none for a free entry).
  std::vector<TipState> waypoints;

  bool operator==(const TargetPlan&) const = default;
};

/// Plans a target by straight insertions of the nominal model (translation invariance makes
/// one insertion from y = 0 enough). Throws std::runtime_error if an insertion fails or
/// std::invalid_argument if the target is outside the tissue.
/// `entry` chooses the entry (the phantom's planning.entry); the hole is that of the scene's
/// template (hole_pitch_mm, reference_row_y_mm).
[[nodiscard]] TargetPlan planTarget(const NeedleModel& nominal, const Target& target,
                                    double waypoint_spacing_mm = 1.0,
                                    EntryMode entry = EntryMode::kFree);

/// The desired path's lateral correction at depth x, mm, added to the straight insertion from
/// the entry: e·s(x/x_goal), s(u) = 3u² − 2u³ (u clamped to [0, 1]), e the straight-insertion
/// error. It is 0 with zero slope at the skin (the path starts where the needle stands,
/// with its slope) and e with zero slope at the target (it arrives on the free plan's path,
/// with the nominal slope k_goal of the goal). slope_out (optional) gets its d/dx.
[[nodiscard]] double plannedOffsetMm(double x_mm, double x_goal_mm, double error_mm,
                                     double* slope_out = nullptr);

/// The desired output of step n (MODEL.md §8): waypoint n for path following while there are
/// waypoints, the goal otherwise and for point stabilisation.
[[nodiscard]] TipState desiredTip(const TargetPlan& plan, bool path_following, int n);

/// The planned tip path as points (x, y) mm: the entry at the skin, the waypoints, the goal.
[[nodiscard]] std::vector<std::array<double, 2>> plannedTipPath(const TargetPlan& plan);

/// A target's entry, template hole and warnings (organs at risk, biopsy organ).
struct TargetCheck {
  double y_entry_mm = 0.0;
  TemplateHole hole;
  double straight_error_mm = 0.0;  ///< As TargetPlan's (the phantom's planning.entry).
  std::vector<TargetWarning> warnings;  ///< In people's words: warningText.

  bool operator==(const TargetCheck&) const = default;
};

/// Every target's check from one nominal straight insertion (translation invariance: the
/// planned path of a target is that insertion's tip path shifted by its entry offset), with
/// tip positions every `spacing_mm`, entering as the phantom's planning.entry says (the path
/// checked is then the desired path of TargetPlan). Targets outside the tissue are left out, and so
/// are those beyond a depth where the insertion failed (the shallower ones keep their checks).
[[nodiscard]] std::map<int, TargetCheck> checkTargets(const Phantom& phantom, const NeedleModel& nominal,
                                                      double margin_mm, double spacing_mm = 1.0);

}  // namespace needlelab
