#pragma once

// What a plan is checked against besides the mechanics: the physical template's holes and
// the organs at risk (issue "Plans on real images, a plan report, organs at risk").

#include <array>
#include <string>
#include <vector>

#include "phantom/phantom.h"
#include "words.h"

namespace needlelab {

/// The template hole of an entry offset: entry = reference_row_y + row·pitch + offset_mm,
/// |offset_mm| ≤ pitch / 2, the nearest hole (a tie, offset +pitch/2, goes to the lower
/// row: the same rule for the hole shown and for a plan entering through it).
struct TemplateHole {
  int row = 0;
  double offset_mm = 0.0;

  bool operator==(const TemplateHole&) const = default;
};
[[nodiscard]] TemplateHole templateHole(const TemplateParams& t, double y_entry_mm);
/// The centre of the hole, mm: reference_row_y_mm + row·hole_pitch_mm.
[[nodiscard]] double templateHoleCentreMm(const TemplateParams& t, int row);
/// "row 3", "row −2", and "row 3 +0.48 mm" when the entry falls between holes (offset above
/// `on_hole_mm`, default 0.005 mm: closer than that the needle goes through the hole).
[[nodiscard]] std::string templateHoleName(const TemplateHole& hole, double on_hole_mm = 0.005);

/// The default margin around an organ at risk, mm (a setting in the window, --margin in
/// the command line). 2 mm: the order of a needle's diameter plus the sensing error.
inline constexpr double kDefaultOrganMarginMm = 2.0;

using Polyline = std::vector<std::array<double, 2>>;

/// A stretch of a path (the planned tip path or the needle) within the margin of an organ at
/// risk, or inside it.
struct OrganProximity {
  std::string organ;
  double distance_mm = 0.0;    ///< Closest approach (0: the path enters the organ).
  double x_from_mm = 0.0;      ///< The stretch of the path within the margin, along x.
  double x_to_mm = 0.0;
  std::size_t first_segment = 0, last_segment = 0;  ///< Segments [first, last] of the path.

  bool operator==(const OrganProximity&) const = default;
};

/// Every stretch of `path` within `margin_mm` of an organ marked at_risk (one per organ
/// and contiguous stretch), in path order.
[[nodiscard]] std::vector<OrganProximity> organsNear(const Phantom& phantom, const Polyline& path,
                                                     double margin_mm);

/// Whether the point lies inside the closed polygon (boundary counts as inside).
[[nodiscard]] bool insidePolygon(const Polyline& polygon, double x, double y);
/// Distance from the point to the closed polygon's boundary.
[[nodiscard]] double distanceToPolygon(const Polyline& polygon, double x, double y);

/// The organ marked biopsy, or nullptr.
[[nodiscard]] const Organ* biopsyOrgan(const Phantom& phantom);

/// One warning for people: "passes 1.2 mm from urethra (x 35.0–52.0 mm)", "enters rectum
/// (x …)"; in English unless `words` says otherwise.
[[nodiscard]] std::string proximityText(const OrganProximity& p, const Words& words = {});

/// A warning about a target: its planned path near an organ at risk (`near`), or the target
/// outside the biopsy organ (`near.organ` that organ, `near.distance_mm` how far outside).
struct TargetWarning {
  bool outside_biopsy_organ = false;
  OrganProximity near;

  bool operator==(const TargetWarning&) const = default;
};
/// "outside the prostate (the biopsy organ), 3.1 mm from it", or proximityText's sentence.
[[nodiscard]] std::string warningText(const TargetWarning& w, const Words& words = {});
/// The warnings of a target and its planned tip path (from the skin to the target).
[[nodiscard]] std::vector<TargetWarning> targetWarnings(const Phantom& phantom, const Target& target,
                                                        const Polyline& planned_path, double margin_mm);
/// Every text the sentences above pass through Words::say, for translators.
[[nodiscard]] std::vector<const char*> planSafetyWords();

}  // namespace needlelab
