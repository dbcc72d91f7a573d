#include "io/phantom_file.h"

#include "count_limits.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"

namespace needlelab {

using nlohmann::json;

Phantom parsePhantom(const std::string& text, const std::string& source) {
  return phantomFromJson(JsonFields<PhantomError>(source).parse(text), source, "");
}

Phantom phantomFromJson(const nlohmann::json& doc, const std::string& source,
                        const std::string& prefix) {
  const JsonFields<PhantomError> f(source, prefix);
  f.object(doc, "");
  f.onlyKeys(doc, "",
             {"version", "name", "needle", "template", "bevel", "layers", "targets", "organs",
              "tissue_model", "solver", "description", "background", "planning"});
  f.formatVersion(doc, "version", kPhantomFormatVersion, /*absent_means=*/1);
  Phantom p;
  p.name = f.string(doc, "", "name", "unnamed phantom");
  p.description = f.string(doc, "", "description", "");

  // Needle.
  const json& nj = f.object(f.member(doc, "", "needle"), "needle");
  f.onlyKeys(nj, "needle", {"length_mm", "outer_diameter_mm", "inner_diameter_mm",
                            "youngs_modulus_mpa", "element_length_mm"});
  NeedleParams& n = p.scene.needle;
  n.length_mm = f.number(nj, "needle", "length_mm");
  n.outer_diameter_mm = f.number(nj, "needle", "outer_diameter_mm");
  n.inner_diameter_mm = f.number(nj, "needle", "inner_diameter_mm", 0.0);
  n.youngs_modulus_mpa = f.number(nj, "needle", "youngs_modulus_mpa");
  n.element_length_mm = f.number(nj, "needle", "element_length_mm", n.element_length_mm);

  // Template (optional: absent means no template).
  TemplateParams& tp = p.scene.needle_template;
  if (doc.contains("template")) {
    const json& tj = f.object(doc["template"], "template");
    f.onlyKeys(tj, "template", {"x_mm", "enabled", "min_arclength_from_base_mm", "hole_pitch_mm",
                                "reference_row_y_mm"});
    tp.x_mm = f.number(tj, "template", "x_mm");
    tp.enabled = f.boolean(tj, "template", "enabled", true);
    tp.min_arclength_from_base_mm =
        f.number(tj, "template", "min_arclength_from_base_mm", tp.min_arclength_from_base_mm);
    tp.hole_pitch_mm = f.number(tj, "template", "hole_pitch_mm", tp.hole_pitch_mm);
    tp.reference_row_y_mm = f.number(tj, "template", "reference_row_y_mm", tp.reference_row_y_mm);
  } else {
    tp.enabled = false;
  }

  // Bevel (optional: defaults of MODEL.md §5).
  BevelParams& b = p.scene.bevel;
  if (doc.contains("bevel")) {
    const json& bj = f.object(doc["bevel"], "bevel");
    f.onlyKeys(bj, "bevel", {"offset_mm", "contact_interval_mm", "smoothing", "flip_cost"});
    b.offset_mm = f.number(bj, "bevel", "offset_mm", b.offset_mm);
    b.contact_interval_mm = f.number(bj, "bevel", "contact_interval_mm", b.contact_interval_mm);
    b.smoothing = f.number(bj, "bevel", "smoothing", b.smoothing);
    b.flip_cost = f.number(bj, "bevel", "flip_cost", b.flip_cost);
  }

  // Tissue-model constants and solver settings (optional).
  TissueParams& tissue = p.scene.tissue;
  if (doc.contains("tissue_model")) {
    const json& mj = f.object(doc["tissue_model"], "tissue_model");
    f.onlyKeys(mj, "tissue_model", {"lambda_min", "lambda_warn"});
    tissue.lambda_min = f.number(mj, "tissue_model", "lambda_min", tissue.lambda_min);
    tissue.lambda_warn = f.number(mj, "tissue_model", "lambda_warn", tissue.lambda_warn);
  }
  SolverParams& sp = p.scene.solver;
  if (doc.contains("solver")) {
    const json& sj = f.object(doc["solver"], "solver");
    f.onlyKeys(sj, "solver", {"residual_tol", "constraint_tol_mm", "rounding_floor_factor",
                              "rounding_floor_load_fraction", "rounding_step_tol_mm",
                              "max_newton_iterations", "max_halvings", "gauss_points",
                              "split_at_contact_points", "contact_tolerance_mm"});
    sp.residual_tol = f.number(sj, "solver", "residual_tol", sp.residual_tol);
    sp.constraint_tol_mm = f.number(sj, "solver", "constraint_tol_mm", sp.constraint_tol_mm);
    sp.rounding_floor_factor =
        f.number(sj, "solver", "rounding_floor_factor", sp.rounding_floor_factor);
    sp.rounding_floor_load_fraction =
        f.number(sj, "solver", "rounding_floor_load_fraction", sp.rounding_floor_load_fraction);
    sp.rounding_step_tol_mm = f.number(sj, "solver", "rounding_step_tol_mm", sp.rounding_step_tol_mm);
    sp.max_newton_iterations =
        f.integer(sj, "solver", "max_newton_iterations", sp.max_newton_iterations);
    sp.max_halvings = f.integer(sj, "solver", "max_halvings", sp.max_halvings);
    sp.gauss_points = f.integer(sj, "solver", "gauss_points", sp.gauss_points);
    sp.split_at_contact_points =
        f.boolean(sj, "solver", "split_at_contact_points", sp.split_at_contact_points);
    sp.contact_tolerance_mm = f.number(sj, "solver", "contact_tolerance_mm", sp.contact_tolerance_mm);
  }

  // Layers.
  const json& lj = f.array(doc, "", "layers");
  if (lj.empty()) f.fail("layers", "at least one tissue layer is required");
  for (std::size_t i = 0; i < lj.size(); ++i) {
    const std::string at = JsonFields<PhantomError>::index("layers", i);
    const json& l = f.object(lj[i], at);
    f.onlyKeys(l, at, {"name", "x_start_mm", "x_end_mm", "mu_pa", "alpha", "t_ref_mm"});
    Layer layer;
    layer.name = f.string(l, at, "name", "layer " + std::to_string(i));
    layer.x_start_mm = f.number(l, at, "x_start_mm");
    layer.x_end_mm = f.number(l, at, "x_end_mm");
    layer.mu_pa = f.number(l, at, "mu_pa");
    layer.alpha = f.number(l, at, "alpha");
    layer.t_ref_mm = f.number(l, at, "t_ref_mm", layer.t_ref_mm);
    tissue.layers.push_back(layer);
  }
  if (const std::string err = validateScene(p.scene); !err.empty()) {
    throw PhantomError(source + ": " + prefix + err);
  }

  // Targets.
  if (doc.contains("targets")) {
    const json& tj = f.array(doc, "", "targets");
    if (tj.size() > kMaxTargets) {
      f.fail("targets", overLimit(tj.size(), "targets", kMaxTargets));
    }
    for (std::size_t i = 0; i < tj.size(); ++i) {
      const std::string at = JsonFields<PhantomError>::index("targets", i);
      const json& t = f.object(tj[i], at);
      f.onlyKeys(t, at, {"id", "name", "depth_mm", "y_mm", "slope"});
      Target target;
      target.id = f.integer(t, at, "id");
      target.name = f.string(t, at, "name", "");
      target.depth_mm = f.number(t, at, "depth_mm");
      target.y_mm = f.number(t, at, "y_mm");
      target.has_slope = t.contains("slope");
      target.slope = f.number(t, at, "slope", 0.0);
      p.targets.push_back(target);
    }
    if (const std::string err = validateTargets(p.scene, p.targets); !err.empty()) {
      throw PhantomError(source + ": " + prefix + err);
    }
  }

  // Organ outlines (display only).
  if (doc.contains("organs")) {
    const json& oj = f.array(doc, "", "organs");
    if (oj.size() > kMaxOrgans) {
      f.fail("organs", overLimit(oj.size(), "organs", kMaxOrgans));
    }
    for (std::size_t i = 0; i < oj.size(); ++i) {
      const std::string at = JsonFields<PhantomError>::index("organs", i);
      const json& o = f.object(oj[i], at);
      f.onlyKeys(o, at, {"name", "outline_mm", "at_risk", "biopsy"});
      Organ organ;
      organ.name = f.string(o, at, "name");
      organ.at_risk = f.boolean(o, at, "at_risk", false);
      organ.biopsy = f.boolean(o, at, "biopsy", false);
      if (organ.at_risk && organ.biopsy) {
        f.fail(at + ".biopsy", "an organ is either at risk or the biopsy organ, not both");
      }
      const json& pts = f.array(o, at, "outline_mm");
      if (pts.size() < 3) f.fail(at + ".outline_mm", "an outline needs at least 3 points");
      if (pts.size() > kMaxOutlinePoints) {
        f.fail(at + ".outline_mm", overLimit(pts.size(), "points", kMaxOutlinePoints));
      }
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const std::string pk = JsonFields<PhantomError>::index(at + ".outline_mm", k);
        if (!pts[k].is_array() || pts[k].size() != 2) f.fail(pk, "expected a pair [x_mm, y_mm]");
        organ.outline_mm.push_back(
            {f.numberValue(pts[k][0], pk + "[0]"), f.numberValue(pts[k][1], pk + "[1]")});
      }
      p.organs.push_back(std::move(organ));
    }
    int biopsy_organs = 0;  // (organs)
    for (const Organ& o : p.organs) biopsy_organs += o.biopsy;
    if (biopsy_organs > 1) f.fail("organs", "more than one organ is marked biopsy");
  }

