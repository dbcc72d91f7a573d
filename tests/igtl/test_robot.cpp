// needlelab_test_robot PORT PHANTOM [transform]: the test robot (robot.h) as its own process.
// Prints "commands N", "tip X Y SLOPE" (shortest exact decimals) and the server's last STATUS.

#include <chrono>
#include <iostream>
#include <string>

#include "io/phantom_file.h"
#include "robot.h"

int main(int argc, char** argv) {
  using namespace needlelab;
  if (argc != 3 && argc != 4) {
    std::cerr << "usage: needlelab_test_robot PORT PHANTOM [transform]\n";
    return 2;
  }
  try {
    const Phantom phantom = loadPhantom(argv[2]);
    const NeedleModel model(phantom.scene);
    std::string why;
    std::optional<igtlink::Connection> c =
        igtlink::connectLoopback(std::stoi(argv[1]), std::chrono::seconds(10), why);
    if (!c) {
      std::cerr << "robot: " << why << '\n';
      return 1;
    }
    const test::RobotResult r = test::runRobot(*c, model, argc == 4 && std::string(argv[3]) == "transform");
    std::cout << "commands " << r.commands << '\n'
              << "bevel_commands " << r.bevel_commands << '\n'
              << "tip " << shortestDecimal(r.tip[0]) << ' ' << shortestDecimal(r.tip[1]) << ' '
              << shortestDecimal(r.tip[2]) << '\n';
    if (r.got_status) {
      std::cout << "status " << r.status.code << ' ' << r.status.error_name << ' ' << r.status.text << '\n';
    }
    if (!r.error.empty()) std::cout << "error " << r.error << '\n';
    return r.got_status ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "robot: " << e.what() << '\n';
    return 1;
  }
}
