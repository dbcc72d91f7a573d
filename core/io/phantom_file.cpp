#include "io/phantom_file.h"

#include <algorithm>
#include <type_traits>
#include <variant>

#include "count_limits.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"
#include "io/motion_json.h"
#include "sim/scene_fields.h"

namespace needlelab {

using nlohmann::json;

namespace {

using Fields = JsonFields<PhantomError>;

/// Reads the fields of one record (the needle, a layer, ...) at `path` as its table lists
/// them: unknown keys refused, required ones checked, the others left at r's values.
template <class R>
void readRecord(const Fields& f, const json& j, const std::string& path,
                std::span<const RecordField<R>> fields, R& r) {
  f.onlyKeysWhere(j, path, [&](const std::string& key) {
    return std::any_of(fields.begin(), fields.end(),
                       [&](const RecordField<R>& field) { return key == field.key; });
  });
  for (const RecordField<R>& field : fields) {
    if (field.in_file != InFile::kRequired && !j.contains(field.key)) continue;
    std::visit(
        [&](auto m) {
          using V = std::remove_cvref_t<decltype(r.*m)>;
          if constexpr (std::is_same_v<V, double>) {
            r.*m = f.number(j, path, field.key);
          } else if constexpr (std::is_same_v<V, int>) {
            r.*m = f.integer(j, path, field.key);
          } else if constexpr (std::is_same_v<V, bool>) {
            if (!j.contains(field.key)) f.fail(Fields::join(path, field.key), "missing field");
            r.*m = f.boolean(j, path, field.key, false);
          } else {
            static_assert(std::is_same_v<V, std::string>);
            r.*m = f.string(j, path, field.key);
          }
        },
        field.member);
  }
}

/// A record as its table lists it.
template <class R>
json recordJson(const R& r, std::span<const RecordField<R>> fields) {
  static const R defaults{};
  json j = json::object();
  for (const RecordField<R>& field : fields) {
    std::visit(
        [&](auto m) {
          if (field.in_file == InFile::kWhenSet && r.*m == defaults.*m) return;
          j[field.key] = r.*m;
        },
        field.member);
  }
  return j;
}

}  // namespace

Phantom parsePhantom(const std::string& text, const std::string& source) {
  return phantomFromJson(JsonFields<PhantomError>(source).parse(text), source, "");
}

Phantom phantomFromJson(const nlohmann::json& doc, const std::string& source,
                        const std::string& prefix) {
  const Fields f(source, prefix);
  f.object(doc, "");
  f.onlyKeys(doc, "",
             {"version", "name", "needle", "template", "bevel", "layers", "targets", "organs",
              "tissue_model", "solver", "description", "background", "planning", "motion"});
  f.formatVersion(doc, "version", kPhantomFormatVersion, /*absent_means=*/1);
  Phantom p;
  p.name = f.string(doc, "", "name", "unnamed phantom");
  p.description = f.string(doc, "", "description", "");

  // Needle.
  readRecord(f, f.object(f.member(doc, "", "needle"), "needle"), "needle", needleFields(),
             p.scene.needle);

  // Template (optional: absent means no template).
  if (doc.contains("template")) {
    readRecord(f, f.object(doc["template"], "template"), "template", templateFields(),
               p.scene.needle_template);
  } else {
    p.scene.needle_template.enabled = false;
  }

  // Bevel (optional: defaults of MODEL.md §5), tissue-model constants and solver settings
  // (optional).
  if (doc.contains("bevel")) {
    readRecord(f, f.object(doc["bevel"], "bevel"), "bevel", bevelFields(), p.scene.bevel);
  }
  TissueParams& tissue = p.scene.tissue;
  if (doc.contains("tissue_model")) {
    readRecord(f, f.object(doc["tissue_model"], "tissue_model"), "tissue_model",
               tissueModelFields(), tissue);
  }
  if (doc.contains("solver")) {
    readRecord(f, f.object(doc["solver"], "solver"), "solver", solverFields(), p.scene.solver);
  }

  // Layers.
  const json& lj = f.array(doc, "", "layers");
  if (lj.empty()) f.fail("layers", "at least one tissue layer is required");
  for (std::size_t i = 0; i < lj.size(); ++i) {
    const std::string at = Fields::index("layers", i);
    const json& l = f.object(lj[i], at);
    Layer layer;
    layer.name = "layer " + std::to_string(i);  // unless named
    readRecord(f, l, at, layerFields(), layer);
    tissue.layers.push_back(layer);
  }
  p.scene.motion = motionFromJson(doc, f);  // tissue motion (optional; io/motion_json.h)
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
    f.onlyKeys(bj, "background", {"file", "pixel_spacing_mm", "origin_mm", "opacity", "frame"});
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
    if (bj.contains("frame")) {
      const json& v = bj["frame"];
      if (!v.is_number_integer()) f.fail("background.frame", "expected a whole number (frames count from 0)");
      const auto frame = v.get<std::int64_t>();
      if (frame < 0 || frame > kMaxBackgroundFrame) {
        f.fail("background.frame", std::to_string(frame) + " is outside [0, " + std::to_string(kMaxBackgroundFrame) + "]");
      }
      bg.frame = static_cast<int>(frame);
    }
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
  const std::string text = readFileOr<PhantomError>(file);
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
  doc["needle"] = recordJson(s.needle, needleFields());
  doc["template"] = recordJson(s.needle_template, templateFields());
  doc["bevel"] = recordJson(s.bevel, bevelFields());
  doc["tissue_model"] = recordJson(s.tissue, tissueModelFields());
  doc["solver"] = recordJson(s.solver, solverFields());
  json layers = json::array();
  for (const Layer& l : s.tissue.layers) layers.push_back(recordJson(l, layerFields()));
  doc["layers"] = layers;
  if (!s.motion.empty()) doc["motion"] = motionJson(s.motion);  // only when the tissue moves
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
    if (b.frame != 0) bj["frame"] = b.frame;  // only a multi-frame file's: older files stay as they were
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
