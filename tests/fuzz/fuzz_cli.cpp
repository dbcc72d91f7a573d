// The command line: NUL-separated arguments, run in-process without the window. Only the
// parsing and validation are fuzzed: commands that would compute (insert, study, calibrate,
// …) are given --help or refused before any work by the bounds below.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  args.push_back(cur);
  if (args.size() > 12) return 0;
  // Never write outside a scratch directory, never run a long computation: only options
  // that parse, check and refuse (every accepted run of a real command is left out).
  for (const std::string& a : args) {
    if (a.find("--out") != std::string::npos || a.find("--report") != std::string::npos ||
        a.find("--shape-csv") != std::string::npos || a.find("--samples") != std::string::npos) {
      return 0;
    }
  }
  args.push_back("--help");
  std::ostringstream out, err;
  (void)needlelab::cli::run(args, out, err);
  return 0;
}
