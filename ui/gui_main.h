#pragma once

#include <QApplication>
#include <memory>
#include <string>
#include <vector>

#include "session/plot_request.h"
#include "session/screenshot_request.h"
#include "study/study.h"

namespace needlelab::ui {

/// Sets QT_QPA_PLATFORM=offscreen when there is no display (and no platform was asked for).
void selectPlatformForHeadless();

/// A QApplication for rendering charts from the command line, or nullptr if one runs
/// already; keep it alive while rendering.
[[nodiscard]] std::unique_ptr<QApplication> headlessApplication();

/// The language the window speaks: `lang` ("de", "de_DE", "en"; empty: $NEEDLELAB_LANG, else
/// the system locale). Installs NeedleLab's translation (:/i18n/needlelab_<lang>.qm) and Qt's
/// own (qtbase_<lang>.qm) where there are, replacing those installed before, and makes that
/// locale the default for the numbers the window shows and exports as pictures or reports
/// (never for data files). English, C or a
/// language without a translation: the source strings. Returns the locale's name.
QString installTranslations(const QString& lang = {});

/// Opens the window on a phantom or a session file; returns the application's exit status.
int runGui(int argc, char** argv, const std::string& phantom_file, const std::string& session_file);

/// `needlelab screenshot`: renders the main window offscreen to a PNG, after N controller
/// steps on the selected target; returns the exit status.
int runScreenshot(int argc, char** argv, const ScreenshotRequest& request);

/// `needlelab plot`: one of the window's charts of the request's runs into a figure (PNG,
/// SVG or PDF by its suffix) at the size, DPI and type size asked for; the exit status
/// (2 with the reason on stderr for options it cannot use or a file it cannot write).
int runPlot(int argc, char** argv, const PlotRequest& request);

/// Renders every run's tip and input charts to DIR/plots/<stem>_{tip,inputs,error}.{png,svg}
/// with the window's chart code (offscreen). False with a message on failure.
bool renderStudyPlots(const std::vector<RunResult>& results, const std::string& dir,
                      std::string* error);

}  // namespace needlelab::ui

namespace needlelab {
struct CalibrationReport;
struct PlanReport;
struct Phantom;
}

namespace needlelab::ui {

/// Plots measured against simulated deflection (before and after) of a calibration to
/// DIR/calibration.png and DIR/calibration.svg.
bool renderCalibrationPlot(const CalibrationReport& report, const std::string& dir, std::string* error);

/// `needlelab report`: the plan report's PDF into `pdf` (a QApplication is made if there is none).
bool renderPlanReport(const PlanReport& report, const Phantom& phantom, const std::string& source,
                      std::string* pdf, std::string* error);

class Plot;
/// Fills a plot with a calibration's measured, initial and calibrated deflections.
void showCalibration(Plot& plot, const CalibrationReport& report);

}  // namespace needlelab::ui
