#include <cmath>
#include <filesystem>
#include <memory>
#include <ostream>

#include "command.h"
#include "calibrate/calibrate.h"
#include "io/atomic_file.h"
#include "io/calibration_report.h"
#include "io/measurements_csv.h"
#include "io/phantom_file.h"

#include <nlohmann/json.hpp>

namespace needlelab::cli {

namespace {

struct CalibrateOptions {
  std::string phantom, data, fit = "bevel,mu-scale", out, report, max_iterations, loss = "squared";
  bool quiet = false;
};

int runCalibrateCommand(const CalibrateOptions& o, CommandContext& ctx) {
  std::ostream& out = ctx.out;
  std::ostream& err = ctx.err;
  const std::string file = o.phantom.empty() ? defaultPhantom() : o.phantom;
  // The outputs checked before the fit: a phantom file and a report directory that spare
  // every input; the report is written as a whole (StagedDirectory).
  checkOutputFileOption("--out", o.out, {".json"}, {{"--phantom", file}, {"--data", o.data}});
  std::unique_ptr<StagedDirectory> report_dir;
  try {
    if (!o.report.empty()) {
      checkOutputSpareInputs("--report", o.report, {{"--phantom", file}, {"--data", o.data}, {"--out", o.out}});
      report_dir = std::make_unique<StagedDirectory>(o.report);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--report: ") + e.what());
  }
  const Phantom phantom = loadPhantom(file);
  std::vector<FitParameter> fit;
  try {
    fit = parseFitList(o.fit, phantom.scene);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--fit: ") + e.what());
  }
  CalibrationOptions options;
  if (!o.max_iterations.empty()) {
    options.max_iterations = integerOption("--max-iterations", o.max_iterations, 1);
  }
  try {
    options.loss = parseCalibrationLoss(o.loss);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--loss: ") + e.what());
  }
  const MeasurementSet data = loadMeasurements(o.data, phantom.scene);
  options.progress = [&](int iteration, double rms) {
    if (!o.quiet) err << "calibrate: iteration " << iteration << ", residual RMS " << rms << " mm\n";
    return true;
  };
  const CalibrationReport report = calibrate(phantom, data, fit, options);
  if (report.failed) {
    // Not a fit (a cost that is not finite, no step from a start that is not a minimum, a
    // residual that overflowed): nothing is written.
    err << "needlelab: calibration failed: " << report.stop_reason << "; " << o.out << " not written\n";
    return kExitNotConverged;
  }
  Phantom calibrated = report.calibrated;
  calibrated.name = phantom.name + " (calibrated to " +
                    std::filesystem::path(o.data).filename().string() + ")";
  // The report first (staged, put in place whole), then the phantom: a failed plot leaves
  // neither a new report nor a new phantom.
  if (report_dir) {
    const std::filesystem::path dir = report_dir->path();
    writeFileAtomically(dir / "calibration.txt", calibrationReportText(report));
    writeFileAtomically(dir / "calibration.json", calibrationReportJson(report).dump(2) + "\n");
    std::string plot_error;
    if (ctx.hooks.calibration_plot && !ctx.hooks.calibration_plot(report, dir.string(), &plot_error)) {
      err << "needlelab: plot: " << plot_error << "; " << o.report << " and " << o.out << " not written\n";
      return kExitUsage;
    }
  }
  savePhantom(calibrated, o.out);
  if (report_dir) report_dir->commit();
  out << calibrationReportText(report, !o.quiet);
  if (report_dir) {
    out << "report written to " << o.report << " (calibration.txt, calibration.json"
        << (ctx.hooks.calibration_plot ? ", calibration.png, calibration.svg" : "") << ")\n";
  }
  out << "calibrated phantom written to " << o.out << '\n';
  if (!report.converged) {
    err << "needlelab: calibration stopped without converging: " << report.stop_reason << '\n';
    return kExitNotConverged;
  }
  return kExitOk;
}

}  // namespace

void defineCalibrate(CLI::App& app, CommandContext& ctx) {
  auto* sub = app.add_subcommand(
      "calibrate", "Fit phantom parameters to measured straight insertions (Ceres Solver: "
                   "bounded Levenberg–Marquardt, optionally a robust loss).");
  auto o = std::make_shared<CalibrateOptions>();
  addPhantomOption(*sub, o->phantom)->description("phantom to start from");
  sub->add_option("--data", o->data,
                  "measurements: columns depth_mm,y_mm (tip) or depth_mm,x_mm,y_mm (shape "
                  "points), optionally slope, insertion, y_entry_mm")
      ->type_name("FILE.csv")
      ->required();
  sub->add_option("--fit", o->fit,
                  "bevel, mu-scale, mu:LAYER, alpha:LAYER; moduli are fitted as log-scales, so "
                  "they stay positive")
      ->type_name("LIST")
      ->default_str("bevel,mu-scale");
  sub->add_option("--out", o->out, "the calibrated phantom (written atomically)")
      ->type_name("FILE.json")
      ->required();
  sub->add_option("--report", o->report,
                  "also write calibration.txt, calibration.json and the plot of measured against "
                  "simulated deflection (calibration.png, calibration.svg)")
      ->type_name("DIR");
  sub->add_option("--loss", o->loss,
                  "squared (least squares), huber:S or cauchy:S: a robust loss on each "
                  "measurement, S in mm from 0.001 to 1000 (residuals beyond S count less, so "
                  "that an outlier does not pull the fit)")
      ->type_name("LOSS")
      ->default_str("squared");
  sub->add_option("--max-iterations", o->max_iterations, "Levenberg–Marquardt iterations")
      ->type_name("N")
      ->default_str("50");
  sub->add_flag("--quiet", o->quiet,
                "no progress lines, and no residual table on the standard output (calibration.txt "
                "of --report keeps it)");
  sub->callback([o, &ctx] { ctx.status = runCalibrateCommand(*o, ctx); });
}

}  // namespace needlelab::cli
