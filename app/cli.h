#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "exit_status.h"
#include "session/gui_hooks.h"

namespace needlelab::cli {

/// Exit statuses of the command line (exit_status.h).
using needlelab::kExitNotConverged;
using needlelab::kExitOk;
using needlelab::kExitUsage;

/// The parts of the program that need Qt (core/session/gui_hooks.h).
using needlelab::GuiHooks;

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
