#pragma once

#include <string>
#include <vector>

namespace needlelab {

/// The bevel's rotation about the needle's axis (issue 28; MODEL.md §5: a 180° turn flips
/// the sign of b). In the plane a rotation is a flip of the side the bevel faces: +1 as the
/// phantom gives b, −1 turned by 180°. Each new contact point is placed with the orientation
/// the bevel has at that moment, r = w·y_tip + (1 − w)·r_last + orientation·b; points
/// already placed keep theirs (the tissue remembers the cut).
///
/// Part of SimState. Two ways to turn the bevel, which combine:
/// - flips scheduled at tip depths (`pending_flips_mm`, ascending): the bevel turns once the
///   tip has reached each depth, before a contact point there is placed;
/// - a duty fraction F ∈ [0, 1] (`turned_fraction`): of the points placed from now on, a
///   fraction F is placed turned against the held orientation, spread evenly by error
///   diffusion (F = 0.5 alternates, F = 0 never turns, F = 1 always).
/// The defaults (orientation +1, no schedule, F = 0) place every point as before rotation
/// existed, bit for bit.
struct BevelRotation {
  int held = 1;         ///< The orientation the bevel is held at (scheduled flips toggle it).
  int orientation = 1;  ///< The bevel's orientation now (of the newest point, or after a flip).
  double turned_fraction = 0.0;  ///< F: share of new points placed opposite to `held`.
  double diffusion_error = 0.0;  ///< Error diffusion's carry, in [−0.5, 0.5).
  int flips = 0;                 ///< Orientation changes so far.
  std::vector<double> pending_flips_mm;  ///< Scheduled flip depths not reached yet (ascending).
  std::vector<double> flip_x_mm;         ///< Tip x at each flip so far (for display).

  bool operator==(const BevelRotation&) const = default;
};

/// Why `depths_mm` cannot be a flip schedule (empty if it can): finite, >= 0, ascending.
[[nodiscard]] std::string bevelFlipsProblem(const std::vector<double>& depths_mm);
/// Why `fraction` cannot be a duty fraction (empty if it can): a number in [0, 1].
[[nodiscard]] std::string bevelDutyProblem(double fraction);

/// A straight insertion's rotation program: the bevel turns at these tip depths, and a
/// fraction `duty` of the points is placed turned.
[[nodiscard]] BevelRotation bevelProgram(std::vector<double> flip_depths_mm, double duty);

/// Turns the bevel to `orientation` with the tip at x (a flip is counted if it changes).
void setBevelOrientation(BevelRotation& bevel, int orientation, double x_tip_mm);

/// Applies every scheduled flip at a depth the tip has reached (x_tip + tol).
void applyDueFlips(BevelRotation& bevel, double x_tip_mm, double tol_mm);

/// The signed offset orientation·b for a contact point placed now with the tip at x: decides,
/// by error diffusion of `turned_fraction`, whether this point is placed turned, and turns
/// the bevel accordingly. Returns offset_mm itself (bit for bit) when nothing is turned.
[[nodiscard]] double placeWithBevel(BevelRotation& bevel, double offset_mm, double x_tip_mm);

}  // namespace needlelab
