#include "io/plan_report_csv.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace needlelab {

namespace {

std::string quoted(std::string text) {
  std::replace(text.begin(), text.end(), '"', '\'');
  return "\"" + text + "\"";
}

}  // namespace

std::string planReportCsv(const PlanReport& report) {
  std::ostringstream s;
  s << "target,name,depth_mm,y_mm,template_hole,hole_row,hole_offset_mm,entry_mm,entry,"
       "straight_error_mm,straight_deflection_mm,"
       "unsteered_error_mm,controller,controller_settings,path_success,path_p_base,path_p_template,"
       "path_min_stretch,"
       "point_success,point_p_base,point_p_template,point_min_stretch,warnings\n";
  s << std::setprecision(8);
  std::string settings;
  for (const auto& [key, text] : settingsDifferingFromKind(report.controller)) {
    settings += (settings.empty() ? "" : "; ") + key + "=" + text;
  }
  for (const PlanReportRow& r : report.rows) {
    std::string warnings;
    for (const TargetWarning& w : r.check.warnings) warnings += (warnings.empty() ? "" : "; ") + warningText(w);
    s << r.target.id << ',' << quoted(r.target.name) << ',' << r.target.depth_mm << ','
      << r.target.y_mm << ',' << quoted(templateHoleName(r.check.hole)) << ',' << r.check.hole.row
      << ',' << r.check.hole.offset_mm << ',' << r.check.y_entry_mm << ','
      << entryModeName(report.entry) << ',' << r.check.straight_error_mm << ',' << r.deflection_mm
      << ',' << r.unsteered_error_mm << ',' << report.controller_name << ',' << quoted(settings)
      << ',' << (r.path.success() ? 1 : 0) << ',' << r.path.effort.p_base << ','
      << r.path.effort.p_template << ',' << r.path.min_stretch << ',' << (r.point.success() ? 1 : 0)
      << ',' << r.point.effort.p_base << ',' << r.point.effort.p_template << ','
      << r.point.min_stretch << ',' << quoted(warnings) << '\n';
  }
  return s.str();
}

}  // namespace needlelab
