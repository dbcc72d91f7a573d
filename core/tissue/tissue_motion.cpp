#include "tissue/tissue_motion.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

namespace needlelab {

std::uint64_t nextMotionSerial() {
  static std::atomic<std::uint64_t> serial{0};
  return ++serial;
}

namespace {

std::uint64_t nextSerial() { return nextMotionSerial(); }

int layerIndex(const std::vector<Layer>& layers, const std::string& name) {
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int layerHoldingMm(const std::vector<Layer>& layers, double x) {
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = layers[i];
    if (x < l.x_start_mm) continue;
    if (x < l.x_end_mm) return static_cast<int>(i);
    if (x == l.x_end_mm && (i + 1 == layers.size() || layers[i + 1].x_start_mm > x)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

namespace {

/// x in [a, b] mapped affinely onto [a2, b2] (a translation when the lengths are equal).
double mapInto(double x, double a, double b, double a2, double b2) {
  if (b2 - a2 == b - a) return x + (a2 - a);
  return a2 + (x - a) * (b2 - a2) / (b - a);
}

}  // namespace

double LayerMotion::ramp(double x_tip_mm) const {
  if (from_depth_mm == 0.0 && to_depth_mm == 0.0) return 1.0;  // displaced from the start
  if (x_tip_mm < from_depth_mm) return 0.0;
  if (x_tip_mm >= to_depth_mm) return 1.0;
  return (x_tip_mm - from_depth_mm) / (to_depth_mm - from_depth_mm);
}

TissueMotionState motionAt(const std::vector<Layer>& planned, const std::vector<LayerMotion>& motion,
                           double x_tip_mm) {
  TissueMotionState out;
  out.layers = planned;
  out.lateral_mm.assign(planned.size(), 0.0);
  out.force_n.assign(planned.size(), 0.0);
  const std::size_t n = planned.size();
  for (const LayerMotion& m : motion) {
    const int i = layerIndex(planned, m.layer);
    if (i < 0) continue;
    const double s = m.ramp(x_tip_mm);
    out.lateral_mm[i] = m.lateral_mm * s;
    const double ax = m.axial_mm * s;
    if (ax == 0.0) continue;
    std::vector<Layer>& l = out.layers;
    l[i].x_start_mm = planned[i].x_start_mm + ax;
    l[i].x_end_mm = planned[i].x_end_mm + ax;
    // The touching neighbours stretch (or shorten) to stay in contact.
    if (i > 0 && planned[i - 1].x_end_mm == planned[i].x_start_mm) l[i - 1].x_end_mm = l[i].x_start_mm;
    if (static_cast<std::size_t>(i) + 1 < n && planned[i + 1].x_start_mm == planned[i].x_end_mm) {
      l[i + 1].x_start_mm = l[i].x_end_mm;
    }
  }
  return out;
}

bool advanceMotion(const std::vector<Layer>& planned, const std::vector<LayerMotion>& motion,
                   double x_tip_mm, TissueMotionState& state, RestPath& path) {
  if (!state.active()) {
    state.layers = planned;
    state.lateral_mm.assign(planned.size(), 0.0);
    state.force_n.assign(planned.size(), 0.0);
    state.serial = nextSerial();
  }
  // Supports only: nothing is prescribed, the equilibrium moves the tissue.
  const bool prescribed = std::any_of(motion.begin(), motion.end(), [](const LayerMotion& m) {
    return m.lateral_mm != 0.0 || m.axial_mm != 0.0;
  });
  if (!prescribed) return false;
  TissueMotionState next = motionAt(planned, motion, x_tip_mm);
  // A supported layer stays where the last equilibrium put it laterally.
  next.force_n = state.force_n;
  for (const LayerMotion& m : motion) {
    if (!m.supported()) continue;
    const int i = layerIndex(planned, m.layer);
    if (i >= 0) next.lateral_mm[i] = state.lateral_mm[i];
  }
  std::vector<char> moved(planned.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < planned.size(); ++i) {
    moved[i] = next.layers[i].x_start_mm != state.layers[i].x_start_mm ||
               next.layers[i].x_end_mm != state.layers[i].x_end_mm ||
               next.lateral_mm[i] != state.lateral_mm[i];
    any = any || moved[i];
  }
  if (!any) return false;
  if (!path.empty()) {
    std::vector<ContactPoint> points = path.points();
    for (ContactPoint& p : points) {
      const int i = layerHoldingMm(state.layers, p.x_mm);
      if (i < 0 || !moved[i]) continue;
      const Layer& a = state.layers[i];
      const Layer& b = next.layers[i];
      p.x_mm = mapInto(p.x_mm, a.x_start_mm, a.x_end_mm, b.x_start_mm, b.x_end_mm);
      p.r_mm += next.lateral_mm[i] - state.lateral_mm[i];
    }
    path.clear();
    for (const ContactPoint& p : points) path.append(p);
  }
  next.serial = nextSerial();
  state = std::move(next);
  return true;
}

std::array<double, 2> movedPoint(const std::vector<Layer>& planned, const TissueMotionState& state,
                                 double x_mm, double y_mm) {
  if (!state.active()) return {x_mm, y_mm};
  const int i = layerHoldingMm(planned, x_mm);
  if (i < 0) return {x_mm, y_mm};
  const Layer& a = planned[i];
  const Layer& b = state.layers[i];
  return {mapInto(x_mm, a.x_start_mm, a.x_end_mm, b.x_start_mm, b.x_end_mm), y_mm + state.lateral_mm[i]};
}

std::vector<LayerShift> layerShifts(const std::vector<Layer>& planned,
                                    const std::vector<LayerMotion>& motion,
                                    const TissueMotionState& state) {
  std::vector<LayerShift> out;
  out.reserve(motion.size());
  for (const LayerMotion& m : motion) {
    LayerShift s;
    s.layer = m.layer;
    const int i = layerIndex(planned, m.layer);
    if (i >= 0 && state.active()) {
      s.lateral_mm = state.lateral_mm[i];
      s.axial_mm = state.layers[i].x_start_mm - planned[i].x_start_mm;
      if (m.supported()) s.force_n = static_cast<std::size_t>(i) < state.force_n.size() ? state.force_n[i] : 0.0;
    } else if (m.supported()) {
      s.force_n = 0.0;
    }
    out.push_back(s);
  }
  return out;
}

std::string validateMotion(const std::vector<Layer>& layers, const std::vector<LayerMotion>& motion) {
  std::ostringstream err;
  err.precision(12);
  std::vector<int> by(layers.size(), -1);  // the motion entry of each layer
  for (std::size_t k = 0; k < motion.size(); ++k) {
    const LayerMotion& m = motion[k];
    const std::string at = "motion[" + std::to_string(k) + "]";
    const int i = layerIndex(layers, m.layer);
    if (i < 0) {
      err << at << ".layer: no layer named '" << m.layer << "' (layers:";
      for (const Layer& l : layers) err << " '" << l.name << "'";
      err << ")";
      return err.str();
    }
    if (by[i] >= 0) {
      err << at << ".layer: layer '" << m.layer << "' is already moved by motion[" << by[i]
          << "] (one entry per layer)";
      return err.str();
    }
    by[i] = static_cast<int>(k);
    const std::pair<const char*, double> values[] = {{"lateral_mm", m.lateral_mm},
                                                     {"axial_mm", m.axial_mm},
                                                     {"from_depth_mm", m.from_depth_mm},
                                                     {"to_depth_mm", m.to_depth_mm}};
    for (const auto& [field, v] : values) {
      if (!std::isfinite(v)) return at + "." + field + ": must be a finite number";
    }
    if (m.supported()) {
      const double stiffness = *m.support_n_per_mm;
      const std::string f = at + ".support_n_per_mm: ";
      if (!std::isfinite(stiffness)) return f + "must be a finite number";
      if (!(stiffness > 0.0) || stiffness > kMaxSupportNPerMm) {
        err << f << stiffness << " N/mm is outside (0, " << kMaxSupportNPerMm
            << "] (a lateral support's stiffness is positive)";
        return err.str();
      }
      if (m.lateral_mm != 0.0) {
        return f + "a supported layer's lateral displacement is solved from the needle's force: "
                   "give lateral_mm or support_n_per_mm, not both";
      }
    }
    for (const auto& [field, v] : {values[0], values[1]}) {
      if (std::abs(v) > kMaxMotionMm) {
        err << at << "." << field << ": " << v << " is outside [-" << kMaxMotionMm << ", "
            << kMaxMotionMm << "] mm (organ motion during a biopsy is centimetres at most)";
        return err.str();
      }
    }
    if (m.from_depth_mm < 0.0 || m.to_depth_mm > 1000.0) {
      err << at << ": from_depth_mm and to_depth_mm must lie in [0, 1000] mm (got "
          << m.from_depth_mm << ", " << m.to_depth_mm << ")";
      return err.str();
    }
    if (m.from_depth_mm > m.to_depth_mm) {
      err << at << ".from_depth_mm: " << m.from_depth_mm << " mm is deeper than to_depth_mm "
          << m.to_depth_mm << " mm (the ramp runs from the shallower depth to the deeper)";
      return err.str();
    }
  }
  // Axial motion of two touching layers would move their shared boundary twice.
  for (std::size_t i = 0; i + 1 < layers.size(); ++i) {
    if (by[i] < 0 || by[i + 1] < 0 || layers[i].x_end_mm != layers[i + 1].x_start_mm) continue;
    if (motion[by[i]].axial_mm != 0.0 && motion[by[i + 1]].axial_mm != 0.0) {
      return "motion[" + std::to_string(by[i + 1]) + "].axial_mm: layers '" + layers[i].name +
             "' and '" + layers[i + 1].name +
             "' touch and both move axially (their shared boundary would move twice)";
    }
  }
  // At full displacement every layer keeps a positive thickness, in order, in the tissue.
  const double deepest = 1e300;
  const TissueMotionState full = motionAt(layers, motion, deepest);
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Layer& l = full.layers[i];
    const bool bad = l.x_start_mm < 0.0 || l.x_end_mm <= l.x_start_mm ||
                     (i > 0 && l.x_start_mm < full.layers[i - 1].x_end_mm);
    if (!bad) continue;
    const int k = by[i] >= 0 ? by[i] : (i > 0 && by[i - 1] >= 0 ? by[i - 1] : (i + 1 < layers.size() ? by[i + 1] : -1));
    err << (k >= 0 ? "motion[" + std::to_string(k) + "].axial_mm" : std::string("motion"))
        << ": at full displacement layer '" << layers[i].name << "' would span [" << l.x_start_mm
        << ", " << l.x_end_mm
        << "] mm (layers must keep a positive thickness, in order, at x >= 0)";
    return err.str();
  }
  return {};
}

}  // namespace needlelab
