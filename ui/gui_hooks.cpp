// The window's side of the link-time seam in core/session/gui_hooks.h: the Qt parts of the
// command line, made here so that the executable's main() includes no ui/ header.

#include "session/gui_hooks.h"

#include "campaign_plots.h"
#include "gui_main.h"

namespace needlelab {

GuiHooks windowHooks(int argc, char** argv) {
  GuiHooks hooks;
  hooks.window = [argc, argv](const std::string& phantom, const std::string& session) {
    return ui::runGui(argc, argv, phantom, session);
  };
  hooks.screenshot = [argc, argv](const ScreenshotRequest& r) { return ui::runScreenshot(argc, argv, r); };
  hooks.run_plot = [argc, argv](const PlotRequest& r) { return ui::runPlot(argc, argv, r); };
  hooks.study_plots = &ui::renderStudyPlots;
  hooks.calibration_plot = &ui::renderCalibrationPlot;
  hooks.campaign_plots = &ui::renderCampaignPlots;
  hooks.plan_report = &ui::renderPlanReport;
  return hooks;
}

}  // namespace needlelab
