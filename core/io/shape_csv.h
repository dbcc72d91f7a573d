#pragma once

#include <string>

#include "sim/needle_model.h"

namespace needlelab {

/// The needle's shape at the nodes as CSV: x_mm,y_mm,slope,rest_y_mm,force_n_per_mm,stretch
/// (rest_y_mm empty where no tissue has been cut).
[[nodiscard]] std::string shapeCsv(const NeedleShape& shape);

}  // namespace needlelab
