#include "control/sensor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "io/numbers.h"
#include "refusal_words.h"
#include "words.h"

namespace needlelab {

namespace {

// The reasons validateSensorSpec gives (refusal_words.h).
constexpr const char* kUnknownSensor =
    "unknown sensor '%1' (accepted: %2; S in mm, K for the slope or per mm of curvature, D a "
    "probability)";
constexpr const char* kSensorSays = "sensor '%1': %2";
constexpr const char* kNoParameters = "%1 takes no parameters";
constexpr const char* kExpected = "expected %1";
constexpr const char* kNotDecimal = "%1 '%2' is not a finite decimal number";
constexpr const char* kNoiseNotPositive = "S must be > 0 mm";
constexpr const char* kSlopeNoiseNegative = "K must be >= 0";
constexpr const char* kDropoutRange = "D must lie in [0, 1)";
constexpr const char* kCurvatureNoiseNegative = "K must be >= 0 per mm";

/// The fields of "name:a:b", split at ':'.
std::vector<std::string> specFields(const std::string& spec) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t colon = spec.find(':', start);
    out.push_back(spec.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) return out;
    start = colon + 1;
  }
}

std::string checkNone(const double*, int) { return {}; }
std::string checkGaussian(const double* p, int n) {
  if (!(p[0] > 0.0)) return refusal(kNoiseNotPositive);
  if (n > 1 && p[1] < 0.0) return refusal(kSlopeNoiseNegative);
  return {};
}
std::string checkUltrasound(const double* p, int) {
  if (!(p[0] > 0.0)) return refusal(kNoiseNotPositive);
  if (p[1] < 0.0 || p[1] >= 1.0) return refusal(kDropoutRange);
  return {};
}
std::string checkFbg(const double* p, int) { return p[0] < 0.0 ? refusal(kCurvatureNoiseNegative) : ""; }

// The sensors. A new sensor: its class in sensor.h and a row here.
const SensorKind kSensors[] = {
    {"ideal", "ideal", "the true tip (the paper's experiment)", "ideal", "", 0, checkNone,
     [](const double*, int) -> std::unique_ptr<Sensor> { return std::make_unique<IdealSensor>(); }},
    {"gaussian", "gaussian:S[:K]",
     "an electromagnetic tracker at the tip: normal noise S mm on x and y, K on the slope "
     "(default S/20 mm)",
     "gaussian:0.5, gaussian:1", "SK", 1, checkGaussian,
     [](const double* p, int n) -> std::unique_ptr<Sensor> {
       return std::make_unique<GaussianSensor>(p[0], n > 1 ? p[1] : p[0] / kSlopeBaseMm);
     }},
    {"ultrasound", "ultrasound:S:D",
     "2-D ultrasound localisation: noise S mm, no detection with probability D per step",
     "ultrasound:1.2:0.1", "SD", 2, checkUltrasound,
     [](const double* p, int) -> std::unique_ptr<Sensor> {
       return std::make_unique<UltrasoundSensor>(p[0], p[1]);
     }},
    {"fbg", "fbg:K",
     "fibre-Bragg shape sensing: curvature noise K per mm every 0.5 mm, integrated to the tip",
     "fbg:0.0005", "K", 1, checkFbg,
     [](const double* p, int) -> std::unique_ptr<Sensor> { return std::make_unique<FbgSensor>(p[0]); }},
};

/// The most parameters a sensor's spec has.
constexpr int kMaxSensorParams = 4;

/// The sensor's kind and parameters, or why not.
std::string parseSpec(const std::string& spec, const SensorKind*& kind, double (&p)[kMaxSensorParams], int& n) {
  const std::vector<std::string> f = specFields(spec);
  kind = nullptr;
  for (const SensorKind& k : kSensors) {
    if (f[0] == k.id) kind = &k;
  }
  if (!kind) {
    return refusal(kUnknownSensor, {spec, sensorSyntaxList()});
  }
  const int most = static_cast<int>(std::string_view(kind->params).size());
  n = static_cast<int>(f.size()) - 1;
  if (most == 0 && n > 0) return refusal(kSensorSays, {spec, refusal(kNoParameters, {kind->id})});
  if (n < kind->required || n > std::min(most, kMaxSensorParams)) {
    return refusal(kSensorSays, {spec, refusal(kExpected, {kind->syntax})});
  }
  for (int i = 0; i < n; ++i) {
    const std::optional<double> d = parseDecimal(f[i + 1]);
    if (!d) {
      return refusal(kSensorSays, {spec, refusal(kNotDecimal, {std::string(1, kind->params[i]), f[i + 1]})});
    }
    p[i] = *d;
  }
  if (const std::string why = kind->check(p, n); !why.empty()) return refusal(kSensorSays, {spec, why});
  return {};
}

/// Adds independent normal errors (standard deviations s) to y and sets the covariance.
void addNoise(const Eigen::Vector3d& s, Rng& rng, TipMeasurement& m) {
  for (int i = 0; i < 3; ++i) m.y[i] += s[i] * standardNormal(rng);
  m.covariance = s.cwiseAbs2().asDiagonal();
}

}  // namespace

bool IdealSensor::measure(const Plant& plant, Rng&, TipMeasurement& m) const {
  m.y = plant.tip();
  m.covariance.setZero();
  return true;
}

bool GaussianSensor::measure(const Plant& plant, Rng& rng, TipMeasurement& m) const {
  m.y = plant.tip();
  addNoise(Eigen::Vector3d(s_, s_, k_), rng, m);
  return true;
}

