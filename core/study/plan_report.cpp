#include "study/plan_report.h"

#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "control/registry.h"

namespace needlelab {

PlanReport makePlanReport(const Phantom& phantom, const ControllerSettings& controller, double margin_mm,
                          int jobs, const std::function<void(int, int)>& progress,
                          const std::atomic<bool>* cancel) {
  if (!(margin_mm >= 0.0) || margin_mm > 100.0) {
    throw std::invalid_argument("organ margin " + std::to_string(margin_mm) + " mm: must lie in [0, 100] mm");
  }
  if (phantom.targets.empty()) throw std::invalid_argument("phantom '" + phantom.name + "' has no targets");
  // The open-loop baseline under its own label, and the controller with its settings as given.
  const std::string name = controllerName(controller);
  std::vector<StudyController> controllers{{"none", controllerByName("none")}};
  if (controller.kind != "none") controllers.push_back({name, controller});
  const std::vector<RunResult> results = runControllers(phantom, studyTargets(phantom, StudySpec{}),
                                                        StudySpec{}.tasks, controllers, jobs, progress, cancel);
  if (cancel && cancel->load()) throw std::runtime_error("the plan report was cancelled");
  const std::map<int, TargetCheck> checks = checkTargets(phantom, NeedleModel(phantom.scene), margin_mm);

  PlanReport report;
  report.controller = controller;
  report.controller_name = name;
  report.margin_mm = margin_mm;
  report.entry = phantom.planning.entry;
  std::map<int, std::size_t> row_of;
  for (const RunResult& r : results) {
    const int id = r.plan.target.id;
    if (!row_of.contains(id)) {
      row_of[id] = report.rows.size();
      PlanReportRow row;
      row.target = r.plan.target;
      row.deflection_mm = r.plan.deflection_mm;
      if (const auto c = checks.find(id); c != checks.end()) row.check = c->second;
      row.check.y_entry_mm = r.plan.y_entry_mm;  // the run's own plan
      row.check.hole = r.plan.hole;
      row.check.straight_error_mm = r.plan.straight_error_mm;
      report.rows.push_back(std::move(row));
    }
    PlanReportRow& row = report.rows[row_of[id]];
    if (r.controller == "none" && r.task == Task::kPathFollowing) row.unsteered_error_mm = r.final_err_mm;
    if (r.controller == controllers.back().label) (r.task == Task::kPathFollowing ? row.path : row.point) = r;
  }
  return report;
}

}  // namespace needlelab
