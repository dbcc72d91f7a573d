#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace needlelab {

/// Settings of one controlled run: which controller (a kind of the registry,
/// control/registry.h), its gains and limits, how the tip is sensed. Defaults are MODEL.md
/// §7–8's. Every field is listed in controllerSettingFields(), from which files, the
/// command line and the controller panel read and write it.
struct ControllerSettings {
  std::string kind = "data";  ///< Registry id: "data", "data-raw", "mech", "mech-exact", "none".
  std::string name = "data";  ///< Label as the user named it ("mech+50"), for tables and plots.
  Eigen::Vector3d kp = Eigen::Vector3d(0.5, 1.0, 0.1);  ///< Gains on [x_tip, y_tip, k_tip].

  // Data-driven.
  bool regulate = true;               ///< Scale lateral steps down to regulation_bound_mm.
  double regulation_bound_mm = 0.5;   ///< Per-step bound of max(|Δy_base|, |Δy_template|).
  /// Exploratory move per input for J⁽⁰⁾; 0 (the default): it follows the sensor,
  /// exploratoryMoveMm (0.1 mm with the ideal sensor).
  double probe_step_mm = 0.0;
  double broyden_min_step_mm = 1e-9;  ///< No update when ‖Δx‖ is below this.

  // Mechanics-based.
  double model_modulus_scale = 1.0;  ///< The model's moduli = plant's × this (1.5: "+50 %").
  double fd_epsilon_mm = 1e-3;       ///< Central-difference step (and the exact J's ∂R/∂x scale).

  // Limits, reported when they act.
  double max_insertion_step_mm = 1.0;  ///< |Δx_base| per step.
  double lateral_limit_mm = 40.0;      ///< Workspace |y_base|, |y_template|.
  double condition_bound = 1e6;        ///< Damped least squares past this cond(J).

  // Stopping.
  double goal_tolerance_mm = 0.25;
  int max_steps = 400;
  double safety_min_stretch = 0.1;   ///< Abort when the tissue is compressed beyond this λ.
  double max_overshoot_mm = 10.0;    ///< Abort when the tip passes the goal depth by this.

  // Sensing and estimation.
  std::string sensor = "ideal";  ///< Sensor spec (control/sensor.h).
  std::uint64_t seed = 1;        ///< Seed of the run's random generator (sensor noise).
  std::string filter = "none";   ///< Tip estimate: "none" (the measurement) or "kalman".
  double process_noise_mm = 0.1;     ///< Kalman Q: error of the prediction per step (x, y), TipFilter.
  double process_noise_slope = 0.005;  ///< ... and of the slope.
  /// How the controller sees the target (control/target_sensor.h): "ideal" (where it is) or
  /// "ultrasound:S" (a noisy observation each step; the controller aims at its estimate).
  std::string target_sensor = "ideal";

  // Inputs and outputs of the controller's choosing (parseInputSelection / parseOutputSelection).
  std::string inputs = "insert,base,template";  ///< The inputs it moves; the others stay put.
  std::string outputs = "x,y,slope";            ///< The outputs it steers.
  /// Weighted least squares when fewer inputs than outputs, and the QP's tracking norm:
  /// weights on [x, y, slope]; all zero means the gains Kp.
  Eigen::Vector3d output_weights = Eigen::Vector3d::Zero();
  /// More inputs than outputs: "min-norm", "min-effort" (null-space pull of base and template
  /// back to their start) or "max-stretch" (null-space push up the model's stretch gradient).
  std::string redundancy = "min-norm";
  double nullspace_gain = 0.2;     ///< min-effort: fraction of the lateral offset pulled back per step.
  double stretch_ascent_mm = 0.2;  ///< max-stretch: null-space move per step along the stretch gradient.

  // Constraints of the law (a small QP per step when any is set).
  double base_budget_mm = 0.0;      ///< |y_base − y_base⁽⁰⁾| ≤ this; 0: no budget.
  double template_budget_mm = 0.0;  ///< |y_template − y_template⁽⁰⁾| ≤ this; 0: no budget.
  double min_stretch = 0.0;         ///< Predicted λ_min after each step ≥ this (model-based); 0: off.
  /// With min_stretch: |Δy_base|, |Δy_template| per step ≤ this, where the stretch's
  /// linearisation holds.
  double stretch_trust_region_mm = 1.0;

  // Predictive (the `mpc` kinds, control/predictive_law.h).
  /// How far ahead the plan looks: H = ⌈horizon_mm / max_insertion_step_mm⌉ insertion steps
  /// (at most kMaxHorizonSteps). 10 mm: the depth over which the bevel's drift is well
  /// predicted by the model's rollout, at ≈ 2 ms per step.
  double horizon_mm = 10.0;
  /// Weight of Σ_k ‖u_k − u⁽⁰⁾‖² (base and template away from their start, the effort P)
  /// against the tip error's weighted squares (mm² per mm²).
  double mpc_move_weight = 0.01;
  /// Weight of Σ_k ‖Δu_k‖² (base and template moves per step) likewise.
  double mpc_rate_weight = 0.1;

