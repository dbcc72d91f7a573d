#include "sim/bevel_rotation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace needlelab {

std::string bevelFlipsProblem(const std::vector<double>& depths_mm) {
  for (std::size_t i = 0; i < depths_mm.size(); ++i) {
    const double d = depths_mm[i];
    std::ostringstream m;
    m.precision(12);
    if (!std::isfinite(d) || d < 0.0) {
      m << "flip depth " << d << " mm must be a finite depth >= 0";
      return m.str();
    }
    if (i > 0 && d < depths_mm[i - 1]) {
      m << "flip depths must ascend (" << d << " mm after " << depths_mm[i - 1] << " mm)";
      return m.str();
    }
  }
  return {};
}

std::string bevelDutyProblem(double fraction) {
  if (std::isfinite(fraction) && fraction >= 0.0 && fraction <= 1.0) return {};
  std::ostringstream m;
  m.precision(12);
  m << fraction << " must lie in [0, 1] (the fraction of contact points placed turned)";
  return m.str();
}

BevelRotation bevelProgram(std::vector<double> flip_depths_mm, double duty) {
  BevelRotation b;
  b.pending_flips_mm = std::move(flip_depths_mm);
  b.turned_fraction = duty;
  b.flip_x_mm.reserve(b.pending_flips_mm.size());
  return b;
}

void setBevelOrientation(BevelRotation& bevel, int orientation, double x_tip_mm) {
  if (orientation == bevel.orientation) return;
  bevel.orientation = orientation;
  ++bevel.flips;
  bevel.flip_x_mm.push_back(x_tip_mm);
}

void applyDueFlips(BevelRotation& bevel, double x_tip_mm, double tol_mm) {
  std::size_t due = 0;
  while (due < bevel.pending_flips_mm.size() && bevel.pending_flips_mm[due] <= x_tip_mm + tol_mm) {
    bevel.held = -bevel.held;
    setBevelOrientation(bevel, -bevel.orientation, x_tip_mm);
    ++due;
  }
  if (due > 0) {
    bevel.pending_flips_mm.erase(bevel.pending_flips_mm.begin(),
                                 bevel.pending_flips_mm.begin() + static_cast<std::ptrdiff_t>(due));
  }
}

double placeWithBevel(BevelRotation& bevel, double offset_mm, double x_tip_mm) {
  // Error diffusion: this point is turned when the share owed so far reaches one half.
  int orientation = bevel.held;
  if (bevel.turned_fraction > 0.0 || bevel.diffusion_error != 0.0) {
    const double owed = bevel.turned_fraction + bevel.diffusion_error;
    const bool turned = owed >= 0.5;
    bevel.diffusion_error = owed - (turned ? 1.0 : 0.0);
    if (turned) orientation = -bevel.held;
  }
  setBevelOrientation(bevel, orientation, x_tip_mm);
  return orientation == 1 ? offset_mm : -offset_mm;
}

}  // namespace needlelab
