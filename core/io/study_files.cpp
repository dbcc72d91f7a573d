#include "io/study_files.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <tuple>

#include "control/registry.h"
#include "io/atomic_file.h"
#include "io/settings_json.h"
#include "sim/scene.h"
#include "version.h"

namespace needlelab {

namespace {

std::string num(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

std::string runFileStem(const RunResult& r) {
  return std::to_string(r.plan.target.id) + "_" + taskName(r.task) + "_" + r.controller;
}

std::string studySummaryCsv(const std::vector<RunResult>& results) {
  std::ostringstream s;
  // The bevel's effort (issue 28) only for studies that turn it: the paper's keep their format.
  const bool with_bevel = std::any_of(results.begin(), results.end(), [](const RunResult& r) {
    return selectsBevel(r.settings.inputs);
  });
  s << "target,depth_mm,deflection_mm,slope,task,controller,success,steps,final_err_mm,p_base,"
       "p_template,min_stretch,stop_reason,y_entry_mm,message"
    << (with_bevel ? ",flips,p_bevel" : "") << "\n";
  s << std::setprecision(8);
  for (const RunResult& r : results) {
    std::string msg = r.message;
    std::replace(msg.begin(), msg.end(), '"', '\'');
    s << r.plan.target.id << ',' << r.plan.target.depth_mm << ',' << r.plan.target.y_mm << ','
      << r.plan.target.slope << ',' << taskName(r.task) << ',' << r.controller << ','
      << (r.success() ? 1 : 0) << ',' << r.steps << ',' << r.final_err_mm << ','
      << r.effort.p_base << ',' << r.effort.p_template << ',' << r.min_stretch << ','
      << stopReasonName(r.stop) << ',' << r.plan.y_entry_mm << ",\"" << msg << '"';
    if (with_bevel) s << ',' << r.effort.flips << ',' << r.effort.p_bevel;
    s << '\n';
  }
  return s.str();
}

std::string studySummaryMarkdown(const std::vector<RunResult>& results) {
  // Columns: tasks in order of appearance, controllers in order of appearance.
  std::vector<Task> tasks;
  std::vector<std::string> controllers;
  std::vector<int> target_order;
  std::map<int, const Target*> targets;
  std::map<std::tuple<int, int, std::string>, const RunResult*> cell;
  for (const RunResult& r : results) {
    if (std::find(tasks.begin(), tasks.end(), r.task) == tasks.end()) tasks.push_back(r.task);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
      controllers.push_back(r.controller);
    if (!targets.count(r.plan.target.id)) {
      targets[r.plan.target.id] = &r.plan.target;
      target_order.push_back(r.plan.target.id);
    }
    cell[{r.plan.target.id, static_cast<int>(r.task), r.controller}] = &r;
  }
  std::ostringstream s;
  s << "P = max |Δy| / x_target × 100 for the needle base (B) and template (T), per task and "
       "controller. Targets in ascending depth. ✗ marks a run that did not reach the goal "
       "(its P is still shown, with the stop reason below).\n\n";
  s << "| Target | Depth [mm] | Deflection [mm] | Slope [%] |";
  for (Task t : tasks) {
    for (const std::string& c : controllers) s << ' ' << taskName(t) << ' ' << c << " B / T |";
  }
  s << "\n|---|---|---|---|";
  for (std::size_t i = 0; i < tasks.size() * controllers.size(); ++i) s << "---|";
  s << '\n';
  std::vector<std::string> failures;
  int template_idle = 0;
  for (int id : target_order) {
    const Target& t = *targets[id];
    s << "| " << id << " | " << num(t.depth_mm, 2) << " | " << num(t.y_mm, 2) << " | "
      << num(100.0 * t.slope, 2) << " |";
    for (Task task : tasks) {
      for (const std::string& c : controllers) {
        const auto it = cell.find({id, static_cast<int>(task), c});
        if (it == cell.end()) {
          s << " – |";
          continue;
        }
        const RunResult& r = *it->second;
        s << ' ' << num(r.effort.p_base, 2) << " / "
          << (r.effort.template_held ? num(r.effort.p_template, 2) : "n/a")
          << (r.success() ? "" : " ✗") << " |";
        if (!r.effort.template_held) ++template_idle;
        if (!r.success()) {
          failures.push_back("target " + std::to_string(id) + ", " + taskName(task) + ", " + c +
                             ": " + stopReasonName(r.stop) + " after " +
                             std::to_string(r.steps) + " steps, error " + num(r.final_err_mm, 2) +
                             " mm" + (r.message.empty() ? "" : " (" + r.message + ")"));
        }
      }
    }
    s << '\n';
  }
  if (template_idle > 0) {
    s << "\nT n/a: in " << template_idle
      << " run(s) the template never held the needle (disabled in the phantom), so moving it "
         "did nothing; it has no effort (p_template 0 in summary.csv).\n";
  }
  // Success counts per task and controller.
  s << "\nReached targets:\n\n";
  for (Task task : tasks) {
    for (const std::string& c : controllers) {
      int ok = 0, n = 0;
      for (const RunResult& r : results) {
        if (r.task == task && r.controller == c) {
          ++n;
          ok += r.success();
        }
      }
      s << "- " << taskName(task) << ", " << c << ": " << ok << "/" << n << '\n';
    }
  }
  // The plans: simulated forward deflection against the phantom file's (the paper's) values.
  s << "\nNominal forward insertion (default parameters) against the targets' tabulated "
       "deflection and slope:\n\n"
       "| Target | Depth [mm] | Tabulated deflection [mm] | Simulated deflection [mm] | "
       "Tabulated slope [%] | Simulated slope [%] | Entry offset y_entry [mm] |\n"
       "|---|---|---|---|---|---|---|\n";
  for (int id : target_order) {
    const Target& t = *targets[id];
    const RunResult* any = nullptr;
    for (const RunResult& r : results) {
      if (r.plan.target.id == id) {
        any = &r;
        break;
      }
    }
    s << "| " << id << " | " << num(t.depth_mm, 2) << " | " << num(t.y_mm, 2) << " | "
      << num(any->plan.deflection_mm, 2) << " | " << num(100.0 * t.slope, 2) << " | "
      << num(100.0 * any->plan.goal[2], 2) << " | " << num(any->plan.y_entry_mm, 2) << " |\n";
  }
  if (!failures.empty()) {
    s << "\nFailures:\n\n";
    for (const std::string& f : failures) s << "- " << f << '\n';
  }
  // Runs whose needle got steeper than the small-deflection model describes.
  std::vector<std::string> steep;
  for (const RunResult& r : results) {
    if (!(r.max_abs_slope <= kSmallDeflectionMaxSlope)) {
      steep.push_back("target " + std::to_string(r.plan.target.id) + ", " + taskName(r.task) +
                      ", " + r.controller + ": slope up to " + num(r.max_abs_slope, 3));
    }
  }
  if (!steep.empty()) {
    s << "\nOutside the model's validity (MODEL.md §2, small deflection: |slope| <= "
      << num(kSmallDeflectionMaxSlope, 2)
      << ", where the curvature it neglects stays within 6 %); these runs bent the needle "
         "further, so their numbers are only qualitative:\n\n";
    for (const std::string& f : steep) s << "- " << f << '\n';
  }
  return s.str();
}

std::string runStepsCsv(const RunResult& r, bool with_estimates) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "step,x_tip_mm,y_tip_mm,k_tip,";
  if (with_estimates) s << "measured,x_meas_mm,y_meas_mm,k_meas,x_est_mm,y_est_mm,k_est,";
  s << "x_d_mm,y_d_mm,k_d,x_base_mm,y_base_mm,y_template_mm,"
       "err_mm,dx_base_mm,dy_base_mm,dy_template_mm,jacobian_condition,damped,regulated,"
       "insertion_clipped,lateral_limited,min_stretch,";
  // The general law's columns only for runs that use it: the paper's runs keep their format.
  const bool with_law = usesGeneralLaw(r.settings);
  if (with_law) {
    s << "ls_residual,predicted_stretch,base_budget_active,template_budget_active,stretch_active,";
  }
  const bool with_bevel = selectsBevel(r.settings.inputs);
  if (with_bevel) s << "bevel_fraction,bevel_orientation,bevel_flips,";
  s << "stop\n";
  // Row 0 is the start configuration; row n + 1 is the state after step n.
  const TipState y0 = r.history.empty() ? TipState::Zero() : r.history.front().y_true;
  s << 0 << ',' << y0[0] << ',' << y0[1] << ',' << y0[2] << ',';
  if (with_estimates) {
    const TipState e0 = r.history.empty() ? TipState::Zero() : r.history.front().y;
    s << ",,,," << e0[0] << ',' << e0[1] << ',' << e0[2] << ',';
  }
  s << ",,," << r.initial_inputs[0] << ',' << r.initial_inputs[1] << ',' << r.initial_inputs[2] << ','
    << std::hypot(y0[0] - r.plan.goal[0], y0[1] - r.plan.goal[1]) << ",,,,,,,,,1,"
    << (with_law ? ",,,,," : "") << (with_bevel ? ",1,0," : "") << "running\n";
  for (const StepRecord& st : r.history) {
    s << st.step + 1 << ',' << st.y_after[0] << ',' << st.y_after[1] << ',' << st.y_after[2] << ',';
    if (with_estimates) {
      s << (st.measured ? 1 : 0) << ',';
      if (st.measured) {
        s << st.y_meas[0] << ',' << st.y_meas[1] << ',' << st.y_meas[2] << ',';
      } else {
        s << ",,,";
      }
      s << st.y_est[0] << ',' << st.y_est[1] << ',' << st.y_est[2] << ',';
    }
    s << st.y_desired[0] << ',' << st.y_desired[1] << ',' << st.y_desired[2] << ','
      << st.inputs[0] << ',' << st.inputs[1] << ',' << st.inputs[2] << ',' << st.err_mm << ','
      << st.dx_applied[0] << ',' << st.dx_applied[1] << ',' << st.dx_applied[2] << ','
      << st.condition << ',' << st.damped << ',' << st.regulated << ',' << st.insertion_clipped
      << ',' << st.lateral_limited << ',' << st.min_stretch << ',';
    if (with_law) {
      s << st.ls_residual << ',' << st.predicted_stretch << ',' << st.base_budget_active << ','
        << st.template_budget_active << ',' << st.stretch_active << ',';
    }
    if (with_bevel) {
      s << st.bevel_fraction << ',' << st.bevel_orientation << ',' << st.bevel_flips << ',';
    }
    s << stopReasonName(st.stop) << '\n';
  }
  return s.str();
}

std::string runMetadataJson(const RunResult& r) {
  nlohmann::json target = {{"id", r.plan.target.id},
                           {"depth_mm", r.plan.target.depth_mm},
                           {"y_mm", r.plan.target.y_mm},
                           {"y_entry_mm", r.plan.y_entry_mm}};
  if (!r.plan.target.name.empty()) target["name"] = r.plan.target.name;
  // Through a hole only (a free entry's files stay as before the choice existed).
  if (r.plan.entry == EntryMode::kHole) {
    target["entry"] = entryModeName(r.plan.entry);
    target["hole_row"] = r.plan.hole.row;
    target["straight_error_mm"] = r.plan.straight_error_mm;
  }
  nlohmann::json j = {
      {"format", "needlelab-run"},
      {"version", 1},
      {"needlelab_version", needlelabVersion()},
      {"target", target},
      {"task", taskName(r.task)},
      {"controller",
       {{"name", r.controller},
        {"for_people", controllerDisplayName(r.settings)},
        {"kind", r.settings.kind},
        {"model_modulus_scale", r.settings.model_modulus_scale},
        {"sensor", r.settings.sensor},
        {"filter", r.settings.filter},
        {"settings", controllerSettingsJson(r.settings)}}},
      {"stop_reason", stopReasonName(r.stop)},
      {"steps", r.steps},
      {"initial_inputs_mm", {r.initial_inputs[0], r.initial_inputs[1], r.initial_inputs[2]}},
      {"units",
       "mm for positions and steps, slopes k as dy/dx, row 0 the start configuration, row n the "
       "state after step n"}};
  if (!r.message.empty()) j["message"] = r.message;
  return j.dump(2) + "\n";
}

std::filesystem::path runMetadataPath(const std::filesystem::path& csv) {
  std::filesystem::path p = csv;
  p.replace_extension(".meta.json");
  return p;
}

void writeRunFiles(const RunResult& r, const std::filesystem::path& csv, bool with_estimates) {
  writeFileAtomically(csv, runStepsCsv(r, with_estimates));
  writeFileAtomically(runMetadataPath(csv), runMetadataJson(r));
}

void writeStudy(const std::vector<RunResult>& results, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "runs");
  writeFileAtomically(dir / "summary.csv", studySummaryCsv(results));
  writeFileAtomically(dir / "summary.md", studySummaryMarkdown(results));
  for (const RunResult& r : results) writeRunFiles(r, dir / "runs" / (runFileStem(r) + ".csv"));
}

}  // namespace needlelab
