#include "phantom/phantom.h"

#include <cmath>
#include <set>
#include <sstream>

#include "count_limits.h"
#include "refusal_words.h"
#include "words.h"

namespace needlelab {

namespace {

// The reasons validateTargets and validateBackground give (refusal_words.h).
constexpr const char* kDuplicateId = "duplicate target id %1";
constexpr const char* kTargetNotFinite = "depth_mm and y_mm must be finite numbers";
constexpr const char* kOutsideTissue = "%1 mm lies outside the tissue (tissue spans 0 to %2 mm)";
constexpr const char* kNoFile = "empty";

}  // namespace

const char* entryModeName(EntryMode mode) { return mode == EntryMode::kHole ? "hole" : "free"; }

std::optional<EntryMode> parseEntryMode(const std::string& name) {
  if (name == "free") return EntryMode::kFree;
  if (name == "hole") return EntryMode::kHole;
  return std::nullopt;
}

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
    return "targets: " + overLimit(targets.size(), "targets", kMaxTargets);
  }
  std::set<int> ids;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Target& t = targets[i];
    const std::string at = "targets[" + std::to_string(i) + "]";
    if (!ids.insert(t.id).second) return at + ".id: " + refusal(kDuplicateId, {std::to_string(t.id)});
    if (!std::isfinite(t.depth_mm) || !std::isfinite(t.y_mm)) {
      return at + ": " + refusal(kTargetNotFinite);
    }
    if (t.y_mm < kRanges.lateral_mm.min || t.y_mm > kRanges.lateral_mm.max) {
      std::ostringstream m;
      m << at << ".y_mm: target " << t.id << " at " << t.y_mm << " mm is outside ["
        << kRanges.lateral_mm.min << ", " << kRanges.lateral_mm.max << "]"
        << kRanges.lateral_mm.unit << " (" << kRanges.lateral_mm.why << ")";
      return m.str();
    }
    if (t.depth_mm <= 0.0 || t.depth_mm >= tissue_end || scene.tissue.layerAt(t.depth_mm) < 0) {
      return at + ".depth_mm: target " + std::to_string(t.id) + " at " +
             refusal(kOutsideTissue, {std::to_string(t.depth_mm), std::to_string(tissue_end)});
    }
  }
  return {};
}

std::array<double, 2> backgroundPixelToMm(const BackgroundImage& b, double i, double j) {
  return {b.origin_mm[0] + i * b.pixel_spacing_mm[0], b.origin_mm[1] - j * b.pixel_spacing_mm[1]};
}

std::string validateBackground(const BackgroundImage& b) {
  if (b.file.empty()) return std::string("background.file: ") + kNoFile;
  auto range = [](const std::string& field, double v, double lo, double hi, const char* unit) {
    if (std::isfinite(v) && v >= lo && v <= hi) return std::string();
    std::ostringstream m;
    m << field << ": " << v << unit << " is outside [" << lo << ", " << hi << "]" << unit;
    return m.str();
  };
  // (Field names spelled out: GCC 12 warns falsely on "[" + std::to_string(k) + "]" at -O3.)
  const char* const spacing_field[2] = {"background.pixel_spacing_mm[0]", "background.pixel_spacing_mm[1]"};
  const char* const origin_field[2] = {"background.origin_mm[0]", "background.origin_mm[1]"};
  for (int k = 0; k < 2; ++k) {
    if (b.has_spacing) {
      if (std::string e = range(spacing_field[k], b.pixel_spacing_mm[k], 1e-4, 100.0, " mm"); !e.empty()) return e;
    }
    if (std::string e = range(origin_field[k], b.origin_mm[k], -1e4, 1e4, " mm"); !e.empty()) return e;
  }
  if (std::string e = range("background.opacity", b.opacity, 0.0, 1.0, ""); !e.empty()) return e;
  if (b.frame < 0 || b.frame > kMaxBackgroundFrame) {
    return "background.frame: " + std::to_string(b.frame) + " is outside [0, " + std::to_string(kMaxBackgroundFrame) + "]";
  }
  return {};
}

std::vector<const char*> phantomRefusalWords() {
  return {kDuplicateId, kTargetNotFinite, kOutsideTissue, kNoFile, kRanges.lateral_mm.why};
}

}  // namespace needlelab
