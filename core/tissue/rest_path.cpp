#include "tissue/rest_path.h"

#include <algorithm>

namespace needlelab {

std::size_t RestPath::segmentIndex(double x_mm) const {
  // First point with x > x_mm; the segment starts one before it.
  const auto it = std::upper_bound(points_.begin(), points_.end(), x_mm,
                                   [](double x, const ContactPoint& p) { return x < p.x_mm; });
  const std::size_t after = static_cast<std::size_t>(it - points_.begin());
  if (after == 0) return 0;
  return std::min(after - 1, points_.size() >= 2 ? points_.size() - 2 : 0);
}

double RestPath::restAt(double x_mm) const {
  if (points_.size() == 1 || x_mm <= points_.front().x_mm) return points_.front().r_mm;
  if (x_mm >= points_.back().x_mm) return points_.back().r_mm;
  const std::size_t i = segmentIndex(x_mm);
  const ContactPoint& a = points_[i];
  const ContactPoint& b = points_[i + 1];
  const double dx = b.x_mm - a.x_mm;
  if (dx <= 0.0) return b.r_mm;
  return a.r_mm + (b.r_mm - a.r_mm) * (x_mm - a.x_mm) / dx;
}

double RestPath::slopeAt(double x_mm) const {
  if (points_.size() < 2 || x_mm < points_.front().x_mm || x_mm > points_.back().x_mm) return 0.0;
  const std::size_t i = segmentIndex(x_mm);
  const double dx = points_[i + 1].x_mm - points_[i].x_mm;
  return dx > 0.0 ? (points_[i + 1].r_mm - points_[i].r_mm) / dx : 0.0;
}

RestPath::SideSlopes RestPath::sideSlopesAt(double x_mm, double tol) const {
  // Slope of segment [i, i + 1], 0 outside the path (constant beyond its ends).
  auto segmentSlope = [this](std::ptrdiff_t i) {
    if (i < 0 || i + 1 >= static_cast<std::ptrdiff_t>(points_.size())) return 0.0;
    const double dx = points_[i + 1].x_mm - points_[i].x_mm;
    return dx > 0.0 ? (points_[i + 1].r_mm - points_[i].r_mm) / dx : 0.0;
  };
  if (points_.empty()) return {};
  // The contact point at or below x, and the one above.
  const auto it = std::upper_bound(points_.begin(), points_.end(), x_mm,
                                   [](double x, const ContactPoint& p) { return x < p.x_mm; });
  const std::ptrdiff_t above = it - points_.begin();
  const std::ptrdiff_t below = above - 1;
  if (below >= 0 && x_mm - points_[below].x_mm <= tol) {
    return {segmentSlope(below - 1), segmentSlope(below)};
  }
  if (above < static_cast<std::ptrdiff_t>(points_.size()) && points_[above].x_mm - x_mm <= tol) {
    return {segmentSlope(above - 1), segmentSlope(above)};
  }
  return {segmentSlope(below), segmentSlope(below)};
}

void RestPath::truncateBeyond(double x_mm) {
  while (!points_.empty() && points_.back().x_mm > x_mm) points_.pop_back();
}

}  // namespace needlelab
