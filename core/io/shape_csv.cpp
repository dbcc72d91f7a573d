#include "io/shape_csv.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace needlelab {

namespace {

std::string csvNumber(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

}  // namespace

std::string shapeCsv(const NeedleShape& sh) {
  std::ostringstream csv;
  csv << "x_mm,y_mm,slope,rest_y_mm,force_n_per_mm,stretch\n";
  for (std::size_t i = 0; i < sh.x_mm.size(); ++i) {
    csv << csvNumber(sh.x_mm[i]) << ',' << csvNumber(sh.y_mm[i]) << ',' << csvNumber(sh.slope[i])
        << ',' << csvNumber(sh.rest_y_mm[i]) << ',' << csvNumber(sh.force_n_per_mm[i]) << ','
        << csvNumber(sh.stretch[i]) << '\n';
  }
  return csv.str();
}

}  // namespace needlelab
