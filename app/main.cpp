#include <iostream>
#include <string>
#include <vector>

#include "campaign_plots.h"
#include "cli.h"
#include "gui_main.h"

int main(int argc, char** argv) {
  namespace ui = needlelab::ui;
  namespace cli = needlelab::cli;
  cli::GuiHooks hooks;
  hooks.window = [&](const std::string& phantom, const std::string& session) {
    return ui::runGui(argc, argv, phantom, session);
  };
  hooks.screenshot = [&](const needlelab::ScreenshotRequest& r) { return ui::runScreenshot(argc, argv, r); };
  hooks.study_plots = &ui::renderStudyPlots;
  hooks.calibration_plot = &ui::renderCalibrationPlot;
  hooks.campaign_plots = &ui::renderCampaignPlots;
  hooks.plan_report = &ui::renderPlanReport;
  return cli::run(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr, hooks);
}
