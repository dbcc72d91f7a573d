#pragma once

#include <cstddef>
#include <vector>

namespace needlelab {

/// One contact point of the cut path: tissue at x rests at lateral position r.
struct ContactPoint {
  double x_mm;
  double r_mm;

  bool operator==(const ContactPoint&) const = default;
};

/// The path the tip has cut (tissue memory, MODEL.md §5): contact points ordered by x,
/// interpolated linearly; constant before the first point. Empty before the tip has entered.
class RestPath {
 public:
  [[nodiscard]] bool empty() const { return points_.empty(); }
  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] const std::vector<ContactPoint>& points() const { return points_; }
  [[nodiscard]] const ContactPoint& last() const { return points_.back(); }

  /// x of the newest contact point, the end of the cut tissue (x_c,max). Requires !empty().
  [[nodiscard]] double cutEndMm() const { return points_.back().x_mm; }

  /// Rest position r(x), linear between points. Requires !empty().
  [[nodiscard]] double restAt(double x_mm) const;

  /// Slope dr/dx at x (of the segment containing x; 0 before the first and after the last).
  [[nodiscard]] double slopeAt(double x_mm) const;

  /// Slopes of the path just left and just right of x: equal except within `tol` of a
  /// contact point, where the path has a kink (0 beyond the ends, where r is constant).
  struct SideSlopes {
    double left = 0.0;
    double right = 0.0;
  };
  [[nodiscard]] SideSlopes sideSlopesAt(double x_mm, double tol) const;

  /// Appends a point; x must not decrease.
  void append(ContactPoint p) { points_.push_back(p); }

  /// Removes every point with x > x_mm (retraction).
  void truncateBeyond(double x_mm);
  /// Moves contact point i laterally by dr (the tissue that holds it moved); allocates nothing.
  void shiftLateral(std::size_t i, double dr_mm) { points_[i].r_mm += dr_mm; }

  void clear() { points_.clear(); }
  void reserve(std::size_t n) { points_.reserve(n); }
  [[nodiscard]] std::size_t capacity() const { return points_.capacity(); }

  /// Index of the segment [i, i+1] that contains x (clamped to the valid range).
  [[nodiscard]] std::size_t segmentIndex(double x_mm) const;

 private:
  std::vector<ContactPoint> points_;
};

}  // namespace needlelab
