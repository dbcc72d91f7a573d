#include "sim/scene.h"

#include <cmath>
#include <sstream>

#include "count_limits.h"

namespace needlelab {

namespace {

bool finite(double v) { return std::isfinite(v); }

}  // namespace

std::string validateScene(const Scene& s) {
  // Every number has a physically motivated range (phantoms/README.md, "Ranges"): outside
  // it the model would still compute, but its answer would not mean anything (a bevel
  // offset of 10 mm, elements below what double precision resolves, contact points every
  // 1e-320 mm). The first value out of range is reported with the field, value and range.
  std::ostringstream err;
  err.precision(12);
  auto inRange = [&](double v, const std::string& field, const ScalarRange& r) {
    if (!finite(v)) {
      err << field << ": must be a finite number";
      return false;
    }
    if (r.positive && v <= 0.0) {
      err << field << ": must be > 0 (got " << v << ")";
      return false;
    }
    if (v < r.min || v > r.max) {
      err << field << ": " << v << " is outside [" << r.min << ", " << r.max << "]" << r.unit;
      if (*r.why) err << " (" << r.why << ")";
      return false;
    }
    return true;
  };
  const NeedleParams& n = s.needle;
  if (!inRange(n.length_mm, "needle.length_mm", kRanges.needle_length_mm) ||
      !inRange(n.outer_diameter_mm, "needle.outer_diameter_mm", kRanges.outer_diameter_mm) ||
      !inRange(n.youngs_modulus_mpa, "needle.youngs_modulus_mpa", kRanges.youngs_modulus_mpa) ||
      !inRange(n.element_length_mm, "needle.element_length_mm", kRanges.element_length_mm)) {
    return err.str();
  }
  if (!finite(n.inner_diameter_mm) || n.inner_diameter_mm < 0.0 ||
      n.inner_diameter_mm >= n.outer_diameter_mm) {
    err << "needle.inner_diameter_mm: must be >= 0 and smaller than outer_diameter_mm (got "
        << n.inner_diameter_mm << ")";
    return err.str();
  }
  if (n.element_length_mm > n.length_mm) {
    return "needle.element_length_mm: must not exceed needle.length_mm";
  }
  if (!inRange(s.needle_template.x_mm, "template.x_mm", kRanges.template_x_mm)) return err.str();
  if (s.needle_template.x_mm > 0.0) {
    return "template.x_mm: the template must stand before the skin (x <= 0)";
  }
  if (!inRange(s.needle_template.min_arclength_from_base_mm, "template.min_arclength_from_base_mm",
               {0.0, n.length_mm, " mm", "between the base clamp and the tip"}) ||
      !inRange(s.needle_template.hole_pitch_mm, "template.hole_pitch_mm", kRanges.hole_pitch_mm) ||
      !inRange(s.needle_template.reference_row_y_mm, "template.reference_row_y_mm", kRanges.reference_row_y_mm)) {
    return err.str();
  }
  // An insertion starts with the base at -L and only advances it: a template further back
  // than the base plus its clearance never holds the needle (MODEL.md §3, "inactive when x_T
  // is outside the needle"), yet the controllers would move it and report its effort.
  if (const double first = -n.length_mm + s.needle_template.min_arclength_from_base_mm;
      s.needle_template.enabled && s.needle_template.x_mm < first) {
    err << "template.x_mm: " << s.needle_template.x_mm << " mm lies behind the needle's base ("
        << -n.length_mm << " mm at the start of an insertion, needle.length_mm " << n.length_mm
        << " mm, plus template.min_arclength_from_base_mm "
        << s.needle_template.min_arclength_from_base_mm
        << " mm): the template would never hold the needle; place it in [" << first
        << ", 0] mm or set template.enabled to false";
    return err.str();
  }
  const BevelParams& b = s.bevel;
  if (!inRange(b.offset_mm, "bevel.offset_mm",
               {-n.outer_diameter_mm, n.outer_diameter_mm, " mm",
                "the bevel's lateral offset is at most the needle's outer diameter"})) {
    return err.str();
  }
  if (!inRange(b.contact_interval_mm, "bevel.contact_interval_mm", kRanges.contact_interval_mm)) {
    return err.str();
  }
  if (!finite(b.smoothing) || b.smoothing < 0.0 || b.smoothing > 1.0) {
    return "bevel.smoothing: must lie in [0, 1]";
  }
  if (!finite(b.flip_cost) || b.flip_cost < 0.0 || b.flip_cost > 100.0) {
    return "bevel.flip_cost: must lie in [0, 100] (% of the target depth per flip)";
  }
  const TissueParams& t = s.tissue;
  if (!finite(t.lambda_min) || t.lambda_min <= 0.0 || t.lambda_min >= 1.0) {
    return "tissue.lambda_min: must lie in (0, 1)";
  }
  if (!finite(t.lambda_warn) || t.lambda_warn < t.lambda_min || t.lambda_warn >= 1.0) {
    return "tissue.lambda_warn: must lie in [lambda_min, 1)";
  }
  if (t.layers.size() > kMaxLayers) {
    return "layers: " + overLimit(t.layers.size(), "layers", kMaxLayers);
  }
  double previous_end = 0.0;
  for (std::size_t i = 0; i < t.layers.size(); ++i) {
    const Layer& l = t.layers[i];
    const std::string at = "layers[" + std::to_string(i) + "]";
    const std::string named = l.name.empty() ? "" : " (layer '" + l.name + "')";
    auto bad = [&](const std::string& field, const std::string& what) {
      return at + "." + field + ": " + what + named;
    };
    auto ranged = [&](double v, const char* field, const ScalarRange& r) {
      return inRange(v, at + "." + field, r) ? std::string() : err.str() + named;
    };
    if (!finite(l.x_start_mm)) return bad("x_start_mm", "must be a finite number");
    if (!finite(l.x_end_mm)) return bad("x_end_mm", "must be a finite number");
    if (l.x_start_mm < 0.0) return bad("x_start_mm", "tissue starts at the skin, x >= 0");
    if (l.x_end_mm <= l.x_start_mm) {
      return bad("x_end_mm", "must be greater than x_start_mm (zero or negative thickness)");
    }
    if (l.x_start_mm < previous_end) {
      return bad("x_start_mm", "overlaps or precedes the previous layer (layers must be ordered "
                               "by x and must not overlap)");
    }
    if (std::string e = ranged(l.x_end_mm, "x_end_mm", kRanges.tissue_depth_mm); !e.empty()) return e;
    previous_end = l.x_end_mm;
    if (!finite(l.mu_pa)) return bad("mu_pa", "must be a finite number");
    if (l.mu_pa < 0.0) return bad("mu_pa", "must be >= 0");
    if (std::string e = ranged(l.mu_pa, "mu_pa", kRanges.mu_pa); !e.empty()) return e;
    if (std::string e = ranged(l.alpha, "alpha", kRanges.alpha); !e.empty()) return e;
    if (!finite(l.t_ref_mm) || l.t_ref_mm <= 0.0) return bad("t_ref_mm", "must be > 0");
    if (std::string e = ranged(l.t_ref_mm, "t_ref_mm", kRanges.t_ref_mm); !e.empty()) return e;
  }
  const SolverParams& sp = s.solver;
  if (sp.gauss_points < 1 || sp.gauss_points > 5) return "solver.gauss_points: must be 1 to 5";
  if (!(sp.residual_tol > 0.0)) return "solver.residual_tol: must be > 0";
  if (!inRange(sp.residual_tol, "solver.residual_tol", kRanges.residual_tol) ||
      !inRange(sp.constraint_tol_mm, "solver.constraint_tol_mm", kRanges.constraint_tol_mm) ||
      !inRange(sp.rounding_floor_factor, "solver.rounding_floor_factor", kRanges.rounding_floor_factor) ||
      !inRange(sp.rounding_floor_load_fraction, "solver.rounding_floor_load_fraction",
               kRanges.rounding_floor_load_fraction) ||
      !inRange(sp.rounding_step_tol_mm, "solver.rounding_step_tol_mm", kRanges.rounding_step_tol_mm) ||
      !inRange(sp.contact_tolerance_mm, "solver.contact_tolerance_mm", kRanges.contact_tolerance_mm) ||
      !inRange(sp.max_newton_iterations, "solver.max_newton_iterations", kRanges.max_newton_iterations) ||
      !inRange(sp.max_halvings, "solver.max_halvings", kRanges.max_halvings)) {
    return err.str();
  }
  return {};
}

Scene withScaledModuli(const Scene& scene, double scale) {
  Scene out = scene;
  for (Layer& l : out.tissue.layers) l.mu_pa *= scale;
  return out;
}

Scene withFlippedBevel(const Scene& scene) {
  Scene out = scene;
  out.bevel.offset_mm = -out.bevel.offset_mm;
  return out;
}

}  // namespace needlelab
