#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>

#include "control/plant.h"
#include "control/random.h"
#include "control/settings.h"

namespace needlelab {

/// One reading of the tip: y = [x_tip, y_tip, k_tip] and the covariance of its error.
struct TipMeasurement {
  TipState y = TipState::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Produces the measurement of the tip from the plant's true state. Sensors hold only their
/// parameters; every random draw comes from the run's generator.
class Sensor {
 public:
  virtual ~Sensor() = default;
  /// Measures the tip; false when the tip was not detected this time.
  virtual bool measure(const Plant& plant, Rng& rng, TipMeasurement& m) const = 0;
  /// The standard deviation of the lateral position's error, mm, at the plant's state (0:
  /// exact); what the data-driven controllers' default exploratory move follows.
  [[nodiscard]] virtual double lateralSigmaMm(const Plant& plant) const = 0;
};

/// Perfect sensing: the true tip (the paper's experiment).
class IdealSensor final : public Sensor {
 public:
  bool measure(const Plant& plant, Rng&, TipMeasurement& m) const override;
  [[nodiscard]] double lateralSigmaMm(const Plant&) const override { return 0.0; }
};

/// `gaussian:S[:K]`: an electromagnetic tracker at the tip: independent zero-mean normal
/// errors of standard deviation S mm on x and y and K on the slope (default S / 20 mm).
class GaussianSensor final : public Sensor {
 public:
  GaussianSensor(double sigma_mm, double slope_sigma) : s_(sigma_mm), k_(slope_sigma) {}
  bool measure(const Plant& plant, Rng& rng, TipMeasurement& m) const override;
  [[nodiscard]] double lateralSigmaMm(const Plant&) const override { return s_; }

 private:
  double s_, k_;
};

/// `ultrasound:S:D`: 2-D ultrasound tip localisation: errors of S mm on x and y, the slope
/// from the visible shaft (S / 20 mm), and with probability D no detection at all.
class UltrasoundSensor final : public Sensor {
 public:
  UltrasoundSensor(double sigma_mm, double dropout) : s_(sigma_mm), d_(dropout) {}
  bool measure(const Plant& plant, Rng& rng, TipMeasurement& m) const override;
  [[nodiscard]] double lateralSigmaMm(const Plant&) const override { return s_; }

 private:
  double s_, d_;
};

/// `fbg:K`: fibre-Bragg shape sensing: the curvature v'' sampled every 0.5 mm from the
/// template to the tip, each sample with independent normal noise of K per mm, integrated to
/// the tip's position and slope. The reference is the template (its position is the known
/// input y_template); the needle between base clamp and template is in air, a cubic through
/// the clamp (y_base, slope 0) and the template, whose curvature there is the first sample:
/// that gives the slope at the template. Between samples the curvature is taken as linear
/// (exact for the Hermite-beam model). x comes from the insertion axis (exact).
class FbgSensor final : public Sensor {
 public:
  static constexpr double kSpacingMm = 0.5;
  explicit FbgSensor(double curvature_sigma_per_mm) : k_(curvature_sigma_per_mm) {}
  bool measure(const Plant& plant, Rng& rng, TipMeasurement& m) const override;
  /// The integrated curvature noise's effect on the tip's lateral position (measure()'s
  /// covariance, which does not depend on the draws).
  [[nodiscard]] double lateralSigmaMm(const Plant& plant) const override;

 private:
  double k_;
};

/// The slope error of the position sensors, S over this length (the shaft seen near the tip).
inline constexpr double kSlopeBaseMm = 20.0;

/// A kind of sensor: its spec "id:P1:P2" (numbers after the id), how it is shown and built.
/// The table (control/sensor.cpp) is the one list the command line, the window, sessions and
/// the docs read; a new sensor is its class above and one row there.
struct SensorKind {
  const char* id;       ///< "gaussian"
  const char* syntax;   ///< "gaussian:S[:K]"
  const char* summary;  ///< One line for --help, tooltips and docs.
  const char* examples;  ///< Specs the window offers, ", "-separated: "gaussian:0.5, gaussian:1".
  /// The parameters' names, one letter each ("SK"), and how many of them must be given (the
  /// others are optional).
  const char* params;
  int required;
  /// What is wrong with the parameters (n of them, each a finite number): "S must be > 0 mm",
  /// or "".
  std::string (*check)(const double* p, int n);
  /// The sensor of valid parameters.
  std::unique_ptr<Sensor> (*make)(const double* p, int n);
};

/// Every kind of sensor, "ideal" first.
[[nodiscard]] std::span<const SensorKind> sensorKinds();
/// "ideal, gaussian:S[:K], ultrasound:S:D, fbg:K" for messages.
[[nodiscard]] std::string sensorSyntaxList();
/// Every kind's syntax and summary, for --help: "ideal (the true tip ...), gaussian:S[:K] (...)".
[[nodiscard]] std::string sensorHelp();
/// Every kind's examples, for the window's lists (open: other specs can be typed).
[[nodiscard]] SettingChoices sensorChoices();

/// An empty string if `spec` names a sensor of the table with valid parameters (for
/// example "ideal", "gaussian:S[:K]" with S > 0 mm, K ≥ 0, "ultrasound:S:D" with S > 0 mm,
/// 0 ≤ D < 1, "fbg:K" with K ≥ 0 per mm); otherwise why not.
[[nodiscard]] std::string validateSensorSpec(const std::string& spec);
/// The sensor of a spec; throws std::invalid_argument with validateSensorSpec's message.
[[nodiscard]] std::unique_ptr<Sensor> makeSensor(const std::string& spec);

}  // namespace needlelab
