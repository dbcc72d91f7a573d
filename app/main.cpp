#include <iostream>
#include <string>
#include <vector>

#include "cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cout << needlelab::cli::usage();
    return needlelab::cli::kExitOk;
  }
  return needlelab::cli::run(args, std::cout, std::cerr);
}
