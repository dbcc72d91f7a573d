#include "phantom/plan_safety.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace needlelab {

TemplateHole templateHole(const TemplateParams& t, double y_entry_mm) {
  const double k = (y_entry_mm - t.reference_row_y_mm) / t.hole_pitch_mm;
  // Round half down: a tie goes to the lower row.
  const double row = std::ceil(k - 0.5);
  TemplateHole h;
  h.row = static_cast<int>(row);
  h.offset_mm = y_entry_mm - templateHoleCentreMm(t, h.row);
  return h;
}

double templateHoleCentreMm(const TemplateParams& t, int row) {
  return t.reference_row_y_mm + static_cast<double>(row) * t.hole_pitch_mm;
}

std::string templateHoleName(const TemplateHole& hole, double on_hole_mm) {
  std::ostringstream s;
  s << "row " << (hole.row < 0 ? "\u2212" : "") << std::abs(hole.row);
  if (std::abs(hole.offset_mm) > on_hole_mm) {
    s << ' ' << (hole.offset_mm < 0 ? "\u2212" : "+") << std::fixed << std::setprecision(2)
      << std::abs(hole.offset_mm) << " mm";
  }
  return s.str();
}

namespace {

using Point = std::array<double, 2>;

double pointSegmentDistance(const Point& p, const Point& a, const Point& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

double cross(const Point& o, const Point& a, const Point& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

bool segmentsCross(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

double segmentSegmentDistance(const Point& a, const Point& b, const Point& c, const Point& d) {
  if (segmentsCross(a, b, c, d)) return 0.0;
  return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d),
                   pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)});
}

/// Distance from the segment a–b to the organ: 0 if it enters it.
double segmentOrganDistance(const Polyline& polygon, const Point& a, const Point& b) {
  if (insidePolygon(polygon, a[0], a[1]) || insidePolygon(polygon, b[0], b[1])) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    d = std::min(d, segmentSegmentDistance(a, b, polygon[i], polygon[(i + 1) % polygon.size()]));
  }
  return d;
}


}  // namespace

bool insidePolygon(const Polyline& polygon, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Point& a = polygon[i];
    const Point& b = polygon[j];
    if (pointSegmentDistance({x, y}, a, b) == 0.0) return true;  // on the boundary
    if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
  }
  return inside;
}

double distanceToPolygon(const Polyline& polygon, double x, double y) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    d = std::min(d, pointSegmentDistance({x, y}, polygon[i], polygon[(i + 1) % polygon.size()]));
  }
  return d;
}

std::vector<OrganProximity> organsNear(const Phantom& phantom, const Polyline& path, double margin_mm) {
  std::vector<OrganProximity> out;
  if (path.size() < 2) return out;
  for (const Organ& organ : phantom.organs) {
    if (!organ.at_risk || organ.outline_mm.size() < 3) continue;
    // The organ's box grown by the margin: a segment outside it is farther than the margin.
    double x0 = organ.outline_mm[0][0], x1 = x0, y0 = organ.outline_mm[0][1], y1 = y0;
    for (const Point& q : organ.outline_mm) {
      x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
    }
    x0 -= margin_mm, x1 += margin_mm, y0 -= margin_mm, y1 += margin_mm;
    bool open = false;
    for (std::size_t s = 0; s + 1 < path.size(); ++s) {
      const Point& a = path[s];
      const Point& b = path[s + 1];
      const bool outside_box = std::max(a[0], b[0]) < x0 || std::min(a[0], b[0]) > x1 ||
                               std::max(a[1], b[1]) < y0 || std::min(a[1], b[1]) > y1;
      const double d = outside_box ? std::numeric_limits<double>::infinity()
                                   : segmentOrganDistance(organ.outline_mm, a, b);
      if (d <= margin_mm) {
        if (!open) {
          out.push_back({organ.name, d, std::min(path[s][0], path[s + 1][0]),
                         std::max(path[s][0], path[s + 1][0]), s, s});
          open = true;
        }
        OrganProximity& p = out.back();
        p.distance_mm = std::min(p.distance_mm, d);
        p.x_from_mm = std::min({p.x_from_mm, path[s][0], path[s + 1][0]});
        p.x_to_mm = std::max({p.x_to_mm, path[s][0], path[s + 1][0]});
        p.last_segment = s;
      } else {
        open = false;
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const OrganProximity& a, const OrganProximity& b) { return a.first_segment < b.first_segment; });
  return out;
}

const Organ* biopsyOrgan(const Phantom& phantom) {
  for (const Organ& o : phantom.organs) {
    if (o.biopsy) return &o;
  }
  return nullptr;
}

namespace {
constexpr const char* kEnters = "enters %1 (x %2\u2013%3 mm)";           // organ, from, to
constexpr const char* kPasses = "passes %1 mm from %2 (x %3\u2013%4 mm)";  // distance, organ, from, to
constexpr const char* kOutside = "outside the %1 (the biopsy organ), %2 mm from it";  // organ, distance
}  // namespace

std::string proximityText(const OrganProximity& p, const Words& w) {
  if (p.distance_mm == 0.0) return w.say(kEnters, {p.organ, w.num(p.x_from_mm, 1), w.num(p.x_to_mm, 1)});
  return w.say(kPasses, {w.num(p.distance_mm, 1), p.organ, w.num(p.x_from_mm, 1), w.num(p.x_to_mm, 1)});
}

std::string warningText(const TargetWarning& warning, const Words& w) {
  if (warning.outside_biopsy_organ) return w.say(kOutside, {warning.near.organ, w.num(warning.near.distance_mm, 1)});
  return proximityText(warning.near, w);
}

std::vector<const char*> planSafetyWords() { return {kEnters, kPasses, kOutside}; }

std::vector<TargetWarning> targetWarnings(const Phantom& phantom, const Target& target,
                                          const Polyline& planned_path, double margin_mm) {
  std::vector<TargetWarning> out;
  if (const Organ* b = biopsyOrgan(phantom); b && !insidePolygon(b->outline_mm, target.depth_mm, target.y_mm)) {
    TargetWarning w;
    w.outside_biopsy_organ = true;
    w.near.organ = b->name;
    w.near.distance_mm = distanceToPolygon(b->outline_mm, target.depth_mm, target.y_mm);
    out.push_back(w);
  }
  for (const OrganProximity& p : organsNear(phantom, planned_path, margin_mm)) out.push_back({false, p});
  return out;
}

}  // namespace needlelab
