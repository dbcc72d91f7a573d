#pragma once

#include <string>

namespace needlelab {

/// What `needlelab screenshot` asks the window to do: the command line (app/) fills it, the
/// window (ui/) carries it out; here so that neither includes the other.
struct ScreenshotRequest {
  std::string phantom, session, out;
  std::string entry;  ///< "free", "hole", or empty: the file's planning.entry.
  int steps = 0;
  int width = 1500, height = 950;
};

}  // namespace needlelab
