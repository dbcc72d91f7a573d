#include "cli.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/phantom.h"
#include "sim/insertion.h"
#include "study/study.h"
#include "calibrate/calibrate.h"

#include <unistd.h>
#include <filesystem>
#include <chrono>
#include <cstdio>

#ifndef NEEDLELAB_DEFAULT_PHANTOM
#define NEEDLELAB_DEFAULT_PHANTOM "phantoms/prostate.json"
#endif

namespace needlelab::cli {

namespace {

/// A usage error: wrong or missing option.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parses the whole of `s` with `convert` (std::stod, std::stoi, ...); throws a UsageError
/// "option: 's' is not <what>" if it is empty, has trailing characters or does not convert.
template <class Convert>
auto parseWhole(const std::string& option, const std::string& s, Convert convert,
                const char* what) {
  std::size_t used = 0;
  decltype(convert(s, &used)) v{};
  try {
    v = convert(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size()) throw UsageError(option + ": '" + s + "' is not " + what);
  return v;
}

double parseFinite(const std::string& option, const std::string& s) {
  const double d = parseWhole(
      option, s, [](const std::string& t, std::size_t* u) { return std::stod(t, u); },
      "a finite number");
  if (!std::isfinite(d)) throw UsageError(option + ": '" + s + "' is not a finite number");
  return d;
}

int parseInt(const std::string& option, const std::string& s) {
  return parseWhole(
      option, s, [](const std::string& t, std::size_t* u) { return std::stoi(t, u); },
      "an integer");
}

/// Options of one subcommand: "--key value" pairs and "--flag" switches.
class Options {
 public:
  Options(const std::vector<std::string>& args, const std::vector<std::string>& valued,
          const std::vector<std::string>& flags) {
    for (std::size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
        flags_.insert({a, true});
      } else if (std::find(valued.begin(), valued.end(), a) != valued.end()) {
        if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
        values_[a] = args[++i];
      } else {
        throw UsageError("unknown option '" + a + "' for '" + args[0] + "' (see --help)");
      }
    }
  }
  bool flag(const std::string& k) const { return flags_.count(k) > 0; }
  std::optional<std::string> value(const std::string& k) const {
    const auto it = values_.find(k);
    return it == values_.end() ? std::nullopt : std::optional(it->second);
  }
  std::string text(const std::string& k, const std::string& fallback) const {
    return value(k).value_or(fallback);
  }
  double number(const std::string& k) const {
    const auto v = value(k);
    if (!v) throw UsageError(k + " is required");
    return parseFinite(k, *v);
  }
  double number(const std::string& k, double fallback) const {
    const auto v = value(k);
    return v ? parseFinite(k, *v) : fallback;
  }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> flags_;
};

std::string formatCsvNumber(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

void writeShapeCsv(const NeedleModel& model, const SimState& state, const std::string& file) {
  const NeedleShape sh = model.shape(state);
  std::ostringstream csv;
  csv << "x_mm,y_mm,slope,rest_y_mm,force_n_per_mm,stretch\n";
  for (std::size_t i = 0; i < sh.x_mm.size(); ++i) {
    csv << formatCsvNumber(sh.x_mm[i]) << ',' << formatCsvNumber(sh.y_mm[i]) << ','
        << formatCsvNumber(sh.slope[i]) << ',' << formatCsvNumber(sh.rest_y_mm[i]) << ','
        << formatCsvNumber(sh.force_n_per_mm[i]) << ',' << formatCsvNumber(sh.stretch[i]) << '\n';
  }
  writeFileAtomically(file, csv.str());
}

/// Prints the outcome of an insert or solve, as text or one JSON object.
int report(const Phantom& phantom, const std::string& phantom_file, const NeedleModel& model,
           const SimState& state, const SolveReport& rep, bool as_json, std::ostream& out,
           std::ostream& err) {
  Workspace ws = model.makeWorkspace();
  const TipState tip = model.tip(state);
  const StretchSummary st = model.stretchSummary(state);
  const Reactions re = model.reactions(state, ws);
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
    j["solves"] = rep.solves;
    j["newton_iterations"] = rep.newton_iterations;
    j["halvings"] = rep.halvings;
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
  }
  if (!rep.converged) {
    err << "needlelab: the solver did not converge: " << rep.message << '\n';
    return kExitNotConverged;
  }
  return kExitOk;
}

/// insert and solve: straight insertion to a depth, then (solve) a lateral move.
int runInsertOrSolve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const bool solve = args[0] == "solve";
  std::vector<std::string> valued = {"--phantom", "--depth", "--y-entry", "--shape-csv"};
  if (solve) {
    valued.push_back("--base-y");
    valued.push_back("--template-y");
  }
  const Options opt(args, valued, {"--json"});
  const std::string file = opt.text("--phantom", NEEDLELAB_DEFAULT_PHANTOM);
  const double depth = opt.number("--depth");
  const double y_entry = opt.number("--y-entry", 0.0);
  const Phantom phantom = loadPhantom(file);
  const std::vector<Layer>& layers = phantom.scene.tissue.layers;
  if (depth <= 0.0 || depth > phantom.scene.needle.length_mm) {
    throw UsageError("--depth: " + std::to_string(depth) + " mm must lie in (0, needle length]");
  }
  if (depth > layers.back().x_end_mm) {
    err << "needlelab: note: depth " << depth << " mm is beyond the last tissue layer ("
        << layers.back().x_end_mm << " mm)\n";
  }
  const NeedleModel model(phantom.scene);
  Workspace ws = model.makeWorkspace();
  Insertion ins = insertStraight(model, depth, y_entry, ws);
  if (solve && ins.report.converged) {
    const SolveReport lateral =
        moveLaterally(model, opt.number("--base-y"), opt.number("--template-y"), ins.state, ws);
    ins.report.solves += lateral.solves;
    ins.report.newton_iterations += lateral.newton_iterations;
    ins.report.halvings += lateral.halvings;
    ins.report.converged = lateral.converged;
    ins.report.message = lateral.message;
  }
  if (const auto csv = opt.value("--shape-csv")) writeShapeCsv(model, ins.state, *csv);
  return report(phantom, file, model, ins.state, ins.report, opt.flag("--json"), out, err);
}

/// Splits "a,b,c" into its non-empty items.
std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

CalibrationPlotter& calibrationPlotter() {
  static CalibrationPlotter plotter;
  return plotter;
}

/// calibrate: fit phantom parameters to measured straight insertions.
int runCalibrateCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options opt(args, {"--phantom", "--data", "--fit", "--out", "--report", "--max-iterations"},
                    {"--quiet"});
  const std::string file = opt.text("--phantom", NEEDLELAB_DEFAULT_PHANTOM);
  const auto data_file = opt.value("--data");
  const auto out_file = opt.value("--out");
  if (!data_file) throw UsageError("--data is required");
  if (!out_file) throw UsageError("--out is required");
  const Phantom phantom = loadPhantom(file);
  const MeasurementSet data = loadMeasurements(*data_file, phantom.scene);
  std::vector<FitParameter> fit;
  try {
    fit = parseFitList(opt.text("--fit", "bevel,mu-scale"), phantom.scene);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  CalibrationOptions options;
  if (const auto it = opt.value("--max-iterations")) options.max_iterations = parseInt("--max-iterations", *it);
  const bool quiet = opt.flag("--quiet");
  options.progress = [&](int iteration, double rms) {
    if (!quiet) err << "calibrate: iteration " << iteration << ", residual RMS " << rms << " mm\n";
    return true;
  };
  const CalibrationReport report = calibrate(phantom, data, fit, options);
  Phantom calibrated = report.calibrated;
  calibrated.name = phantom.name + " (calibrated to " + std::filesystem::path(*data_file).filename().string() + ")";
  if (const auto parent = std::filesystem::path(*out_file).parent_path(); !parent.empty()) {
    std::filesystem::create_directories(parent);
  }
  savePhantom(calibrated, *out_file);
  out << calibrationReportText(report);
  if (const auto dir = opt.value("--report")) {
    std::filesystem::create_directories(*dir);
    writeFileAtomically(std::filesystem::path(*dir) / "calibration.txt", calibrationReportText(report));
    writeFileAtomically(std::filesystem::path(*dir) / "calibration.json",
                        calibrationReportJson(report).dump(2) + "\n");
    std::string plot_error;
    if (calibrationPlotter() && !calibrationPlotter()(report, *dir, &plot_error)) {
      err << "needlelab: plot: " << plot_error << '\n';
      return kExitUsage;
    }
    out << "report written to " << *dir << " (calibration.txt, calibration.json"
        << (calibrationPlotter() ? ", calibration.png, calibration.svg" : "") << ")\n";
  }
  out << "calibrated phantom written to " << *out_file << '\n';
  if (!report.converged) {
    err << "needlelab: calibration stopped without converging: " << report.stop_reason << '\n';
    return kExitNotConverged;
  }
  return kExitOk;
}

StudyPlotter& studyPlotter() {
  static StudyPlotter plotter;
  return plotter;
}

/// study: every target × task × controller, written to a directory.
int runStudyCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const Options opt(args, {"--phantom", "--out", "--targets", "--tasks", "--controllers", "--jobs"},
                    {"--quiet", "--plots"});
  if (opt.flag("--plots") && !studyPlotter()) throw UsageError("--plots: this build has no chart renderer");
  const std::string file = opt.text("--phantom", NEEDLELAB_DEFAULT_PHANTOM);
  const auto out_dir = opt.value("--out");
  if (!out_dir) throw UsageError("--out is required");
  StudySpec spec;
  if (const auto t = opt.value("--targets")) {
    for (const std::string& id : splitList(*t)) spec.target_ids.push_back(parseInt("--targets", id));
  }
  if (const auto t = opt.value("--tasks")) {
    spec.tasks.clear();
    for (const std::string& name : splitList(*t)) {
      if (name == "path") {
        spec.tasks.push_back(Task::kPathFollowing);
      } else if (name == "point") {
        spec.tasks.push_back(Task::kPointStabilization);
      } else {
        throw UsageError("--tasks: unknown task '" + name + "' (accepted: path, point)");
      }
    }
  }
  if (const auto c = opt.value("--controllers")) spec.controllers = splitList(*c);
  if (const auto j = opt.value("--jobs")) {
    spec.jobs = parseInt("--jobs", *j);
    if (spec.jobs < 1) throw UsageError("--jobs must be at least 1");
  }
  const Phantom phantom = loadPhantom(file);
  try {
    validateStudySpec(phantom, spec);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // Progress: a live line on a terminal, otherwise a line every 10 %.
  const bool tty = isatty(STDERR_FILENO) == 1;
  const bool quiet = opt.flag("--quiet");
  std::mutex progress_mutex;
  int last_decile = -1;
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](int done, int total) {
    if (quiet) return;
    std::lock_guard lock(progress_mutex);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (tty) {
      err << "\rstudy: " << done << "/" << total << " (" << std::fixed << std::setprecision(1)
          << secs << " s)" << std::flush;
    } else if (done * 10 / total != last_decile) {
      last_decile = done * 10 / total;
      err << "study: " << done << "/" << total << " (" << std::fixed << std::setprecision(1)
          << secs << " s)\n";
    }
  };
  const std::vector<RunResult> results = runStudy(phantom, spec, progress);
  if (tty && !quiet) err << '\n';
  const double study_secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeStudy(results, *out_dir);
  if (opt.flag("--plots")) {
    std::string plot_error;
    if (!studyPlotter()(results, *out_dir, &plot_error)) {
      err << "needlelab: plots: " << plot_error << '\n';
      return kExitUsage;
    }
    out << "plots written to " << *out_dir << "/plots\n";
  }
  int ok = 0;
  for (const RunResult& r : results) ok += r.success();
  out << studySummaryMarkdown(results) << '\n';
  out << "study: " << ok << " of " << results.size() << " runs reached the goal in " << std::fixed
      << std::setprecision(2) << study_secs << " s; written to " << *out_dir
      << " (summary.csv, summary.md, runs/)\n";
  return kExitOk;
}

}  // namespace