bool UltrasoundSensor::measure(const Plant& plant, Rng& rng, TipMeasurement& m) const {
  if (uniform01(rng) < d_) return false;  // no detection this time
  m.y = plant.tip();
  addNoise(Eigen::Vector3d(s_, s_, s_ / kSlopeBaseMm), rng, m);
  return true;
}

bool FbgSensor::measure(const Plant& plant, Rng& rng, TipMeasurement& m) const {
  const NeedleModel& model = plant.model();
  const SimState& state = plant.state();
  const Inputs& u = state.inputs;
  const double length = model.lengthMm();
  // The reference: the template (slope from the air segment behind it) or, without a
  // template on the needle, the base clamp.
  double s0 = 0.0;
  const bool at_template = model.templateActive(u, &s0) && s0 > 0.0;
  if (!at_template) s0 = 0.0;
  const double span = length - s0;
  const int n = std::max(1, static_cast<int>(std::ceil(span / kSpacingMm - 1e-9)));
  const double last = span - (n - 1) * kSpacingMm;  // length of the last segment, in (0, Δ]
  auto segment = [&](int i) { return i < n - 1 ? kSpacingMm : last; };
  // Remaining length from sample i to the tip, R_i = Σ_{k ≥ i} Δ_k.
  auto remaining = [&](int i) { return i >= n ? 0.0 : (n - 1 - i) * kSpacingMm + last; };
  auto sampleAt = [&](int i) {
    const double s = i < n ? s0 + i * kSpacingMm : length;
    return model.curvatureAt(state, std::min(s, length)) + k_ * standardNormal(rng);
  };

  // Start: position and slope at the reference.
  double kappa = sampleAt(0);
  double v = at_template ? u[2] : u[1];
  double theta = 0.0;
  double dtheta0 = 0.0;  // ∂θ_ref/∂κ_0
  if (at_template) {
    // v = y_b + a s² + b s³ through v(s0) = y_T with v''(s0) = κ_0.
    const double dy = u[2] - u[1];
    const double b = (kappa * s0 * s0 / 2.0 - dy) / (2.0 * s0 * s0 * s0);
    const double a = (kappa - 6.0 * b * s0) / 2.0;
    theta = 2.0 * a * s0 + 3.0 * b * s0 * s0;
    dtheta0 = s0 / 4.0;
  }
  // Integrate with the curvature linear between samples, and the error's sensitivities
  // c_j = ∂v_tip/∂κ_j, d_j = ∂θ_tip/∂κ_j (the reconstruction is linear in the samples).
  double var_v = 0.0, var_t = 0.0, cov_vt = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double before = i > 0 ? segment(i - 1) : 0.0;
    const double after = i < n ? segment(i) : 0.0;
    double d = (before + after) / 2.0;
    double c = after * remaining(i + 1) / 2.0 + before * remaining(i) / 2.0 + after * after / 3.0 +
               before * before / 6.0;
    if (i == 0) {
      d += dtheta0;
      c += dtheta0 * remaining(0);
    }
    var_v += c * c;
    var_t += d * d;
    cov_vt += c * d;
    if (i == n) break;
    const double next = sampleAt(i + 1);
    const double h = segment(i);
    v += h * theta + h * h * (2.0 * kappa + next) / 6.0;
    theta += h * (kappa + next) / 2.0;
    kappa = next;
  }
  m.y = TipState(u[0] + length, v, theta);
  const double k2 = k_ * k_;
  m.covariance << 0.0, 0.0, 0.0,  //
      0.0, k2 * var_v, k2 * cov_vt,  //
      0.0, k2 * cov_vt, k2 * var_t;
  return true;
}

double FbgSensor::lateralSigmaMm(const Plant& plant) const {
  Rng scratch(0);
  TipMeasurement m;
  measure(plant, scratch, m);
  return std::sqrt(m.covariance(1, 1));
}

std::span<const SensorKind> sensorKinds() { return kSensors; }

std::string sensorSyntaxList() {
  std::string out;
  for (const SensorKind& k : kSensors) out += (out.empty() ? "" : ", ") + std::string(k.syntax);
  return out;
}

std::string sensorHelp() {
  std::string out;
  for (const SensorKind& k : kSensors) {
    out += (out.empty() ? "" : "; ") + std::string(k.syntax) + ": " + k.summary;
  }
  return out;
}

SettingChoices sensorChoices() {
  SettingChoices out;
  out.open = true;
  for (const SensorKind& k : kSensors) {
    std::string_view examples = k.examples;
    while (!examples.empty()) {
      const std::size_t comma = std::min(examples.find(", "), examples.size());
      out.values.push_back({std::string(examples.substr(0, comma)), k.summary});
      examples.remove_prefix(std::min(comma + 2, examples.size()));
    }
  }
  return out;
}

std::string validateSensorSpec(const std::string& spec) {
  const SensorKind* kind = nullptr;
  double p[kMaxSensorParams] = {};
  int n = 0;
  return parseSpec(spec, kind, p, n);
}

std::unique_ptr<Sensor> makeSensor(const std::string& spec) {
  const SensorKind* kind = nullptr;
  double p[kMaxSensorParams] = {};
  int n = 0;
  if (const std::string err = parseSpec(spec, kind, p, n); !err.empty()) throw std::invalid_argument(err);
  return kind->make(p, n);
}

std::vector<const char*> sensorRefusalWords() {
  return {kUnknownSensor,    kSensorSays,        kNoParameters,        kExpected,
          kNotDecimal,       kNoiseNotPositive,  kSlopeNoiseNegative,  kDropoutRange,
          kCurvatureNoiseNegative};
}

}  // namespace needlelab
