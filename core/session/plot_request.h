#pragma once

#include <string>
#include <vector>

#include "session/session.h"

namespace needlelab {

/// What `needlelab plot` asks the window library to draw: the command line (app/) reads the
/// runs and fills it, the window's charts (ui/) draw one of them into a figure; here so that
/// neither includes the other.
struct PlotRequest {
  std::vector<RunTrace> runs;  ///< Overlaid, in this order (colours as in the window).
  std::string out;             ///< .png, .svg or .pdf
  std::string chart = "tip";   ///< tip, inputs, error, conditioning (cond), limits
  std::string size = "900x600";  ///< WxH in px, or with "mm" / "in"
  double dpi = 96.0;
  double font_pt = 8.0;
  bool legend = true;
  bool background = true;  ///< false: transparent PNG and SVG
};

}  // namespace needlelab
