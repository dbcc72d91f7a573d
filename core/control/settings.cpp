#include "control/settings.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "control/registry.h"
#include "control/sensor.h"
#include "control/tip_filter.h"

namespace needlelab {

namespace {

using S = ControllerSettings;

// The table: adding a field to ControllerSettings means adding its row here; files, the
// command line and the controller panel follow.
const SettingField kFields[] = {
    {"kind", "Controller", "", "Which controller (see needlelab study --help)", &S::kind, 0, 0},
    {"name", "Label", "", "How tables and plots name the run", &S::name, 0, 0},
    {"kp", "Gains Kp (x, y, slope)", "1/step",
     "Proportional gains on the tip error [x, y, slope]: the fraction of the error removed per "
     "step",
     &S::kp, 0.0, 10.0},
    {"regulate", "Regulate lateral steps", "",
     "Scale both lateral steps down so that the larger stays within the lateral step bound "
     "(the paper's thresholding of the data-driven controller)",
     &S::regulate, 0, 0},
    {"regulation_bound_mm", "Lateral step bound", "mm",
     "Largest |Δy_base| or |Δy_template| per step when regulating", &S::regulation_bound_mm, 1e-6,
     100.0},
    {"probe_step_mm", "Exploratory move", "mm",
     "Size of the one move per input from which the data-driven controller estimates J⁽⁰⁾",
     &S::probe_step_mm, 1e-6, 10.0},
    {"broyden_min_step_mm", "Broyden minimum step", "mm",
     "No Broyden update after a move shorter than this", &S::broyden_min_step_mm, 0.0, 1.0},
    {"model_modulus_scale", "Model modulus scale", "×",
     "The mechanics-based controller's model: every layer's μ = the plant's × this (1.5: +50 %, "
     "0.5: −50 %)",
     &S::model_modulus_scale, 1e-3, 1e3},
    {"fd_epsilon_mm", "Difference step ε", "mm",
     "Step of the model's central differences (and the scale of the exact Jacobian's insertion "
     "derivative)",
     &S::fd_epsilon_mm, 1e-7, 1.0},
    {"max_insertion_step_mm", "Insertion step bound", "mm",
     "Largest |Δx_base| per step; the insertion is clipped, the lateral steps are not",
     &S::max_insertion_step_mm, 1e-3, 20.0},
    {"lateral_limit_mm", "Lateral workspace ±", "mm",
     "Base and template stay within ±this of the axis", &S::lateral_limit_mm, 0.1, 500.0},
    {"condition_bound", "Condition bound", "",
     "Damped least squares when cond(J) exceeds this", &S::condition_bound, 1.0, 1e16},
    {"goal_tolerance_mm", "Goal tolerance", "mm",
     "Success when the tip is this close to the target in (x, y)", &S::goal_tolerance_mm, 1e-3,
     50.0},
    {"max_steps", "Step limit", "steps", "The run fails after this many steps", &S::max_steps, 1,
     1e6},
    {"safety_min_stretch", "Safety stretch", "",
     "Abort when the tissue stretch λ falls below this (over-compression)",
     &S::safety_min_stretch, 0.0, 1.0},
    {"max_overshoot_mm", "Overshoot limit", "mm",
     "Abort when the tip passes the target depth by more than this", &S::max_overshoot_mm, 0.0,
     200.0},
    {"sensor", "Sensor", "", "How the tip is measured (ideal: the true tip)", &S::sensor, 0, 0},
    {"seed", "Random seed", "", "Seed of the run's random generator (sensor noise)", &S::seed, 0,
     0},
    {"filter", "Tip filter", "",
     "none: the controller uses each measurement as it is; kalman: a Kalman filter predicting with "
     "the controller's Jacobian",
     &S::filter, 0, 0},
    {"process_noise_mm", "Process noise (x, y)", "mm",
     "Kalman filter: how far the tip may move per step beyond the J·Δx prediction",
     &S::process_noise_mm, 1e-6, 100.0},
    {"process_noise_slope", "Process noise (slope)", "",
     "Kalman filter: the same for the tip slope", &S::process_noise_slope, 1e-8, 1.0},
};

}  // namespace

std::span<const SettingField> controllerSettingFields() { return kFields; }

const SettingField* controllerSettingField(const std::string& key) {
  for (const SettingField& f : kFields) {
    if (key == f.key) return &f;
  }
  return nullptr;
}

std::optional<SettingsProblem> checkControllerSettings(const ControllerSettings& s) {
  if (!findControllerKind(s.kind)) {
    return SettingsProblem{"kind", "unknown controller kind '" + s.kind + "' (" +
                                       controllerKindList() + ")"};
  }
  if (const std::string err = validateSensorSpec(s.sensor); !err.empty()) {
    return SettingsProblem{"sensor", err};
  }
  if (!tipFilterKind(s.filter)) {
    return SettingsProblem{"filter", "unknown filter '" + s.filter + "' (accepted: none, kalman)"};
  }
  for (const SettingField& f : kFields) {
    bool bad = false;
    double value = 0.0;
    auto check = [&](double v) {
      if (!bad && (!std::isfinite(v) || v < f.min || v > f.max)) {
        bad = true;
        value = v;
      }
    };
    if (const auto* d = std::get_if<double S::*>(&f.member)) check(s.**d);
    if (const auto* i = std::get_if<int S::*>(&f.member)) check(s.**i);
    if (const auto* v = std::get_if<Eigen::Vector3d S::*>(&f.member)) {
      for (int k = 0; k < 3; ++k) check((s.**v)[k]);
    }
    if (bad) {
      std::ostringstream m;
      m << value << " is outside [" << f.min << ", " << f.max << "]"
        << (*f.unit ? std::string(" ") + f.unit : std::string());
      return SettingsProblem{f.key, m.str()};
    }
  }
  return std::nullopt;
}

std::string validateControllerSettings(const ControllerSettings& s) {
  const std::optional<SettingsProblem> p = checkControllerSettings(s);
  return p ? "controller." + p->key + ": " + p->what : std::string();
}

}  // namespace needlelab