  bool operator==(const ControllerSettings&) const = default;
};

/// Where the window edits a setting: with the controller's kind (no field of its own: the
/// kind, its name, and the regulation that tells "data" from "data-raw"), in the main
/// form, behind "More settings", or with the law's inputs, outputs and constraints.
enum class SettingSection { kKind, kMain, kAdvanced, kLaw };

/// A value a text setting takes, and what it means.
struct SettingChoice {
  std::string value;
  std::string help;
};
/// The values of a text setting: all of them, or (`open`) examples of a syntax in which
/// others can be typed (the sensor's "gaussian:0.8").
struct SettingChoices {
  std::vector<SettingChoice> values;
  bool open = false;
};

/// One field of ControllerSettings: its key in files and on the command line, a label and
/// unit for people, what it does, its valid range (inclusive; numbers only), where the
/// window shows it and (text settings) the values it offers.
struct SettingField {
  using Member = std::variant<double ControllerSettings::*, int ControllerSettings::*,
                              bool ControllerSettings::*, Eigen::Vector3d ControllerSettings::*,
                              std::string ControllerSettings::*,
                              std::uint64_t ControllerSettings::*>;
  const char* key;
  const char* label;
  const char* unit;  ///< "" when dimensionless.
  const char* help;
  Member member;
  double min;
  double max;
  SettingSection section;
  SettingChoices (*choices)();  ///< nullptr: not a text setting with a list.
};

/// Every field of ControllerSettings, in a stable order.
[[nodiscard]] std::span<const SettingField> controllerSettingFields();

/// The field with this key, or nullptr.
[[nodiscard]] const SettingField* controllerSettingField(const std::string& key);

/// Which of three axes a controller uses: inputs [x_base, y_base, y_template] or outputs
/// [x_tip, y_tip, slope].
using AxisMask = std::array<bool, 3>;
/// "insert,base,template,bevel" in any order and any non-empty subset (bevel only with
/// insert); nullopt with `why`. The mask holds the three boundary inputs; selectsBevel says
/// whether the bevel is among them.
[[nodiscard]] std::optional<AxisMask> parseInputSelection(const std::string& text, std::string& why);
/// The inputs name the bevel (issue 28): the controller also chooses, per step, the fraction
/// of the new contact points placed with the bevel turned.
[[nodiscard]] bool selectsBevel(const std::string& inputs);
/// "x,y,slope" likewise.
[[nodiscard]] std::optional<AxisMask> parseOutputSelection(const std::string& text, std::string& why);
/// The law's redundancy resolutions ("min-norm", "min-effort", "max-stretch") with their help.
[[nodiscard]] SettingChoices redundancyChoices();
/// Whether `name` is one of them.
[[nodiscard]] bool isRedundancyName(const std::string& name);
/// The values of choices, ", "-separated, for messages and --help: "none, kalman".
[[nodiscard]] std::string choiceList(const SettingChoices& choices);
/// The values with their help, for --help: "none: the measurement as it is; kalman: ...".
[[nodiscard]] std::string choiceHelp(const SettingChoices& choices);

/// Any of the law's constraints (budgets, minimum stretch) is set: the step is a QP.
[[nodiscard]] bool hasLawConstraints(const ControllerSettings& s);
/// The settings need the general law: a subset of inputs or outputs, or constraints. The
/// default (all three of each, no constraints) takes the paper's square path, bit for bit.
[[nodiscard]] bool usesGeneralLaw(const ControllerSettings& s);
/// The settings need the model's stretch sensitivity (min_stretch or max-stretch).
[[nodiscard]] bool needsStretchSensitivity(const ControllerSettings& s);

/// Sets the field `key` from text as the command line gives it ("0.5", "true", "1,1,0.1",
/// "insert,template"). False with `why` (naming neither key nor file) if the key is unknown
/// or the text does not parse; ranges are checked by checkControllerSettings.
bool setControllerField(ControllerSettings& s, const std::string& key, const std::string& text,
                        std::string& why);

/// The field's value as the command line writes it ("0.5", "true", "1,1,0.1", "insert,base").
[[nodiscard]] std::string controllerFieldText(const ControllerSettings& s, const SettingField& f);

/// Every field (but `kind` and `name`) whose value differs from the defaults of the settings'
/// kind, as (key, text): what a report or a legend must print for a run to be reproduced.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> settingsDifferingFromKind(
    const ControllerSettings& s);

/// What is wrong with settings: the field's key and why.
struct SettingsProblem {
  std::string key;
  std::string what;
};
/// The first problem: an unknown kind or sensor, a number outside its field's range.
[[nodiscard]] std::optional<SettingsProblem> checkControllerSettings(const ControllerSettings& s);
/// An empty string if the settings are valid, otherwise "controller.<key>: what".
[[nodiscard]] std::string validateControllerSettings(const ControllerSettings& s);

}  // namespace needlelab
