#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace needlelab {
struct RunResult;
struct CalibrationReport;
}

namespace needlelab::cli {

/// Exit statuses of the command line.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;           ///< Bad arguments or bad input file.
inline constexpr int kExitNotConverged = 3;    ///< The solver or a run did not converge.

/// Renders a study's run charts (`study --plots`); installed by main() from the Qt layer so
/// that this command-line code stays Qt-free. Returns false with a message on failure.
using StudyPlotter = std::function<bool(const std::vector<needlelab::RunResult>&,
                                        const std::string& dir, std::string* error)>;
void setStudyPlotter(StudyPlotter plotter);

/// Renders a calibration's measured-against-simulated plot into a directory.
using CalibrationPlotter = std::function<bool(const needlelab::CalibrationReport&,
                                              const std::string& dir, std::string* error)>;
void setCalibrationPlotter(CalibrationPlotter plotter);

/// Runs a subcommand (`insert`, `solve`, ...) with its arguments (args[0] is the subcommand).
/// Returns the exit status; all output goes to out and err.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// True if `name` is a subcommand handled by run().
bool isSubcommand(const std::string& name);

/// The usage text of the whole program.
std::string usage();

}  // namespace needlelab::cli
