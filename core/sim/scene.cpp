#include "sim/scene.h"

#include <cmath>
#include <type_traits>
#include <variant>
#include <sstream>

#include "count_limits.h"
#include "refusal_words.h"
#include "sim/scene_fields.h"
#include "words.h"

namespace needlelab {

namespace {

// The reasons validateScene gives (refusal_words.h: the window finds them by these patterns).
constexpr const char* kNotFinite = "must be a finite number";
constexpr const char* kNotPositive = "must be > 0 (got %1)";
constexpr const char* kInnerDiameter = "must be >= 0 and smaller than outer_diameter_mm (got %1)";
constexpr const char* kElementTooLong = "must not exceed needle.length_mm";
constexpr const char* kTemplateBehindSkin = "the template must stand before the skin (x <= 0)";
constexpr const char* kTemplateBehindBase =
    "%1 mm lies behind the needle's base (%2 mm at the start of an insertion, needle.length_mm "
    "%3 mm, plus template.min_arclength_from_base_mm %4 mm): the template would never hold the "
    "needle; place it in [%5, 0] mm or set template.enabled to false";
constexpr const char* kWhyClearance = "between the base clamp and the tip";
constexpr const char* kWhyBevelOffset = "the bevel's lateral offset is at most the needle's outer diameter";
constexpr const char* kInClosedUnit = "must lie in [0, 1]";
constexpr const char* kInOpenUnit = "must lie in (0, 1)";
constexpr const char* kLambdaWarn = "must lie in [lambda_min, 1)";
constexpr const char* kBeforeSkin = "tissue starts at the skin, x >= 0";
constexpr const char* kNoThickness = "must be greater than x_start_mm (zero or negative thickness)";
constexpr const char* kOverlap =
    "overlaps or precedes the previous layer (layers must be ordered by x and must not overlap)";
constexpr const char* kNegative = "must be >= 0";
constexpr const char* kZeroOrNegative = "must be > 0";
constexpr const char* kGaussPoints = "must be 1 to 5";

/// `v` as the refusals write it (12 significant digits, as a stream).
std::string written(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

bool finite(double v) { return std::isfinite(v); }

/// A numeric field's value as a double (0 for text).
template <class R>
double numberOf(const R& r, const RecordField<R>& f) {
  return std::visit(
      [&](auto m) -> double {
        if constexpr (std::is_arithmetic_v<std::remove_cvref_t<decltype(r.*m)>>) {
          return static_cast<double>(r.*m);
        } else {
          return 0.0;
        }
      },
      f.member);
}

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
      err << field << ": " << refusal(kNotFinite);
      return false;
    }
    if (r.positive && v <= 0.0) {
      err << field << ": " << refusal(kNotPositive, {written(v)});
      return false;
    }
    if (v < r.min || v > r.max) {
      err << field << ": " << v << " is outside [" << r.min << ", " << r.max << "]" << r.unit;
      if (*r.why) err << " (" << r.why << ")";
      return false;
    }
    return true;
  };
  // The fields with a range of their own (the tables' rows with one), at `path` + key.
  auto ranges = [&](const auto& record, const auto& fields, const std::string& path) {
    for (const auto& f : fields) {
      if (f.range && !inRange(numberOf(record, f), path + f.key, *f.range)) return false;
    }
    return true;
  };
  const NeedleParams& n = s.needle;
  if (!ranges(n, needleFields(), "needle.")) return err.str();
  if (!finite(n.inner_diameter_mm) || n.inner_diameter_mm < 0.0 ||
      n.inner_diameter_mm >= n.outer_diameter_mm) {
    err << "needle.inner_diameter_mm: " << refusal(kInnerDiameter, {written(n.inner_diameter_mm)});
    return err.str();
  }
  if (n.element_length_mm > n.length_mm) {
    return "needle.element_length_mm: " + refusal(kElementTooLong);
  }
  if (!ranges(s.needle_template, templateFields(), "template.")) return err.str();
  if (s.needle_template.x_mm > 0.0) {
    return "template.x_mm: " + refusal(kTemplateBehindSkin);
  }
  if (!inRange(s.needle_template.min_arclength_from_base_mm, "template.min_arclength_from_base_mm",
               {0.0, n.length_mm, " mm", kWhyClearance})) {
    return err.str();
  }
  // An insertion starts with the base at -L and only advances it: a template further back
  // than the base plus its clearance never holds the needle (MODEL.md §3, "inactive when x_T
  // is outside the needle"), yet the controllers would move it and report its effort.
  if (const double first = -n.length_mm + s.needle_template.min_arclength_from_base_mm;
      s.needle_template.enabled && s.needle_template.x_mm < first) {
    err << "template.x_mm: "
        << refusal(kTemplateBehindBase,
                {written(s.needle_template.x_mm), written(-n.length_mm), written(n.length_mm),
                 written(s.needle_template.min_arclength_from_base_mm), written(first)});
    return err.str();
  }
  const BevelParams& b = s.bevel;
  if (!inRange(b.offset_mm, "bevel.offset_mm",
               {-n.outer_diameter_mm, n.outer_diameter_mm, " mm", kWhyBevelOffset})) {
    return err.str();
  }
  if (!ranges(b, bevelFields(), "bevel.")) return err.str();
  if (!finite(b.smoothing) || b.smoothing < 0.0 || b.smoothing > 1.0) {
    return "bevel.smoothing: " + refusal(kInClosedUnit);
  }
  const TissueParams& t = s.tissue;
  if (!finite(t.lambda_min) || t.lambda_min <= 0.0 || t.lambda_min >= 1.0) {
    return "tissue.lambda_min: " + refusal(kInOpenUnit);
  }
  if (!finite(t.lambda_warn) || t.lambda_warn < t.lambda_min || t.lambda_warn >= 1.0) {
    return "tissue.lambda_warn: " + refusal(kLambdaWarn);
  }
  if (!ranges(t, tissueModelFields(), "tissue_model.")) return err.str();
  if (t.layers.size() > kMaxLayers) {
    return "layers: " + overLimit(t.layers.size(), "layers", kMaxLayers);
  }
  double previous_end = 0.0;
  for (std::size_t i = 0; i < t.layers.size(); ++i) {
    const Layer& l = t.layers[i];
    const std::string at = "layers[" + std::to_string(i) + "]";
    const std::string named = l.name.empty() ? "" : " (layer '" + l.name + "')";
    auto bad = [&](const std::string& field, const char* why) {
      return at + "." + field + ": " + refusal(why) + named;
    };
    if (!finite(l.x_start_mm)) return bad("x_start_mm", kNotFinite);
    if (!finite(l.x_end_mm)) return bad("x_end_mm", kNotFinite);
    if (l.x_start_mm < 0.0) return bad("x_start_mm", kBeforeSkin);
    if (l.x_end_mm <= l.x_start_mm) return bad("x_end_mm", kNoThickness);
    if (l.x_start_mm < previous_end) return bad("x_start_mm", kOverlap);
    previous_end = l.x_end_mm;
    if (!finite(l.mu_pa)) return bad("mu_pa", kNotFinite);
    if (l.mu_pa < 0.0) return bad("mu_pa", kNegative);
    if (!finite(l.t_ref_mm) || l.t_ref_mm <= 0.0) return bad("t_ref_mm", kZeroOrNegative);
    if (!ranges(l, layerFields(), at + ".")) return err.str() + named;
  }
  if (std::string e = validateMotion(t.layers, s.motion); !e.empty()) return e;
  const SolverParams& sp = s.solver;
  if (sp.gauss_points < 1 || sp.gauss_points > 5) return "solver.gauss_points: " + refusal(kGaussPoints);
  if (!(sp.residual_tol > 0.0)) return "solver.residual_tol: " + refusal(kZeroOrNegative);
  if (!ranges(sp, solverFields(), "solver.")) return err.str();
  return {};
}

std::vector<const char*> sceneRefusalWords() {
  return {kNotFinite,     kNotPositive,   kInnerDiameter, kElementTooLong, kTemplateBehindSkin,
          kTemplateBehindBase, kWhyClearance, kWhyBevelOffset, kInClosedUnit, kInOpenUnit,
          kLambdaWarn,    kBeforeSkin,    kNoThickness,   kOverlap,        kNegative,
          kZeroOrNegative, kGaussPoints};
}

Scene withScaledModuli(const Scene& scene, double scale) {
  Scene out = scene;
  for (Layer& l : out.tissue.layers) l.mu_pa *= scale;
  return out;
}

Scene withoutMotion(const Scene& scene) {
  Scene out = scene;
  out.motion.clear();
  return out;
}

Scene withFlippedBevel(const Scene& scene) {
  Scene out = scene;
  out.bevel.offset_mm = -out.bevel.offset_mm;
  return out;
}

}  // namespace needlelab
