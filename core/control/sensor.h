#pragma once

#include <memory>
#include <random>
#include <string>

#include "control/plant.h"

namespace needlelab {

/// The random generator of a run. It lives in the run's state and is reseeded on reset, so
/// that a run with a noisy sensor replays exactly.
using Rng = std::mt19937_64;

/// Produces the measurement of the tip from the plant's true state. Sensors hold only their
/// parameters; every random draw comes from the run's generator.
class Sensor {
 public:
  virtual ~Sensor() = default;
  /// Measures y = [x_tip, y_tip, k_tip]; false when the tip was not detected this time.
  virtual bool measure(const Plant& plant, Rng& rng, TipState& y) const = 0;
};

/// Perfect sensing: the true tip (the paper's experiment).
class IdealSensor final : public Sensor {
 public:
  bool measure(const Plant& plant, Rng&, TipState& y) const override {
    y = plant.tip();
    return true;
  }
};

/// An empty string if `spec` names a sensor ("ideal"), otherwise why not.
[[nodiscard]] std::string validateSensorSpec(const std::string& spec);
/// The sensor of a spec; throws std::invalid_argument naming the spec if it is not valid.
[[nodiscard]] std::unique_ptr<Sensor> makeSensor(const std::string& spec);

}  // namespace needlelab