void setStudyPlotter(StudyPlotter plotter) { studyPlotter() = std::move(plotter); }
void setCalibrationPlotter(CalibrationPlotter plotter) { calibrationPlotter() = std::move(plotter); }

std::string usage() {
  return R"(NeedleLab: simulate and steer bevel-tip needles through layered tissue.

Usage:
  needlelab [--phantom FILE | --session FILE]
      The desktop application (default: the bundled prostate phantom). Runs offscreen
      when there is no display.
  needlelab screenshot (--phantom FILE | --session FILE) --out FILE.png [--steps N] [--size WxH]
      Renders the main window offscreen to a PNG, after N controller steps on the selected
      target.
  needlelab insert --depth MM [options]
      Straight insertion from the skin to the depth, base and template held at y-entry.
  needlelab solve --depth MM --base-y MM --template-y MM [options]
      Insert straight as above, then move base and template laterally and solve.
  needlelab study --out DIR [options]
      The 12-core biopsy study: every target x task x controller, run headless on all cores.
  needlelab calibrate --data FILE.csv --out FILE.json [options]
      Fit phantom parameters to measured straight insertions (Levenberg-Marquardt).
  needlelab --help
      This text.

Options of insert and solve:
  --phantom FILE     phantom JSON file (default: the bundled phantoms/prostate.json)
  --depth MM         tip depth below the skin, mm (required)
  --y-entry MM       lateral entry offset of base and template, mm (default 0)
  --base-y MM        (solve) lateral base position at the depth, mm
  --template-y MM    (solve) lateral template position at the depth, mm
  --json             print one JSON object: tip.x_mm, tip.y_mm, tip.slope, min_stretch,
                     converged, inputs, reactions, solver counts
  --shape-csv FILE   write the needle shape at the nodes, columns
                     x_mm,y_mm,slope,rest_y_mm,force_n_per_mm,stretch (rest_y_mm empty where
                     no tissue has been cut)

Options of study:
  --phantom FILE     phantom JSON file (default: the bundled prostate phantom)
  --out DIR          output directory: summary.csv, summary.md, runs/<target>_<task>_<ctrl>.csv
  --targets LIST     comma-separated target ids (default: all targets of the phantom)
  --tasks LIST       path,point (default: both; path = path following, point = point
                     stabilisation)
  --controllers LIST data,data-raw,mech+50,mech-50 (default: these four). data: Broyden with
                     regulated lateral steps; data-raw: unregulated; mech+50 / mech-50:
                     mechanics-based with every modulus x1.5 / x0.5; also mech, mech*S (any
                     scale S) and an -exact suffix for the linearised model Jacobian
  --jobs N           worker threads (default: the number of cores); results do not depend on it
  --quiet            no progress lines
  --plots            also render each run's tip, input and error charts (offscreen) to
                     DIR/plots/<target>_<task>_<controller>_{tip,inputs,error}.{png,svg}

Options of calibrate:
  --phantom FILE     phantom to start from (default: the bundled prostate phantom)
  --data FILE.csv    measurements: columns depth_mm,y_mm (tip) or depth_mm,x_mm,y_mm (shape
                     points), optionally slope, insertion, y_entry_mm
  --fit LIST         bevel, mu-scale, mu:LAYER, alpha:LAYER (default bevel,mu-scale);
                     moduli are fitted as log-scales, so they stay positive
  --out FILE.json    the calibrated phantom (written atomically)
  --report DIR       also write calibration.txt, calibration.json and the plot of measured
                     against simulated deflection (calibration.png, calibration.svg)
  --max-iterations N Levenberg-Marquardt iterations (default 50)
  --quiet            no progress lines

Exit status: 0 success, 2 bad arguments or input file, 3 solver did not converge.
)";
}

bool isSubcommand(const std::string& name) {
  return name == "insert" || name == "solve" || name == "study" || name == "calibrate";
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    if (args.empty()) throw UsageError("no subcommand given");
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        out << usage();
        return kExitOk;
      }
    }
    if (args[0] == "insert" || args[0] == "solve") return runInsertOrSolve(args, out, err);
    if (args[0] == "study") return runStudyCommand(args, out, err);
    if (args[0] == "calibrate") return runCalibrateCommand(args, out, err);
    throw UsageError("unknown subcommand '" + args[0] + "'");
  } catch (const UsageError& e) {
    err << "needlelab: " << e.what() << "\nTry 'needlelab --help'.\n";
  } catch (const MeasurementError& e) {
    err << "needlelab: invalid measurements: " << e.what() << '\n';
  } catch (const PhantomError& e) {
    err << "needlelab: invalid phantom: " << e.what() << '\n';
  } catch (const std::exception& e) {
    err << "needlelab: " << e.what() << '\n';
  }
  return kExitUsage;
}

}  // namespace needlelab::cli
