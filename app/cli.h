#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "exit_status.h"
#include "session/screenshot_request.h"

namespace needlelab {
struct RunResult;
struct CalibrationReport;
struct MonteCarloResult;
struct MonteCarloSpec;
struct PlanReport;
struct Phantom;
}  // namespace needlelab

namespace needlelab::cli {

/// Exit statuses of the command line (exit_status.h).
using needlelab::kExitNotConverged;
using needlelab::kExitOk;
using needlelab::kExitUsage;

/// The parts of the program that need Qt, installed by main() so that the command line
/// stays Qt-free (and testable without a display). Each returns an exit status or false with
/// a message.
struct GuiHooks {
  /// The window on a phantom or a session file (one of them empty).
  std::function<int(const std::string& phantom, const std::string& session)> window;
  std::function<int(const ScreenshotRequest&)> screenshot;
  /// `study --plots`: each run's charts into DIR/plots.
  std::function<bool(const std::vector<RunResult>&, const std::string& dir, std::string* error)>
      study_plots;
  /// `study --samples … --plots`: box plots and histograms into DIR/plots.
  std::function<bool(const MonteCarloResult&, const MonteCarloSpec&, const std::string& dir,
                     std::string* error)>
      campaign_plots;
  /// `calibrate --report`: the measured-against-simulated plot into DIR.
  std::function<bool(const CalibrationReport&, const std::string& dir, std::string* error)>
      calibration_plot;
  /// `report`: the plan report's PDF into `pdf` (`source` names the phantom or session
  /// file); the command writes it and its CSV together.
  std::function<bool(const PlanReport&, const Phantom&, const std::string& source, std::string* pdf,
                     std::string* error)>
      plan_report;
};

/// Where the bundled data (phantoms/, examples/) is: `<prefix>/share/needlelab` of an
/// installed program (found from the running executable, or from `setDataDirectory`), else the
/// source tree the program was built from (a build tree's program and the tests).
[[nodiscard]] std::string dataDirectory();
/// Makes `dir` the bundled data's directory if it holds phantoms/prostate.json (the Python
/// module calls it with the directory beside its own install prefix); returns whether it did.
bool setDataDirectory(const std::string& dir);

/// The bundled prostate phantom (the default of --phantom): dataDirectory()/phantoms/prostate.json.
[[nodiscard]] std::string defaultPhantom();

/// Runs the command line (args without the program name): a subcommand, --help, --version,
/// or the window. Output goes to out and err; returns the exit status.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        const GuiHooks& hooks = {});

}  // namespace needlelab::cli
