#include "control/target_sensor.h"

#include <cmath>
#include <stdexcept>

#include "io/numbers.h"

namespace needlelab {

std::string targetSensorSyntaxList() { return "ideal, ultrasound:S"; }

std::string validateTargetSensorSpec(const std::string& spec) {
  if (spec == "ideal") return {};
  const std::string prefix = "ultrasound:";
  if (spec.rfind(prefix, 0) != 0) {
    return "unknown target sensor '" + spec + "' (accepted: " + targetSensorSyntaxList() +
           "; S in mm)";
  }
  const std::string text = spec.substr(prefix.size());
  const std::optional<double> s = parseDecimal(text);
  if (!s) return "target sensor '" + spec + "': S '" + text + "' is not a finite decimal number";
  if (!(*s > 0.0)) return "target sensor '" + spec + "': S must be > 0 mm";
  return {};
}

double targetSensorNoiseMm(const std::string& spec) {
  if (const std::string err = validateTargetSensorSpec(spec); !err.empty()) {
    throw std::invalid_argument(err);
  }
  return spec == "ideal" ? 0.0 : *parseDecimal(spec.substr(spec.find(':') + 1));
}

SettingChoices targetSensorChoices() {
  return {{{"ideal", "the target where it is (moved with its tissue)"},
           {"ultrasound:0.5", "the target seen with 0.5 mm noise each step; aimed at its estimate"},
           {"ultrasound:1", "the target seen with 1 mm noise each step; aimed at its estimate"}},
          true};
}

double TargetEstimate::stdMm() const { return std::sqrt(p_); }

}  // namespace needlelab
