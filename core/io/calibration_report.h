#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "calibrate/calibrate.h"

namespace needlelab {

/// The calibration report for people: parameters with standard errors, warnings and every
/// measurement's residual (calibration.txt).
[[nodiscard]] std::string calibrationReportText(const CalibrationReport& report);
/// The same as JSON for scripts (calibration.json).
[[nodiscard]] nlohmann::json calibrationReportJson(const CalibrationReport& report);

}  // namespace needlelab
