#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "gui_main.h"

#ifndef NEEDLELAB_DEFAULT_PHANTOM
#define NEEDLELAB_DEFAULT_PHANTOM "phantoms/prostate.json"
#endif

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  namespace ui = needlelab::ui;
  // The window: no arguments, or only a phantom or session to open.
  if (args.empty()) return ui::runGui(argc, argv, NEEDLELAB_DEFAULT_PHANTOM, {});
  if (args.size() == 2 && args[0] == "--phantom") return ui::runGui(argc, argv, args[1], {});
  if (args.size() == 2 && args[0] == "--session") return ui::runGui(argc, argv, {}, args[1]);
  if (args[0] == "screenshot") return ui::runScreenshot(argc, argv, args);
  needlelab::cli::setStudyPlotter(&ui::renderStudyPlots);
  needlelab::cli::setCalibrationPlotter(&ui::renderCalibrationPlot);
  return needlelab::cli::run(args, std::cout, std::cerr);
}