  // The slice image under the plan (optional). Its file is relative to this file; in memory
  // it is absolute, so that a save elsewhere writes it relative to the new place.
  if (doc.contains("background")) {
    const json& bj = f.object(doc["background"], "background");
    f.onlyKeys(bj, "background", {"file", "pixel_spacing_mm", "origin_mm", "opacity"});
    BackgroundImage bg;
    bg.file = f.string(bj, "background", "file");
    if (bg.file.empty()) f.fail("background.file", "empty");
    std::filesystem::path path(bg.file);
    if (path.is_relative()) path = std::filesystem::path(source).parent_path() / path;
    bg.file = std::filesystem::absolute(path).lexically_normal().string();
    auto pair = [&](const char* key) {
      const std::string at = std::string("background.") + key;
      const json& v = bj[key];
      if (!v.is_array() || v.size() != 2) f.fail(at, "expected a pair [x, y]");
      return std::array<double, 2>{f.numberValue(v[0], at + "[0]"), f.numberValue(v[1], at + "[1]")};
    };
    if (bj.contains("pixel_spacing_mm")) {
      bg.has_spacing = true;
      bg.pixel_spacing_mm = pair("pixel_spacing_mm");
    }
    if (bj.contains("origin_mm")) bg.origin_mm = pair("origin_mm");
    bg.opacity = f.number(bj, "background", "opacity", bg.opacity);
    if (const std::string why = validateBackground(bg); !why.empty()) {
      const std::size_t colon = why.find(": ");
      f.fail(why.substr(0, colon), why.substr(colon + 2));
    }
    p.background = bg;
  }

