#include "control/sensor.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "io/numbers.h"

namespace needlelab {

namespace {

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

/// A parsed spec: the kind and up to two numbers.
struct SensorSpec {
  std::string kind;
  double a = 0.0, b = 0.0;
  bool has_b = false;
};

std::string parseSpec(const std::string& spec, SensorSpec& out) {
  const std::vector<std::string> f = specFields(spec);
  out.kind = f[0];
  auto number = [&](std::size_t i, const char* what, double& v) -> std::string {
    const std::optional<double> d = parseDecimal(f[i]);
    if (!d) return "sensor '" + spec + "': " + what + " '" + f[i] + "' is not a finite decimal number";
    v = *d;
    return {};
  };
  const char* accepted =
      " (accepted: ideal, gaussian:S[:K], ultrasound:S:D, fbg:K; S in mm, K for the slope or per "
      "mm of curvature, D a probability)";
  if (out.kind == "ideal") {
    if (f.size() != 1) return "sensor '" + spec + "': ideal takes no parameters";
    return {};
  }
  if (out.kind == "gaussian") {
    if (f.size() < 2 || f.size() > 3) return "sensor '" + spec + "': expected gaussian:S or gaussian:S:K";
    if (std::string e = number(1, "S", out.a); !e.empty()) return e;
    if (!(out.a > 0.0)) return "sensor '" + spec + "': S must be > 0 mm";
    out.has_b = f.size() == 3;
    if (out.has_b) {
      if (std::string e = number(2, "K", out.b); !e.empty()) return e;
      if (out.b < 0.0) return "sensor '" + spec + "': K must be >= 0";
    }
    return {};
  }
  if (out.kind == "ultrasound") {
    if (f.size() != 3) return "sensor '" + spec + "': expected ultrasound:S:D";
    if (std::string e = number(1, "S", out.a); !e.empty()) return e;
    if (std::string e = number(2, "D", out.b); !e.empty()) return e;
    if (!(out.a > 0.0)) return "sensor '" + spec + "': S must be > 0 mm";
    if (out.b < 0.0 || out.b >= 1.0) return "sensor '" + spec + "': D must lie in [0, 1)";
    return {};
  }
  if (out.kind == "fbg") {
    if (f.size() != 2) return "sensor '" + spec + "': expected fbg:K";
    if (std::string e = number(1, "K", out.a); !e.empty()) return e;
    if (out.a < 0.0) return "sensor '" + spec + "': K must be >= 0 per mm";
    return {};
  }
  return "unknown sensor '" + spec + "'" + accepted;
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

std::string validateSensorSpec(const std::string& spec) {
  SensorSpec s;
  return parseSpec(spec, s);
}

std::unique_ptr<Sensor> makeSensor(const std::string& spec) {
  SensorSpec s;
  if (const std::string err = parseSpec(spec, s); !err.empty()) throw std::invalid_argument(err);
  if (s.kind == "gaussian") return std::make_unique<GaussianSensor>(s.a, s.has_b ? s.b : s.a / kSlopeBaseMm);
  if (s.kind == "ultrasound") return std::make_unique<UltrasoundSensor>(s.a, s.b);
  if (s.kind == "fbg") return std::make_unique<FbgSensor>(s.a);
  return std::make_unique<IdealSensor>();
}

}  // namespace needlelab
