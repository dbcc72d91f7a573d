#include "sim/insertion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace needlelab {

namespace {
constexpr double kDepthToleranceMm = 1e-9;
}  // namespace

InsertionTrace traceStraightInsertion(const NeedleModel& model, const std::vector<double>& depths_mm,
                                      double y_entry_mm, Workspace& ws,
                                      const BevelRotation& bevel) {
  InsertionTrace out;
  out.final_state = model.initialState(y_entry_mm, 0.0, bevel);
  out.report.converged = true;
  for (double depth : depths_mm) {
    // Equal depths are allowed (two targets at one depth): x_tip = x_base + L may exceed the
    // previous depth by rounding.
    if (!(depth >= model.tip(out.final_state)[0] - kDepthToleranceMm)) {
      throw std::invalid_argument("straight insertion: depths must be finite and ascending from "
                                  "the skin");
    }
    Inputs u = out.final_state.inputs;
    u[0] = depth - model.lengthMm();
    const SolveReport r = model.moveTo(u, out.final_state, ws);
    out.report.newton_iterations += r.newton_iterations;
    out.report.factorisations += r.factorisations;
    out.report.solves += r.solves;
    out.report.halvings += r.halvings;
    out.report.residual = r.residual;
    if (!r.converged) {
      out.report.converged = false;
      out.report.message = r.message;
      return out;
    }
    out.tips.push_back(model.tip(out.final_state));
  }
  return out;
}

std::string insertionDepthProblem(const Scene& scene, double depth_mm) {
  if (depth_mm > 0.0 && depth_mm <= scene.needle.length_mm) return {};
  return std::to_string(depth_mm) + " mm must lie in (0, needle length]";
}

std::string lateralPositionProblem(double y_mm) {
  const ScalarRange& r = kRanges.lateral_mm;
  if (!std::isfinite(y_mm)) return "must be a finite number";
  if (y_mm >= r.min && y_mm <= r.max) return {};
  std::ostringstream m;
  m.precision(12);
  m << y_mm << " mm is outside [" << r.min << ", " << r.max << "]" << r.unit << " (" << r.why
    << ")";
  return m.str();
}

std::string lateralOffsetProblem(const Scene& scene, double offset_mm) {
  const double limit = kSmallDeflectionMaxSlope * scene.needle.length_mm;
  if (std::abs(offset_mm) <= limit) return {};
  std::ostringstream m;
  m.precision(12);
  m << std::abs(offset_mm) << " mm from the entry offset is more than " << limit << " mm ("
    << kSmallDeflectionMaxSlope << " × the needle length " << scene.needle.length_mm
    << " mm: the small-deflection beam describes slopes up to " << kSmallDeflectionMaxSlope << ")";
  return m.str();
}

SteepestSlope steepestSlope(const SimState& state, double element_length_mm) {
  SteepestSlope out;
  for (Eigen::Index i = 1; i < state.dofs.size(); i += 2) {
    const double k = std::abs(state.dofs[i]);
    if (k > out.abs_slope || !std::isfinite(k)) {
      out.abs_slope = k;
      out.x_mm = state.inputs[0] + static_cast<double>(i / 2) * element_length_mm;
      if (!std::isfinite(k)) break;
    }
  }
  return out;
}

std::vector<std::string> modelValidityWarnings(const NeedleModel& model, const SimState& state,
                                               double max_slope) {
  std::vector<std::string> out;
  const SteepestSlope s = steepestSlope(state, model.elementLengthMm());
  if (!(s.abs_slope <= max_slope)) {
    std::ostringstream m;
    m.precision(3);
    m << "the needle's slope reaches " << s.abs_slope << " at x " << s.x_mm << " mm, beyond "
      << max_slope
      << ", the slope up to which the small-deflection model holds (MODEL.md §2: it takes the "
         "curvature as v'' and arclength as x, 6 % and 2 % off at 0.2): the result is only "
         "qualitative";
    out.push_back(m.str());
  }
  return out;
}

Insertion insertStraight(const NeedleModel& model, double depth_mm, double y_entry_mm,
                         Workspace& ws, const BevelRotation& bevel) {
  InsertionTrace t = traceStraightInsertion(model, {depth_mm}, y_entry_mm, ws, bevel);
  return {std::move(t.final_state), t.report};
}

SolveReport moveLaterally(const NeedleModel& model, double base_y_mm, double template_y_mm,
                          SimState& state, Workspace& ws) {
  const Inputs u(state.inputs[0], base_y_mm, template_y_mm);
  return model.moveTo(u, state, ws);
}

Insertion insertThenMove(const NeedleModel& model, double depth_mm, double y_entry_mm,
                         double base_y_mm, double template_y_mm, Workspace& ws,
                       const BevelRotation& bevel) {
  Insertion ins = insertStraight(model, depth_mm, y_entry_mm, ws, bevel);
  if (!ins.report.converged) return ins;
  const SolveReport move = moveLaterally(model, base_y_mm, template_y_mm, ins.state, ws);
  ins.report.solves += move.solves;
  ins.report.newton_iterations += move.newton_iterations;
  ins.report.factorisations += move.factorisations;
  ins.report.halvings += move.halvings;
  ins.report.converged = move.converged;
  ins.report.message = move.message;
  return ins;
}

}  // namespace needlelab
