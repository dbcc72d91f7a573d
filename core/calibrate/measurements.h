#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace needlelab {

/// One measured point of a straight (unmanipulated) insertion.
struct Measurement {
  int line = 0;               ///< Line in the CSV file (1-based, header is line 1).
  int insertion = 0;          ///< Which insertion it belongs to.
  double y_entry_mm = 0.0;    ///< Entry offset of that insertion.
  double depth_mm = 0.0;      ///< Tip depth when measured.
  bool has_x = false;         ///< Shape point at x_mm (otherwise the tip).
  double x_mm = 0.0;
  double y_mm = 0.0;
  bool has_slope = false;     ///< Tip slope dy/dx measured too.
  double slope = 0.0;
};

/// A CSV file of measurements: columns depth_mm and y_mm, optionally x_mm (shape points
/// along the needle at that depth, otherwise tip positions), slope (tip, dy/dx),
/// insertion (an integer grouping points into insertions) and y_entry_mm.
struct MeasurementSet {
  std::string source;
  std::vector<Measurement> points;
};

/// A malformed measurement file; what() names the file, line and reason.
class MeasurementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses and validates against the scene (depths inside the tissue, x on the needle and
/// not beyond the tip). Throws MeasurementError.
[[nodiscard]] MeasurementSet parseMeasurements(const std::string& text, const std::string& source,
                                               const Scene& scene);
[[nodiscard]] MeasurementSet loadMeasurements(const std::filesystem::path& file, const Scene& scene);

}  // namespace needlelab
