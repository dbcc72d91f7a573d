#include "control/target_sensor.h"

#include <cmath>
#include <stdexcept>

#include "io/numbers.h"
#include "refusal_words.h"
#include "words.h"

namespace needlelab {

namespace {

// The reasons validateTargetSensorSpec gives (refusal_words.h).
constexpr const char* kUnknownTargetSensor = "unknown target sensor '%1' (accepted: %2; S in mm)";
constexpr const char* kTargetSensorSays = "target sensor '%1': %2";
constexpr const char* kNotDecimal = "%1 '%2' is not a finite decimal number";
constexpr const char* kNoiseNotPositive = "S must be > 0 mm";

}  // namespace

std::string targetSensorSyntaxList() { return "ideal, ultrasound:S"; }

std::string validateTargetSensorSpec(const std::string& spec) {
  if (spec == "ideal") return {};
  const std::string prefix = "ultrasound:";
  if (spec.rfind(prefix, 0) != 0) {
    return refusal(kUnknownTargetSensor, {spec, targetSensorSyntaxList()});
  }
  const std::string text = spec.substr(prefix.size());
  const std::optional<double> s = parseDecimal(text);
  if (!s) return refusal(kTargetSensorSays, {spec, refusal(kNotDecimal, {"S", text})});
  if (!(*s > 0.0)) return refusal(kTargetSensorSays, {spec, kNoiseNotPositive});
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

std::vector<const char*> targetSensorRefusalWords() {
  return {kUnknownTargetSensor, kTargetSensorSays, kNotDecimal, kNoiseNotPositive};
}

}  // namespace needlelab
