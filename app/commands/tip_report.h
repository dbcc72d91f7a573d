#pragma once

#include <iosfwd>
#include <string>

#include "phantom/phantom.h"
#include "sim/needle_model.h"

namespace needlelab::cli {

/// Options shared by insert and solve.
struct InsertOptions {
  std::string phantom;
  std::string depth, y_entry = "0", base_y, template_y;
  std::string shape_csv;
  std::string bevel_flips, bevel_duty;  ///< The bevel's rotation program (empty: none).
  bool json = false;
};

/// Runs a straight insertion (and, for solve, the lateral move) and prints the outcome as
/// text or one JSON object; returns the exit status.
int runInsertion(const InsertOptions& o, bool lateral, std::ostream& out, std::ostream& err);

}  // namespace needlelab::cli
