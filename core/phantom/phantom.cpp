#include "phantom/phantom.h"

#include <cmath>
#include <set>

namespace needlelab {

const Target* Phantom::findTarget(int id) const {
  for (const Target& t : targets) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

std::string validateTargets(const Scene& scene, const std::vector<Target>& targets) {
  const std::vector<Layer>& layers = scene.tissue.layers;
  const double tissue_end = layers.empty() ? 0.0 : layers.back().x_end_mm;
  if (targets.size() > kMaxTargets) {
    return "targets: " + std::to_string(targets.size()) + " targets, more than the limit of " +
           std::to_string(kMaxTargets);
  }
  std::set<int> ids;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Target& t = targets[i];
    const std::string at = "targets[" + std::to_string(i) + "]";
    if (!ids.insert(t.id).second) return at + ".id: duplicate target id " + std::to_string(t.id);
    if (!std::isfinite(t.depth_mm) || !std::isfinite(t.y_mm)) {
      return at + ": depth_mm and y_mm must be finite numbers";
    }
    if (t.depth_mm <= 0.0 || t.depth_mm >= tissue_end || scene.tissue.layerAt(t.depth_mm) < 0) {
      return at + ".depth_mm: target " + std::to_string(t.id) + " at " +
             std::to_string(t.depth_mm) + " mm lies outside the tissue (tissue spans 0 to " +
             std::to_string(tissue_end) + " mm)";
    }
  }
  return {};
}

std::array<double, 2> backgroundPixelToMm(const BackgroundImage& b, double i, double j) {
  return {b.origin_mm[0] + i * b.pixel_spacing_mm[0], b.origin_mm[1] - j * b.pixel_spacing_mm[1]};
}

}  // namespace needlelab
