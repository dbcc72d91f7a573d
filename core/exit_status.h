#pragma once

namespace needlelab {

/// Exit statuses of the program, the command line's and the window's commands alike.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;         ///< Bad arguments or bad input file.
inline constexpr int kExitNotConverged = 3;  ///< The solver or a run did not converge.

}  // namespace needlelab
