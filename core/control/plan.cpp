#include "control/plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/insertion.h"

namespace needlelab {

namespace {

/// The entry of a target whose free entry is y_free_mm: (y_entry, hole, straight error).
struct Entry {
  double y_mm;
  TemplateHole hole;
  double straight_error_mm;
};
Entry chooseEntry(const TemplateParams& t, double y_free_mm, EntryMode mode) {
  const TemplateHole nearest = templateHole(t, y_free_mm);
  if (mode == EntryMode::kFree) return {y_free_mm, nearest, 0.0};
  const double centre = templateHoleCentreMm(t, nearest.row);
  return {centre, TemplateHole{nearest.row, 0.0}, y_free_mm - centre};
}

}  // namespace

double plannedOffsetMm(double x_mm, double x_goal_mm, double error_mm, double* slope_out) {
  const double u = x_goal_mm > 0.0 ? std::clamp(x_mm / x_goal_mm, 0.0, 1.0) : 1.0;
  if (slope_out) {
    *slope_out = x_goal_mm > 0.0 && x_mm > 0.0 && x_mm < x_goal_mm
                     ? error_mm * 6.0 * u * (1.0 - u) / x_goal_mm
                     : 0.0;
  }
  return error_mm * u * u * (3.0 - 2.0 * u);
}

TargetPlan planTarget(const NeedleModel& nominal, const Target& target, double waypoint_spacing_mm,
                      EntryMode entry) {
  // Plans are made on the tissue as planned: a moving tissue's plan is the still one's.
  if (!nominal.scene().motion.empty()) {
    return planTarget(NeedleModel(withoutMotion(nominal.scene())), target, waypoint_spacing_mm, entry);
  }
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
  plan.entry = entry;
  plan.deflection_mm = trace.tips.back()[1];
  const Entry e =
      chooseEntry(nominal.scene().needle_template, target.y_mm - plan.deflection_mm, entry);
  plan.y_entry_mm = e.y_mm;
  plan.hole = e.hole;
  plan.straight_error_mm = e.straight_error_mm;  // exactly 0 for a free entry
  plan.goal = TipState(target.depth_mm, target.y_mm, trace.tips.back()[2]);
  // The waypoints: the straight insertion from the entry, blended into the free plan's path.
  for (std::size_t i = 0; i + 1 < trace.tips.size(); ++i) {
    TipState w = trace.tips[i];
    double slope = 0.0;
    w[1] +=
        plan.y_entry_mm + plannedOffsetMm(w[0], target.depth_mm, plan.straight_error_mm, &slope);
    w[2] += slope;
    plan.waypoints.push_back(w);
  }
  return plan;
}

std::vector<std::array<double, 2>> plannedTipPath(const TargetPlan& plan) {
  std::vector<std::array<double, 2>> path = {{0.0, plan.y_entry_mm}};
  for (const TipState& w : plan.waypoints) path.push_back({w[0], w[1]});
  path.push_back({plan.goal[0], plan.goal[1]});
  return path;
}

std::map<int, TargetCheck> checkTargets(const Phantom& phantom, const NeedleModel& nominal,
                                        double margin_mm, double spacing_mm) {
  if (!nominal.scene().motion.empty()) {
    return checkTargets(phantom, NeedleModel(withoutMotion(nominal.scene())), margin_mm, spacing_mm);
  }
  const TissueParams& tissue = nominal.scene().tissue;
  std::vector<const Target*> inside;
  double deepest = 0.0;
  for (const Target& t : phantom.targets) {
    if (!std::isfinite(t.depth_mm) || tissue.layerAt(t.depth_mm) < 0) continue;
    inside.push_back(&t);
    deepest = std::max(deepest, t.depth_mm);
  }
  std::map<int, TargetCheck> out;
  if (inside.empty()) return out;
  // One insertion stopping on a grid and at every target; a target's path is the grid points
  // before it and the target (not the other targets' depths: the work stays linear in them).
  std::vector<double> depths;
  for (double x = spacing_mm; x < deepest - 1e-9; x += spacing_mm) depths.push_back(x);
  const std::size_t grid = depths.size();
  for (const Target* t : inside) depths.push_back(t->depth_mm);
  std::sort(depths.begin(), depths.end());
  depths.erase(std::unique(depths.begin(), depths.end()), depths.end());
  Workspace ws = nominal.makeWorkspace();
  const InsertionTrace trace = traceStraightInsertion(nominal, depths, 0.0, ws);
  // δ at the grid depths, in order (the trace has every reached depth).
  std::vector<std::pair<double, double>> grid_tips;
  grid_tips.reserve(grid);
  for (std::size_t i = 0, g = 1; i < trace.tips.size(); ++i) {
    if (std::abs(depths[i] - static_cast<double>(g) * spacing_mm) < 1e-9) {
      grid_tips.emplace_back(depths[i], trace.tips[i][1]);
      ++g;
    }
  }
  for (const Target* t : inside) {
    const std::size_t k = static_cast<std::size_t>(
        std::lower_bound(depths.begin(), depths.end(), t->depth_mm) - depths.begin());
    if (k >= trace.tips.size()) continue;  // beyond where the insertion failed: no plan
    TargetCheck c;
    const Entry e = chooseEntry(nominal.scene().needle_template, t->y_mm - trace.tips[k][1],
                                phantom.planning.entry);
    c.y_entry_mm = e.y_mm;
    c.hole = e.hole;
    c.straight_error_mm = e.straight_error_mm;
    std::vector<std::array<double, 2>> path = {{0.0, c.y_entry_mm}};
    for (const auto& [x, dy] : grid_tips) {
      if (x >= t->depth_mm - 1e-9) break;
      path.push_back({x, c.y_entry_mm + dy + plannedOffsetMm(x, t->depth_mm, c.straight_error_mm)});
    }
    path.push_back({t->depth_mm, t->y_mm});
    c.warnings = targetWarnings(phantom, *t, path, margin_mm);
    out[t->id] = std::move(c);
  }
  return out;
}

TipState desiredTip(const TargetPlan& plan, bool path_following, int n) {
  if (path_following && n >= 0 && n < static_cast<int>(plan.waypoints.size())) {
    return plan.waypoints[static_cast<std::size_t>(n)];
  }
  return plan.goal;
}

}  // namespace needlelab
