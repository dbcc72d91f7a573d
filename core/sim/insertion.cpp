#include "sim/insertion.h"

#include <stdexcept>

namespace needlelab {

namespace {
constexpr double kDepthToleranceMm = 1e-9;
}  // namespace

InsertionTrace traceStraightInsertion(const NeedleModel& model, const std::vector<double>& depths_mm,
                                      double y_entry_mm, Workspace& ws) {
  InsertionTrace out;
  out.final_state = model.initialState(y_entry_mm);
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

Insertion insertStraight(const NeedleModel& model, double depth_mm, double y_entry_mm,
                         Workspace& ws) {
  InsertionTrace t = traceStraightInsertion(model, {depth_mm}, y_entry_mm, ws);
  return {std::move(t.final_state), t.report};
}

SolveReport moveLaterally(const NeedleModel& model, double base_y_mm, double template_y_mm,
                          SimState& state, Workspace& ws) {
  const Inputs u(state.inputs[0], base_y_mm, template_y_mm);
  return model.moveTo(u, state, ws);
}

Insertion insertThenMove(const NeedleModel& model, double depth_mm, double y_entry_mm,
                         double base_y_mm, double template_y_mm, Workspace& ws) {
  Insertion ins = insertStraight(model, depth_mm, y_entry_mm, ws);
  if (!ins.report.converged) return ins;
  const SolveReport move = moveLaterally(model, base_y_mm, template_y_mm, ins.state, ws);
  ins.report.solves += move.solves;
  ins.report.newton_iterations += move.newton_iterations;
  ins.report.halvings += move.halvings;
  ins.report.converged = move.converged;
  ins.report.message = move.message;
  return ins;
}

}  // namespace needlelab
