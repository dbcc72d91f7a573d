#include "io/calibration_report.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace needlelab {

std::string calibrationReportText(const CalibrationReport& r, bool with_rows) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4);
  s << "Calibration: " << r.stop_reason << " after " << r.iterations << " iterations ("
    << r.evaluations << " simulated data sets; loss " << r.loss << ")\n";
  s << "deflection residual RMS " << r.rms_before_mm << " mm -> " << r.rms_after_mm
    << " mm; max " << r.max_before_mm << " mm -> " << r.max_after_mm << " mm\n\n";
  s << "parameter        initial        fitted      std.error  unit\n";
  for (const ParameterEstimate& p : r.parameters) {
    s << std::left << std::setw(14) << p.name << std::right << std::setw(12) << p.initial
      << std::setw(14) << p.value << std::setw(14) << p.std_error << "  " << p.unit
      << (p.identifiable ? "" : "  NOT IDENTIFIABLE") << '\n';
  }
  for (const std::string& w : r.warnings) s << "warning: " << w << '\n';
  if (!with_rows) {
    s << "\n(the residuals of the " << r.rows.size() << " measurements are not listed)\n";
    return s.str();
  }
  s << "\nline  depth_mm      x_mm  measured_mm  before_mm  after_mm  residual_after_mm\n";
  for (const ResidualRow& row : r.rows) {
    s << std::setw(4) << row.line << std::setw(10) << row.depth_mm << std::setw(10) << row.x_mm
      << std::setw(13) << row.measured_mm << std::setw(11) << row.simulated_before_mm
      << std::setw(10) << row.simulated_after_mm << std::setw(19)
      << row.simulated_after_mm - row.measured_mm << '\n';
  }
  return s.str();
}

nlohmann::json calibrationReportJson(const CalibrationReport& r) {
  nlohmann::json j;
  j["converged"] = r.converged;
  j["cancelled"] = r.cancelled;
  j["stop_reason"] = r.stop_reason;
  j["loss"] = r.loss;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["residual_rms_before_mm"] = r.rms_before_mm;
  j["residual_max_before_mm"] = r.max_before_mm;
  j["residual_rms_after_mm"] = r.rms_after_mm;
  j["residual_max_after_mm"] = r.max_after_mm;
  nlohmann::json params = nlohmann::json::array();
  for (const ParameterEstimate& p : r.parameters) {
    params.push_back({{"name", p.name}, {"unit", p.unit}, {"initial", p.initial}, {"value", p.value},
                      {"std_error", std::isfinite(p.std_error) ? nlohmann::json(p.std_error) : nlohmann::json()},
                      {"identifiable", p.identifiable}});
  }
  j["parameters"] = params;
  j["warnings"] = r.warnings;
  nlohmann::json rows = nlohmann::json::array();
  for (const ResidualRow& row : r.rows) {
    rows.push_back({{"line", row.line}, {"depth_mm", row.depth_mm}, {"x_mm", row.x_mm},
                    {"measured_mm", row.measured_mm}, {"simulated_before_mm", row.simulated_before_mm},
                    {"simulated_after_mm", row.simulated_after_mm},
                    {"residual_after_mm", row.simulated_after_mm - row.measured_mm}});
  }
  j["residuals"] = rows;
  return j;
}

}  // namespace needlelab
