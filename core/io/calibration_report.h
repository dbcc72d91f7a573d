#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "calibrate/calibrate.h"

namespace needlelab {

/// The calibration report for people: parameters with standard errors, warnings and every
/// measurement's residual (calibration.txt); without the residual table when `with_rows` is
/// false (`calibrate --quiet`), a line saying how many rows were left out instead.
[[nodiscard]] std::string calibrationReportText(const CalibrationReport& report,
                                                bool with_rows = true);
/// The same as JSON for scripts (calibration.json).
[[nodiscard]] nlohmann::json calibrationReportJson(const CalibrationReport& report);

}  // namespace needlelab