  // How the targets are planned (optional: a free entry).
  if (doc.contains("planning")) {
    const json& pj = f.object(doc["planning"], "planning");
    f.onlyKeys(pj, "planning", {"entry"});
    const std::string entry = f.string(pj, "planning", "entry", entryModeName(p.planning.entry));
    const std::optional<EntryMode> mode = parseEntryMode(entry);
    if (!mode) f.fail("planning.entry", "unknown entry '" + entry + "' (accepted: free, hole)");
    p.planning.entry = *mode;
  }
  return p;
}

Phantom loadPhantom(const std::filesystem::path& file) {
  std::string text;
  try {
    text = readFile(file);
  } catch (const std::runtime_error& e) {
    throw PhantomError(e.what());
  }
  return parsePhantom(text, file.string());
}

std::string phantomToJson(const Phantom& p, const std::filesystem::path& relative_to) {
  return phantomJson(p, relative_to).dump(2) + "\n";
}

nlohmann::json phantomJson(const Phantom& p, const std::filesystem::path& relative_to) {
  const Scene& s = p.scene;
  json doc;
  doc["version"] = kPhantomFormatVersion;
  doc["name"] = p.name;
  if (!p.description.empty()) doc["description"] = p.description;
  doc["needle"] = {{"length_mm", s.needle.length_mm},
                   {"outer_diameter_mm", s.needle.outer_diameter_mm},
                   {"inner_diameter_mm", s.needle.inner_diameter_mm},
                   {"youngs_modulus_mpa", s.needle.youngs_modulus_mpa},
                   {"element_length_mm", s.needle.element_length_mm}};
  doc["template"] = {{"x_mm", s.needle_template.x_mm},
                     {"enabled", s.needle_template.enabled},
                     {"min_arclength_from_base_mm", s.needle_template.min_arclength_from_base_mm}};
  // Written only when set, so that such files still open in the NeedleLab before them.
  const TemplateParams template_defaults;
  if (s.needle_template.hole_pitch_mm != template_defaults.hole_pitch_mm) {
    doc["template"]["hole_pitch_mm"] = s.needle_template.hole_pitch_mm;
  }
  if (s.needle_template.reference_row_y_mm != template_defaults.reference_row_y_mm) {
    doc["template"]["reference_row_y_mm"] = s.needle_template.reference_row_y_mm;
  }
  doc["bevel"] = {{"offset_mm", s.bevel.offset_mm},
                  {"contact_interval_mm", s.bevel.contact_interval_mm},
                  {"smoothing", s.bevel.smoothing}};
  // Only when set (files written before bevel rotation existed stay as they were).
  if (s.bevel.flip_cost != BevelParams{}.flip_cost) doc["bevel"]["flip_cost"] = s.bevel.flip_cost;
  doc["tissue_model"] = {{"lambda_min", s.tissue.lambda_min},
                         {"lambda_warn", s.tissue.lambda_warn}};
  const SolverParams& sp = s.solver;
  doc["solver"] = {{"residual_tol", sp.residual_tol},
                   {"constraint_tol_mm", sp.constraint_tol_mm},
                   {"rounding_floor_factor", sp.rounding_floor_factor},
                   {"max_newton_iterations", sp.max_newton_iterations},
                   {"max_halvings", sp.max_halvings},
                   {"gauss_points", sp.gauss_points},
                   {"split_at_contact_points", sp.split_at_contact_points},
                   {"contact_tolerance_mm", sp.contact_tolerance_mm}};
  // Newer settings are written only when set, so that a file with the defaults still opens in
  // the NeedleLab before them (format version 2 either way: absent means the default).
  const SolverParams defaults;
  if (sp.rounding_floor_load_fraction != defaults.rounding_floor_load_fraction) {
    doc["solver"]["rounding_floor_load_fraction"] = sp.rounding_floor_load_fraction;
  }
  if (sp.rounding_step_tol_mm != defaults.rounding_step_tol_mm) {
    doc["solver"]["rounding_step_tol_mm"] = sp.rounding_step_tol_mm;
  }
  json layers = json::array();
  for (const Layer& l : s.tissue.layers) {
    layers.push_back({{"name", l.name},
                      {"x_start_mm", l.x_start_mm},
                      {"x_end_mm", l.x_end_mm},
                      {"mu_pa", l.mu_pa},
                      {"alpha", l.alpha},
                      {"t_ref_mm", l.t_ref_mm}});
  }
  doc["layers"] = layers;
  json targets = json::array();
  for (const Target& t : p.targets) {
    json tj = {{"id", t.id}, {"depth_mm", t.depth_mm}, {"y_mm", t.y_mm}};
    if (!t.name.empty()) tj["name"] = t.name;
    if (t.has_slope) tj["slope"] = t.slope;
    targets.push_back(tj);
  }
  doc["targets"] = targets;
  json organs = json::array();
  for (const Organ& o : p.organs) {
    json pts = json::array();
    for (const auto& pt : o.outline_mm) pts.push_back({pt[0], pt[1]});
    json oj = {{"name", o.name}, {"outline_mm", pts}};
    if (o.at_risk) oj["at_risk"] = true;
    if (o.biopsy) oj["biopsy"] = true;
    organs.push_back(oj);
  }
  doc["organs"] = organs;
  if (p.background) {
    const BackgroundImage& b = *p.background;
    std::filesystem::path file(b.file);
    if (!relative_to.empty() && file.is_absolute()) {
      const std::filesystem::path rel =
          file.lexically_normal().lexically_relative(std::filesystem::absolute(relative_to).lexically_normal());
      if (!rel.empty()) file = rel;
    }
    json bj = {{"file", file.string()},
               {"origin_mm", {b.origin_mm[0], b.origin_mm[1]}},
               {"opacity", b.opacity}};
    if (b.has_spacing) bj["pixel_spacing_mm"] = {b.pixel_spacing_mm[0], b.pixel_spacing_mm[1]};
    doc["background"] = bj;
  }
  // Written only when not the default, so that such files still open in the NeedleLab before it.
  if (p.planning != PlanningParams{})
    doc["planning"] = {{"entry", entryModeName(p.planning.entry)}};
  return doc;
}

void savePhantom(const Phantom& phantom, const std::filesystem::path& file) {
  writeFileAtomically(file, phantomToJson(phantom, file.parent_path().empty() ? "." : file.parent_path()));
}

}  // namespace needlelab
