#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "calibrate/measurements.h"
#include "sim/scene.h"

namespace needlelab {

/// A malformed measurement file; what() names the file, line and reason.
class MeasurementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest lateral position (y, y_entry) and slope a measurement may have: a needle that
/// moved further than 10 cm sideways, or steeper than 45°, is not a measurement of this
/// model (phantoms/measurements/README.md).
inline constexpr double kMaxLateralMm = 100.0;
inline constexpr double kMaxSlope = 1.0;

/// CSV text as the parsers read it: without a UTF-8 byte-order mark, with CRLF and CR line
/// endings turned into LF.
[[nodiscard]] std::string normalizedCsvText(const std::string& text);

/// Parses a CSV file of measurements (format: phantoms/measurements/README.md): columns
/// depth_mm and y_mm, optionally x_mm (shape points along the needle at that depth,
/// otherwise tip positions), slope (tip, dy/dx), insertion (an integer grouping points into
/// insertions) and y_entry_mm. Validates against the scene (depths inside the tissue, x on
/// the needle and not beyond the tip). Throws MeasurementError.
[[nodiscard]] MeasurementSet parseMeasurements(const std::string& text, const std::string& source,
                                               const Scene& scene);
[[nodiscard]] MeasurementSet loadMeasurements(const std::filesystem::path& file, const Scene& scene);

/// The measurements as CSV text that parseMeasurements reads back equal (lines aside).
[[nodiscard]] std::string measurementsToCsv(const MeasurementSet& set);

}  // namespace needlelab
