#pragma once

#include <string>
#include <vector>

#include "sim/needle_model.h"

namespace needlelab {

/// Why `depth_mm` cannot be an insertion depth of this needle (empty if it can): it must lie
/// in (0, needle length]. The CLI and the Python module prefix their argument's name.
[[nodiscard]] std::string insertionDepthProblem(const Scene& scene, double depth_mm);

/// Why `y_mm` cannot be a lateral position of the entry, base or template (empty if it can):
/// it must be finite and lie in kRanges.lateral_mm. The CLI and the Python module prefix
/// their argument's name.
[[nodiscard]] std::string lateralPositionProblem(double y_mm);

/// Why base or template cannot stand `offset_mm` from the entry offset (empty if they can):
/// at most kSmallDeflectionMaxSlope × the needle length, beyond which the small-deflection
/// beam cannot represent the bend.
[[nodiscard]] std::string lateralOffsetProblem(const Scene& scene, double offset_mm);

/// The steepest slope |dv/dx| along the needle's shaft (at the nodes) and where it is.
struct SteepestSlope {
  double abs_slope = 0.0;
  double x_mm = 0.0;
};
[[nodiscard]] SteepestSlope steepestSlope(const SimState& state, double element_length_mm);

/// Warnings when a result leaves the model's validity (MODEL.md §2: a small-deflection
/// Euler–Bernoulli beam): one if the needle's steepest slope exceeds `max_slope` (default
/// kSmallDeflectionMaxSlope, 0.2, where the neglected curvature term reaches 6 %). Empty
/// within it. For a result, once: it is not a check of the solver's iterations.
[[nodiscard]] std::vector<std::string> modelValidityWarnings(
    const NeedleModel& model, const SimState& state, double max_slope = kSmallDeflectionMaxSlope);

/// Straight insertion (MODEL.md §8, step 1): base and template held at y_entry while the
/// base advances until the tip is at `depth_mm`. Starts from the initial state (tip at skin),
/// the bevel rotated as `bevel` programs it (bevelProgram; by default never).
struct Insertion {
  SimState state;
  SolveReport report;
};
[[nodiscard]] Insertion insertStraight(const NeedleModel& model, double depth_mm,
                                       double y_entry_mm, Workspace& ws,
                                       const BevelRotation& bevel = {});

/// The same insertion, sampling the tip state each time the tip reaches one of the
/// (ascending) depths. Stops early, with report.converged false, if a solve fails.
struct InsertionTrace {
  std::vector<TipState> tips;  ///< One per reached depth.
  SimState final_state;
  SolveReport report;
};
[[nodiscard]] InsertionTrace traceStraightInsertion(const NeedleModel& model,
                                                    const std::vector<double>& depths_mm,
                                                    double y_entry_mm, Workspace& ws,
                                                    const BevelRotation& bevel = {});

/// Moves base and template laterally to (base_y, template_y) at the current depth.
SolveReport moveLaterally(const NeedleModel& model, double base_y_mm, double template_y_mm,
                          SimState& state, Workspace& ws);

/// `needlelab solve` (and the Python module's Model.solve): the straight insertion to
/// `depth_mm` from `y_entry_mm`, then base and template moved laterally to (base_y,
/// template_y) if the insertion converged. The report counts the work of both; its message
/// is the first failure's.
[[nodiscard]] Insertion insertThenMove(const NeedleModel& model, double depth_mm, double y_entry_mm,
                                       double base_y_mm, double template_y_mm, Workspace& ws,
                                       const BevelRotation& bevel = {});

}  // namespace needlelab
