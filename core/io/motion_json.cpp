#include "io/motion_json.h"

#include "io/phantom_file.h"

namespace needlelab {

using nlohmann::json;

std::vector<LayerMotion> motionFromJson(const json& doc, const JsonFields<PhantomError>& f) {
  std::vector<LayerMotion> out;
  if (!doc.contains("motion")) return out;
  const json& mj = f.array(doc, "", "motion");
  if (mj.size() > kMaxLayers) f.fail("motion", "more entries than layers can move");
  for (std::size_t i = 0; i < mj.size(); ++i) {
    const std::string at = JsonFields<PhantomError>::index("motion", i);
    const json& m = f.object(mj[i], at);
    f.onlyKeys(m, at, {"layer", "lateral_mm", "axial_mm", "from_depth_mm", "to_depth_mm", "support_n_per_mm"});
    LayerMotion lm;
    lm.layer = f.string(m, at, "layer");
    lm.lateral_mm = f.number(m, at, "lateral_mm", 0.0);
    lm.axial_mm = f.number(m, at, "axial_mm", 0.0);
    lm.from_depth_mm = f.number(m, at, "from_depth_mm", 0.0);
    lm.to_depth_mm = f.number(m, at, "to_depth_mm", 0.0);
    if (m.contains("support_n_per_mm")) {
      if (m.contains("lateral_mm")) {
        f.fail(JsonFields<PhantomError>::join(at, "support_n_per_mm"),
               "a supported layer's lateral displacement is solved from the needle's force: give "
               "lateral_mm or support_n_per_mm, not both");
      }
      lm.support_n_per_mm = f.number(m, at, "support_n_per_mm");
    }
    out.push_back(lm);
  }
  return out;
}

json motionJson(const std::vector<LayerMotion>& motion) {
  json out = json::array();
  for (const LayerMotion& m : motion) {
    json e = {{"layer", m.layer}, {"axial_mm", m.axial_mm}, {"from_depth_mm", m.from_depth_mm},
              {"to_depth_mm", m.to_depth_mm}};
    if (m.supported()) {
      e["support_n_per_mm"] = *m.support_n_per_mm;  // instead of lateral_mm
    } else {
      e["lateral_mm"] = m.lateral_mm;
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace needlelab
