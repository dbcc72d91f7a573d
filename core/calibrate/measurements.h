#pragma once

#include <string>
#include <vector>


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

  bool operator==(const Measurement&) const = default;
};

/// Measured straight insertions (read from CSV by io/measurements_csv.h): tip positions, or
/// shape points along the needle, grouped into insertions.
struct MeasurementSet {
  std::string source;
  std::vector<Measurement> points;

  bool operator==(const MeasurementSet&) const = default;
};

}  // namespace needlelab
