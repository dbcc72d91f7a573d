#pragma once

#include <string>

#include "study/plan_report.h"

namespace needlelab {

/// The plan report's rows as CSV (plan.csv, beside the PDF): one row per target, the columns
/// of the PDF's table; numbers to 8 significant digits, text quoted.
[[nodiscard]] std::string planReportCsv(const PlanReport& report);

}  // namespace needlelab
