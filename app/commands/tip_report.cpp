#include "commands/tip_report.h"

#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <utility>
#include <vector>

#include "command.h"
#include "io/atomic_file.h"
#include "io/phantom_file.h"
#include "io/shape_csv.h"
#include "sim/insertion.h"

namespace needlelab::cli {

namespace {

/// Prints the outcome of an insert or solve, as text or one JSON object.
int report(const Phantom& phantom, const std::string& phantom_file, const NeedleModel& model,
           const SimState& state, const SolveReport& rep, bool as_json, std::ostream& out,
           std::ostream& err) {
  Workspace ws = model.makeWorkspace();
  const TipState tip = model.tip(state);
  const StretchSummary st = model.stretchSummary(state);
  const Reactions re = model.reactions(state, ws);
  // Once per result: does it stay where the small-deflection model holds?
  const std::vector<std::string> warnings =
      rep.converged ? modelValidityWarnings(model, state) : std::vector<std::string>{};
  if (as_json) {
    nlohmann::json j;
    j["phantom"] = phantom_file;
    j["converged"] = rep.converged;
    if (!rep.converged) j["error"] = rep.message;
    j["tip"] = {{"x_mm", tip[0]}, {"y_mm", tip[1]}, {"slope", tip[2]}};
    j["inputs"] = {{"x_base_mm", state.inputs[0]},
                   {"y_base_mm", state.inputs[1]},
                   {"y_template_mm", state.inputs[2]}};
    j["min_stretch"] = st.min_stretch;
    j["min_stretch_x_mm"] = st.x_mm;
    j["over_compressed"] = st.over_compressed;
    j["reactions"] = {{"base_force_n", re.base_force_n},
                      {"base_moment_nmm", re.base_moment_nmm},
                      {"template_force_n", re.template_force_n},
                      {"tissue_force_n", re.tissue_force_n}};
    j["contact_points"] = state.rest_path.size();
    j["bevel"] = {{"flips", state.bevel.flips},
                  {"orientation", state.bevel.orientation},
                  {"flip_x_mm", state.bevel.flip_x_mm},
                  {"p_bevel", state.bevel.flips * model.scene().bevel.flip_cost}};  // as the study's, %
    j["solves"] = rep.solves;
    j["newton_iterations"] = rep.newton_iterations;
    j["halvings"] = rep.halvings;
    j["warnings"] = warnings;
    // Each moving layer's displacement (phantoms/README.md, "Motion"), with a moving tissue only.
    if (!model.scene().motion.empty()) {
      nlohmann::json motion = nlohmann::json::array();
      for (const LayerShift& m : model.layerShifts(state)) {
        nlohmann::json e = {{"layer", m.layer}, {"lateral_mm", m.lateral_mm}, {"axial_mm", m.axial_mm}};
        if (m.force_n) e["force_n"] = *m.force_n;  // a supported layer: the needle's force on it
        motion.push_back(std::move(e));
      }
      j["motion"] = motion;
    }
    out << j.dump(2) << '\n';
  } else {
    out << std::fixed << std::setprecision(4);
    out << "phantom       " << phantom.name << " (" << phantom_file << ")\n";
    out << "inputs        x_base " << state.inputs[0] << " mm, y_base " << state.inputs[1]
        << " mm, y_template " << state.inputs[2] << " mm\n";
    out << "tip           x " << tip[0] << " mm, y " << tip[1] << " mm, slope " << tip[2]
        << " (" << 100.0 * tip[2] << " %)\n";
    out << "min stretch   " << st.min_stretch << " at x " << st.x_mm << " mm"
        << (st.over_compressed ? "  ** OVER-COMPRESSED **" : "") << '\n';
    out << "reactions     base " << re.base_force_n << " N, " << re.base_moment_nmm
        << " N·mm; template " << re.template_force_n << " N; tissue " << re.tissue_force_n
        << " N\n";
    out << "solver        " << (rep.converged ? "converged" : "NOT CONVERGED") << ", "
        << rep.solves << " solves, " << rep.newton_iterations << " Newton iterations, "
        << rep.halvings << " halvings, " << state.rest_path.size() << " contact points\n";
    out << "bevel         orientation " << (state.bevel.orientation > 0 ? "+1" : "-1") << ", "
        << state.bevel.flips << " flips\n";
    for (const LayerShift& m : model.layerShifts(state)) {
      out << "motion        " << m.layer << ": lateral " << m.lateral_mm << " mm, axial " << m.axial_mm << " mm";
      if (m.force_n) out << ", support force " << *m.force_n << " N";
      out << '\n';
    }
  }
  for (const std::string& w : warnings) err << "needlelab: warning: " << w << '\n';
  if (!rep.converged) {
    err << "needlelab: the solver did not converge: " << rep.message << '\n';
    return kExitNotConverged;
  }
  return kExitOk;
}

/// The bevel's rotation program of --bevel-flips and --bevel-duty.
BevelRotation bevelOption(const InsertOptions& o) {
  std::vector<double> flips;
  if (!o.bevel_flips.empty()) {
    for (const std::string& item : listOption("--bevel-flips", o.bevel_flips)) {
      flips.push_back(decimalOption("--bevel-flips", item));
    }
  }
  if (const std::string why = bevelFlipsProblem(flips); !why.empty()) {
    throw UsageError("--bevel-flips: " + why);
  }
  const double duty = o.bevel_duty.empty() ? 0.0 : decimalOption("--bevel-duty", o.bevel_duty);
  if (const std::string why = bevelDutyProblem(duty); !why.empty()) {
    throw UsageError("--bevel-duty: " + why);
  }
  return bevelProgram(std::move(flips), duty);
}

}  // namespace

int runInsertion(const InsertOptions& o, bool lateral, std::ostream& out, std::ostream& err) {
  const std::string file = o.phantom.empty() ? defaultPhantom() : o.phantom;
  const double depth = decimalOption("--depth", o.depth);
  const double y_entry = decimalOption("--y-entry", o.y_entry);
  const double base_y = lateral ? decimalOption("--base-y", o.base_y) : 0.0;
  const double template_y = lateral ? decimalOption("--template-y", o.template_y) : 0.0;
  if (!o.shape_csv.empty()) checkOutputFileOption("--shape-csv", o.shape_csv, {".csv"}, {{"--phantom", file}});
  auto checkPosition = [](const char* option, double y) {
    if (const std::string why = lateralPositionProblem(y); !why.empty()) {
      throw UsageError(std::string(option) + ": " + why);
    }
  };
  checkPosition("--y-entry", y_entry);
  if (lateral) {
    checkPosition("--base-y", base_y);
    checkPosition("--template-y", template_y);
  }
  const Phantom phantom = loadPhantom(file);
  warnAboutPhantom(phantom, file, err);
  if (lateral) {
    for (const auto& [option, y] :
         {std::pair{"--base-y", base_y}, std::pair{"--template-y", template_y}}) {
      if (const std::string why = lateralOffsetProblem(phantom.scene, y - y_entry); !why.empty()) {
        throw UsageError(std::string(option) + ": " + why);
      }
    }
  }
  const std::vector<Layer>& layers = phantom.scene.tissue.layers;
  if (const std::string why = insertionDepthProblem(phantom.scene, depth); !why.empty()) {
    throw UsageError("--depth: " + why);
  }
  if (depth > layers.back().x_end_mm) {
    err << "needlelab: note: depth " << depth << " mm is beyond the last tissue layer ("
        << layers.back().x_end_mm << " mm)\n";
  }
  const BevelRotation bevel = bevelOption(o);
  const NeedleModel model(phantom.scene);
  Workspace ws = model.makeWorkspace();
  const Insertion ins = lateral ? insertThenMove(model, depth, y_entry, base_y, template_y, ws, bevel)
                                : insertStraight(model, depth, y_entry, ws, bevel);
  if (!o.shape_csv.empty()) writeFileAtomically(o.shape_csv, shapeCsv(model.shape(ins.state)));
  return report(phantom, file, model, ins.state, ins.report, o.json, out, err);
}

}  // namespace needlelab::cli
