#include "control/sensor.h"

#include <stdexcept>

namespace needlelab {

std::string validateSensorSpec(const std::string& spec) {
  if (spec == "ideal") return {};
  return "unknown sensor '" + spec + "' (accepted: ideal)";
}

std::unique_ptr<Sensor> makeSensor(const std::string& spec) {
  if (const std::string err = validateSensorSpec(spec); !err.empty()) {
    throw std::invalid_argument(err);
  }
  return std::make_unique<IdealSensor>();
}

}  // namespace needlelab
