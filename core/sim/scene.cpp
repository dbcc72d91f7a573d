#include "sim/scene.h"

#include <cmath>
#include <sstream>

namespace needlelab {

namespace {

bool finite(double v) { return std::isfinite(v); }

}  // namespace

std::string validateScene(const Scene& s) {
  std::ostringstream err;
  // Check one number, naming its field; stop at the first problem.
  auto positive = [&](double v, const char* field) {
    if (!finite(v)) {
      err << field << ": must be a finite number";
    } else if (v <= 0.0) {
      err << field << ": must be > 0 (got " << v << ")";
    } else {
      return true;
    }
    return false;
  };
  const NeedleParams& n = s.needle;
  if (!positive(n.length_mm, "needle.length_mm") ||
      !positive(n.outer_diameter_mm, "needle.outer_diameter_mm") ||
      !positive(n.youngs_modulus_mpa, "needle.youngs_modulus_mpa") ||
      !positive(n.element_length_mm, "needle.element_length_mm")) {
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
  if (!finite(s.needle_template.x_mm)) return "template.x_mm: must be a finite number";
  if (s.needle_template.x_mm > 0.0) {
    return "template.x_mm: the template must stand before the skin (x <= 0)";
  }
  const BevelParams& b = s.bevel;
  if (!finite(b.offset_mm)) return "bevel.offset_mm: must be a finite number";
  if (!positive(b.contact_interval_mm, "bevel.contact_interval_mm")) return err.str();
  if (!finite(b.smoothing) || b.smoothing < 0.0 || b.smoothing > 1.0) {
    return "bevel.smoothing: must lie in [0, 1]";
  }
  const TissueParams& t = s.tissue;
  if (!finite(t.lambda_min) || t.lambda_min <= 0.0 || t.lambda_min >= 1.0) {
    return "tissue.lambda_min: must lie in (0, 1)";
  }
  double previous_end = 0.0;
  for (std::size_t i = 0; i < t.layers.size(); ++i) {
    const Layer& l = t.layers[i];
    const std::string at = "layers[" + std::to_string(i) + "]";
    auto bad = [&](const std::string& field, const std::string& what) {
      return at + "." + field + ": " + what + (l.name.empty() ? "" : " (layer '" + l.name + "')");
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
    previous_end = l.x_end_mm;
    if (!finite(l.mu_pa)) return bad("mu_pa", "must be a finite number");
    if (l.mu_pa < 0.0) return bad("mu_pa", "must be >= 0");
    if (!finite(l.alpha)) return bad("alpha", "must be a finite number");
    if (!finite(l.t_ref_mm) || l.t_ref_mm <= 0.0) return bad("t_ref_mm", "must be > 0");
  }
  const SolverParams& sp = s.solver;
  if (sp.gauss_points < 1 || sp.gauss_points > 5) return "solver.gauss_points: must be 1 to 5";
  if (!(sp.residual_tol > 0.0)) return "solver.residual_tol: must be > 0";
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
