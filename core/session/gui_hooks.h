#pragma once

#include <functional>
#include <string>
#include <vector>

#include "session/plot_request.h"
#include "session/screenshot_request.h"

namespace needlelab {

struct RunResult;
struct CalibrationReport;
struct MonteCarloResult;
struct MonteCarloSpec;
struct PlanReport;
struct Phantom;

/// The parts of the program that need Qt, handed to the command line (app/) by main() so
/// that the command line stays Qt-free (and testable without a display). Each returns an exit
/// status or false with a message. Here, in core, so that neither app/ nor ui/ includes the
/// other: the window library (ui/) makes them, the command line calls them.
struct GuiHooks {
  /// The window on a phantom or a session file (one of them empty).
  std::function<int(const std::string& phantom, const std::string& session)> window;
  std::function<int(const ScreenshotRequest&)> screenshot;
  /// `plot`: one of the window's charts of run files, as a figure; an exit status.
  std::function<int(const PlotRequest&)> run_plot;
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

/// The window's hooks for a program started with `argc`, `argv` (which must outlive them).
/// Declared here, defined by the window library (ui/gui_hooks.cpp): the executable that links
/// it gets the window; the command-line tests and the Python module, which link no window,
/// never call it.
[[nodiscard]] GuiHooks windowHooks(int argc, char** argv);

}  // namespace needlelab
