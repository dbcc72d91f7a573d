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
    f.onlyKeys(m, at, {"layer", "lateral_mm", "axial_mm", "from_depth_mm", "to_depth_mm"});
    LayerMotion lm;
    lm.layer = f.string(m, at, "layer");
    lm.lateral_mm = f.number(m, at, "lateral_mm", 0.0);
    lm.axial_mm = f.number(m, at, "axial_mm", 0.0);
    lm.from_depth_mm = f.number(m, at, "from_depth_mm", 0.0);
    lm.to_depth_mm = f.number(m, at, "to_depth_mm", 0.0);
    out.push_back(lm);
  }
  return out;
}

json motionJson(const std::vector<LayerMotion>& motion) {
  json out = json::array();
  for (const LayerMotion& m : motion) {
    out.push_back({{"layer", m.layer},
                   {"lateral_mm", m.lateral_mm},
                   {"axial_mm", m.axial_mm},
                   {"from_depth_mm", m.from_depth_mm},
                   {"to_depth_mm", m.to_depth_mm}});
  }
  return out;
}

}  // namespace needlelab
