#include "io/study_files.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <map>
#include <sstream>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

#include "control/registry.h"
#include "control/step_fields.h"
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

namespace {

bool inStepCsv(const StepField& f, bool with_estimates, bool with_law, bool with_bevel,
               bool with_filter, bool with_target) {
  switch (f.columns) {
    case StepColumns::kNone: return false;
    case StepColumns::kAlways: return true;
    case StepColumns::kEstimates:
    case StepColumns::kMeasured: return with_estimates;
    case StepColumns::kLaw: return with_law;
    case StepColumns::kBevel: return with_bevel;
    case StepColumns::kFilter: return with_filter;
    case StepColumns::kTarget: return with_target;
  }
  return false;
}

std::size_t columnCount(const StepField& f) {
  return 1 + static_cast<std::size_t>(std::count(f.csv, f.csv + std::strlen(f.csv), ','));
}

/// One field's cells of a step row, each followed by a comma.
void stepCells(std::ostream& s, const StepRecord& st, const StepField& f) {
  std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(st.*m)>;
        const T& v = st.*m;
        if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Matrix3d>) {
          for (Eigen::Index r = 0; r < v.rows(); ++r) {
            for (Eigen::Index c = 0; c < v.cols(); ++c) s << v(r, c) << ',';
          }
        } else if constexpr (std::is_same_v<T, StopReason>) {
          s << stopReasonName(v) << ',';
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (v.find_first_of(",\"\r\n") == std::string::npos) {
            s << v << ',';
          } else {
            std::string q;
            for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
            s << '"' << q << "\",";
          }
        } else {
          s << v << ',';
        }
      },
      f.member);
}

}  // namespace

std::string runStepsCsv(const RunResult& r, bool with_estimates) {
  std::ostringstream s;
  s << std::setprecision(10);
  // The general law's columns only for runs that use it: the paper's runs keep their format.
  const bool with_law = usesGeneralLaw(r.settings);
  // The bevel's columns (issue 28) only for runs that turn it.
  const bool with_bevel = selectsBevel(r.settings.inputs);
  // The filter's and the target sensor's columns (issue 27) only for runs that have them.
  const bool with_filter = r.settings.filter != "none";
  const bool with_target = r.settings.target_sensor != "ideal";
  std::vector<const StepField*> fields;
  for (const StepField& f : stepRecordFields()) {
    if (inStepCsv(f, with_estimates, with_law, with_bevel, with_filter, with_target)) fields.push_back(&f);
  }
  // A moving tissue's columns (a pair per moving layer, and its force_n for a supported one,
  // before the stop column) only when
  // it moves: their number varies from run to run, so they have no row in the table.
  const std::vector<LayerShift> no_motion;
  const std::vector<LayerShift>& moving = r.history.empty() ? no_motion : r.history.front().motion;
  const auto isStop = [](const StepField* f) { return std::string_view(f->key) == "stop"; };
  std::size_t motionColumns = 0;  // two per moving layer, three for a supported one
  for (const LayerShift& m : moving) motionColumns += m.force_n ? 3 : 2;
  // One line: the row number, then each field's cells (the last one's comma dropped).
  const auto line = [&](auto&& cells) {
    std::ostringstream row;
    row << std::setprecision(10);
    cells(row);
    std::string text = row.str();
    text.back() = '\n';
    s << text;
  };
  line([&](std::ostream& o) {
    o << "step,";
    for (const StepField* f : fields) {
      if (isStop(f)) {
        for (const LayerShift& m : moving) {
          o << m.layer << "_lateral_mm," << m.layer << "_axial_mm,";
          if (m.force_n) o << m.layer << "_force_n,";  // a supported layer's
        }
      }
      o << f->csv << ',';
    }
  });
  // Row 0 is the start configuration; row n + 1 is the state after step n.
  StepRecord start;
  start.y_after = r.history.empty() ? TipState::Zero() : r.history.front().y_true;
  start.y_est = r.history.empty() ? TipState::Zero() : r.history.front().y;
  start.inputs = r.initial_inputs;
  start.err_mm = std::hypot(start.y_after[0] - r.plan.goal[0], start.y_after[1] - r.plan.goal[1]);
  line([&](std::ostream& o) {
    o << 0 << ',';
    for (const StepField* f : fields) {
      if (isStop(f)) o << std::string(motionColumns, ',');
      if (f->at_start) {
        stepCells(o, start, *f);
      } else {
        o << std::string(columnCount(*f), ',');
      }
    }
  });
  for (const StepRecord& st : r.history) {
    line([&](std::ostream& o) {
      o << st.step + 1 << ',';
      for (const StepField* f : fields) {
        if (isStop(f)) {
          for (std::size_t m = 0; m < moving.size(); ++m) {
            if (m < st.motion.size()) o << st.motion[m].lateral_mm << ',' << st.motion[m].axial_mm;
            else o << ',';
            o << ',';
            if (moving[m].force_n) {
              if (m < st.motion.size() && st.motion[m].force_n) o << *st.motion[m].force_n;
              o << ',';
            }
          }
        }
        if (f->columns == StepColumns::kMeasured && !st.measured) {
          o << std::string(columnCount(*f), ',');
        } else {
          stepCells(o, st, *f);
        }
      }
    });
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
