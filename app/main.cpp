// The executable: the command line, with the window's hooks (core/session/gui_hooks.h, made
// by the window library it links) for the commands that need Qt.

#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "session/gui_hooks.h"

int main(int argc, char** argv) {
  return needlelab::cli::run(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr,
                             needlelab::windowHooks(argc, argv));
}
