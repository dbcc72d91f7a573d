#include "control/plan.h"

#include <cmath>
#include <stdexcept>

#include "sim/insertion.h"

namespace needlelab {

TargetPlan planTarget(const NeedleModel& nominal, const Target& target,
                      double waypoint_spacing_mm) {
  const TissueParams& tissue = nominal.scene().tissue;
  if (!std::isfinite(target.depth_mm) || tissue.layerAt(target.depth_mm) < 0) {
    throw std::invalid_argument("target " + std::to_string(target.id) + " at depth " +
                                std::to_string(target.depth_mm) + " mm is outside the tissue");
  }
  if (!(waypoint_spacing_mm > 0.0)) throw std::invalid_argument("waypoint spacing must be > 0");
  // Depths of the waypoints, then the target itself.
  std::vector<double> depths;
  for (double x = waypoint_spacing_mm; x < target.depth_mm - 1e-9; x += waypoint_spacing_mm) {
    depths.push_back(x);
  }
  depths.push_back(target.depth_mm);
  Workspace ws = nominal.makeWorkspace();
  const InsertionTrace trace = traceStraightInsertion(nominal, depths, 0.0, ws);
  if (!trace.report.converged) {
    throw std::runtime_error("planning target " + std::to_string(target.id) +
                             ": nominal insertion failed: " + trace.report.message);
  }
  TargetPlan plan;
  plan.target = target;
  plan.deflection_mm = trace.tips.back()[1];
  plan.y_entry_mm = target.y_mm - plan.deflection_mm;
  plan.goal = TipState(target.depth_mm, target.y_mm, trace.tips.back()[2]);
  for (std::size_t i = 0; i + 1 < trace.tips.size(); ++i) {
    TipState w = trace.tips[i];
    w[1] += plan.y_entry_mm;
    plan.waypoints.push_back(w);
  }
  return plan;
}

}  // namespace needlelab
