#include "control/settings.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "control/horizon.h"
#include "control/registry.h"
#include "control/sensor.h"
#include "control/target_sensor.h"
#include "control/tip_filter.h"
#include "io/numbers.h"
#include "refusal_words.h"
#include "sim/scene.h"
#include "words.h"

namespace needlelab {

namespace {

// The reasons checkControllerSettings and the selections give (refusal_words.h).
constexpr const char* kUnknownKind = "unknown controller kind '%1' (%2)";
constexpr const char* kUnknownFilter = "unknown filter '%1' (accepted: %2)";
constexpr const char* kUnknownRedundancy = "unknown redundancy resolution '%1' (accepted: %2)";
constexpr const char* kNeedsModel =
    "needs a mechanics-based controller (its model predicts the tissue stretch); '%1' has none";
constexpr const char* kHorizonSteps = "at most %1 insertion steps of max_insertion_step_mm (%2 mm)";
constexpr const char* kNotOneOf = "'%1' is not one of %2";
constexpr const char* kGivenTwice = "'%1' is given twice";
constexpr const char* kGiveOne = "give at least one of %1";
constexpr const char* kBevelNeedsInsert = "bevel steers only as the needle advances: give insert with it";

using S = ControllerSettings;
using Section = SettingSection;

SettingChoices inputChoices() {
  return {{{"insert,base,template", "all three inputs"},
           {"insert,template", "the base held"},
           {"insert,base", "the template held"},
           {"base,template", "the insertion held"},
           {"insert,bevel", "bevel steering: the insertion and the bevel's turns"},
           {"insert,base,template,bevel", "shape manipulation and bevel steering together"}},
          true};
}
SettingChoices outputChoices() {
  return {{{"x,y,slope", "all three outputs"},
           {"x,y", "the tip's position, not its slope"},
           {"y,slope", "the lateral position and the slope"},
           {"x,slope", "the depth and the slope"}},
          true};
}

// The table: adding a field to ControllerSettings means adding its row here; files, the
// command line and the controller panel follow (its section says where the panel shows it;
// a setting only one family reads is listed in that family's row, control/registry.cpp).
const SettingField kFields[] = {
    {"kind", "Controller", "", "Which controller (see needlelab study --help)", &S::kind, 0, 0, Section::kKind, nullptr},
    {"name", "Label", "", "How tables and plots name the run", &S::name, 0, 0, Section::kKind, nullptr},
    {"kp", "Gains Kp (x, y, slope)", "1/step",
     "Proportional gains on the tip error [x, y, slope]: the fraction of the error removed per "
     "step",
     &S::kp, 0.0, 10.0, Section::kMain, nullptr},
    {"regulate", "Regulate lateral steps", "",
     "Scale both lateral steps down so that the larger stays within the lateral step bound "
     "(the paper's thresholding of the data-driven controller)",
     &S::regulate, 0, 0, Section::kKind, nullptr},
    {"regulation_bound_mm", "Lateral step bound", "mm",
     "Largest |Δy_base| or |Δy_template| per step when regulating", &S::regulation_bound_mm, 1e-6,
     100.0, Section::kMain, nullptr},
    {"probe_step_mm", "Exploratory move", "mm",
     "Size of the one move per input from which the data-driven controller estimates J⁽⁰⁾; 0: "
     "it follows the sensor's lateral noise σ, 4σ within [0.1, 2] mm (0.1 mm with the ideal "
     "sensor, 2 mm with a 0.5 mm tracker)",
     &S::probe_step_mm, 0.0, 10.0, Section::kAdvanced, nullptr},
    {"broyden_min_step_mm", "Broyden minimum step", "mm",
     "No Broyden update after a move shorter than this", &S::broyden_min_step_mm, 0.0, 1.0, Section::kAdvanced, nullptr},
    {"model_modulus_scale", "Model modulus scale", "×",
     "The mechanics-based controller's model: every layer's μ = the plant's × this (1.5: +50 %, "
     "0.5: −50 %)",
     &S::model_modulus_scale, 1e-3, 1e3, Section::kMain, nullptr},
    {"fd_epsilon_mm", "Difference step ε", "mm",
     "Step of the model's central differences (and the scale of the exact Jacobian's insertion "
     "derivative)",
     &S::fd_epsilon_mm, 1e-7, 1.0, Section::kAdvanced, nullptr},
    {"max_insertion_step_mm", "Insertion step bound", "mm",
     "Largest |Δx_base| per step; the insertion is clipped, the lateral steps are not",
     &S::max_insertion_step_mm, 1e-3, 20.0, Section::kMain, nullptr},
    {"lateral_limit_mm", "Lateral workspace ±", "mm",
     "Base and template stay within ±this of the axis (at most the model's lateral range)",
     &S::lateral_limit_mm, 0.1, kRanges.lateral_mm.max, Section::kMain, nullptr},
    {"condition_bound", "Condition bound", "",
     "Damped least squares when cond(J) exceeds this", &S::condition_bound, 1.0, 1e16, Section::kAdvanced, nullptr},
    {"goal_tolerance_mm", "Goal tolerance", "mm",
     "Success when the tip is this close to the target in (x, y)", &S::goal_tolerance_mm, 1e-3,
     50.0, Section::kMain, nullptr},
    {"max_steps", "Step limit", "steps", "The run fails after this many steps", &S::max_steps, 1,
     1e6, Section::kMain, nullptr},
    {"safety_min_stretch", "Safety stretch", "",
     "Abort when the tissue stretch λ falls below this (over-compression)",
     &S::safety_min_stretch, 0.0, 1.0, Section::kAdvanced, nullptr},
    {"max_overshoot_mm", "Overshoot limit", "mm",
     "Abort when the tip passes the target depth by more than this", &S::max_overshoot_mm, 0.0,
     200.0, Section::kAdvanced, nullptr},
    {"sensor", "Sensor", "", "How the tip is measured (ideal: the true tip)", &S::sensor, 0, 0, Section::kMain, sensorChoices},
    {"seed", "Random seed", "", "Seed of the run's random generator (sensor noise)", &S::seed, 0,
     0, Section::kAdvanced, nullptr},
    {"filter", "Tip filter", "",
     "How the controller estimates the tip from the measurements",
     &S::filter, 0, 0, Section::kMain, tipFilterChoices},
    {"process_noise_mm", "Process noise (x, y)", "mm",
     "Kalman filter: how far the tip may move per step beyond its prediction (the insertion "
     "kinematics and the lateral inputs' predicted effect)",
     &S::process_noise_mm, 1e-6, 100.0, Section::kAdvanced, nullptr},
    {"process_noise_slope", "Process noise (slope)", "",
     "Kalman filter: the same for the tip slope", &S::process_noise_slope, 1e-8, 1.0, Section::kAdvanced, nullptr},
    {"target_sensor", "Target sensor", "",
     "How the target is seen: ideal (where it is, moved with its tissue) or ultrasound:S (a "
     "noisy observation of S mm each step; the controller aims at its running estimate)",
     &S::target_sensor, 0, 0, Section::kMain, targetSensorChoices},
    {"inputs", "Inputs", "",
     "The inputs the controller moves, any of insert (x_base), base (y_base), template "
     "(y_template), bevel (the fraction of the next step's contact points placed with the "
     "bevel turned by 180°; needs insert); the others stay where they start",
     &S::inputs, 0, 0, Section::kLaw, inputChoices},
    {"outputs", "Outputs", "", "The tip outputs it steers, any of x, y, slope", &S::outputs, 0, 0, Section::kLaw, outputChoices},
    {"output_weights", "Output weights (x, y, slope)", "",
     "Weights of the least-squares step when there are fewer inputs than outputs, and of the "
     "constrained step's tracking; 0, 0, 0: the gains Kp",
     &S::output_weights, 0.0, 1e6, Section::kLaw, nullptr},
    {"redundancy", "Redundancy", "",
     "More inputs than outputs: what the step does in the null space of J",
     &S::redundancy, 0, 0, Section::kLaw, redundancyChoices},
    {"nullspace_gain", "Null-space gain", "1/step",
     "min-effort: the fraction of the base and template offsets pulled back per step",
     &S::nullspace_gain, 0.0, 1.0, Section::kLaw, nullptr},
    {"stretch_ascent_mm", "Stretch ascent", "mm",
     "max-stretch: the null-space move per step along the stretch gradient",
     &S::stretch_ascent_mm, 0.0, 10.0, Section::kLaw, nullptr},
    {"base_budget_mm", "Base budget ±", "mm",
     "The base never moves further than this from where it started (0: no budget)",
     &S::base_budget_mm, 0.0, 500.0, Section::kLaw, nullptr},
    {"template_budget_mm", "Template budget ±", "mm",
     "The template never moves further than this from where it started (0: no budget)",
     &S::template_budget_mm, 0.0, 500.0, Section::kLaw, nullptr},
    {"min_stretch", "Minimum stretch", "",
     "Each step keeps the model's predicted minimum tissue stretch λ at or above this "
     "(mechanics-based controllers; 0: off)",
     &S::min_stretch, 0.0, 0.999, Section::kLaw, nullptr},
    {"stretch_trust_region_mm", "Stretch trust region", "mm",
     "With a minimum stretch: the largest base and template move per step, within which the "
     "model's linearised stretch prediction holds",
     &S::stretch_trust_region_mm, 0.01, 50.0, Section::kLaw, nullptr},
    // Predictive controllers (mpc).
    {"horizon_mm", "Prediction horizon", "mm",
     "Predictive controllers: how far ahead of the tip the plan looks, in insertion depth; it "
     "is planned in steps of the insertion step bound (at most 30 steps)",
     &S::horizon_mm, 1e-3, 200.0, Section::kMain, nullptr},
    {"mpc_move_weight", "Move weight", "mm²/mm²",
     "Predictive controllers: cost of base and template standing away from their start (the "
     "effort), per mm² and predicted step, against the tip error's weighted mm²",
     &S::mpc_move_weight, 0.0, 1e6, Section::kMain, nullptr},
    {"mpc_rate_weight", "Rate weight", "mm²/mm²",
     "Predictive controllers: cost of each base and template move per step, per mm², against "
     "the tip error's weighted mm²",
     &S::mpc_rate_weight, 0.0, 1e6, Section::kMain, nullptr},
};

std::optional<AxisMask> parseSelection(const std::string& text, const char* const names[3],
                                       const char* accepted, std::string& why) {
  AxisMask mask{false, false, false};
  std::size_t pos = 0;
  bool any = false;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    int which = -1;
    for (int k = 0; k < 3; ++k) {
      if (item == names[k]) which = k;
    }
    if (which < 0) {
      why = refusal(kNotOneOf, {item, accepted});
      return std::nullopt;
    }
    if (mask[which]) {
      why = refusal(kGivenTwice, {item});
      return std::nullopt;
    }
    mask[which] = any = true;
    pos = comma + 1;
  }
  if (!any) {
    why = refusal(kGiveOne, {accepted});
    return std::nullopt;
  }
  return mask;
}

}  // namespace

std::optional<AxisMask> parseInputSelection(const std::string& text, std::string& why) {
  static const char* const names[3] = {"insert", "base", "template"};
  // The bevel (issue 28) is a fourth input outside the mask of the three boundary inputs.
  std::string rest;
  int bevels = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    if (item == "bevel") {
      ++bevels;
    } else {
      rest += (rest.empty() ? "" : ",") + item;
    }
    pos = comma + 1;
  }
  if (bevels > 1) {
    why = refusal(kGivenTwice, {"bevel"});
    return std::nullopt;
  }
  if (bevels == 1 && rest.empty()) {
    why = refusal(kBevelNeedsInsert);
    return std::nullopt;
  }
  const char* accepted = "insert, base, template, bevel";
  const std::optional<AxisMask> mask = parseSelection(rest, names, accepted, why);
  if (mask && bevels == 1 && !(*mask)[0]) {
    why = refusal(kBevelNeedsInsert);
    return std::nullopt;
  }
  return mask;
}

bool selectsBevel(const std::string& inputs) {
  std::size_t pos = 0;
  while (pos <= inputs.size()) {
    const std::size_t comma = std::min(inputs.find(',', pos), inputs.size());
    if (inputs.compare(pos, comma - pos, "bevel") == 0) return true;
    pos = comma + 1;
  }
  return false;
}

std::optional<AxisMask> parseOutputSelection(const std::string& text, std::string& why) {
  static const char* const names[3] = {"x", "y", "slope"};
  return parseSelection(text, names, "x, y, slope", why);
}

SettingChoices redundancyChoices() {
  return {{{"min-norm", "the smallest step"},
           {"min-effort", "pull base and template back to their start in the null space"},
           {"max-stretch", "raise the model's minimum tissue stretch in the null space (model-based)"}},
          false};
}

bool isRedundancyName(const std::string& name) {
  for (const SettingChoice& c : redundancyChoices().values) {
    if (c.value == name) return true;
  }
  return false;
}

std::string choiceHelp(const SettingChoices& choices) {
  std::string out;
  for (const SettingChoice& c : choices.values) {
    out += (out.empty() ? "" : "; ") + c.value + ": " + c.help;
  }
  return out;
}

std::string choiceList(const SettingChoices& choices) {
  std::string out;
  for (const SettingChoice& c : choices.values) out += (out.empty() ? "" : ", ") + c.value;
  return out;
}

bool hasLawConstraints(const ControllerSettings& s) {
  return s.base_budget_mm > 0.0 || s.template_budget_mm > 0.0 || s.min_stretch > 0.0;
}

bool usesGeneralLaw(const ControllerSettings& s) {
  const ControllerSettings defaults;
  return s.inputs != defaults.inputs || s.outputs != defaults.outputs || hasLawConstraints(s);
}

bool needsStretchSensitivity(const ControllerSettings& s) {
  return s.min_stretch > 0.0 || s.redundancy == "max-stretch";
}

bool setControllerField(ControllerSettings& s, const std::string& key, const std::string& text,
                        std::string& why) {
  const SettingField* f = controllerSettingField(key);
  if (!f) {
    why = "unknown controller setting";
    return false;
  }
  auto number = [&](double& out) {
    const std::optional<double> v = parseDecimal(text);
    if (!v) why = "'" + text + "' is not a decimal number";
    if (v) out = *v;
    return v.has_value();
  };
  if (const auto* d = std::get_if<double S::*>(&f->member)) return number(s.**d);
  if (const auto* i = std::get_if<int S::*>(&f->member)) {
    const std::optional<int> v = parseInteger(text);
    if (!v) {
      why = "'" + text + "' is not an integer";
      return false;
    }
    s.**i = *v;
    return true;
  }
  if (const auto* b = std::get_if<bool S::*>(&f->member)) {
    if (text != "true" && text != "false" && text != "1" && text != "0") {
      why = "'" + text + "' is not true or false";
      return false;
    }
    s.**b = text == "true" || text == "1";
    return true;
  }
  if (const auto* v = std::get_if<Eigen::Vector3d S::*>(&f->member)) {
    Eigen::Vector3d out;
    std::size_t pos = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t comma = k < 2 ? text.find(',', pos) : text.size();
      if (comma == std::string::npos || (k == 2 && text.find(',', pos) != std::string::npos)) {
        why = "'" + text + "' is not three comma-separated numbers";
        return false;
      }
      const std::optional<double> x = parseDecimal(text.substr(pos, comma - pos));
      if (!x) {
        why = "'" + text + "' is not three comma-separated numbers";
        return false;
      }
      out[k] = *x;
      pos = comma + 1;
    }
    s.**v = out;
    return true;
  }
  if (const auto* u = std::get_if<std::uint64_t S::*>(&f->member)) {
    const std::optional<unsigned long long> v = parseUnsigned64(text);
    if (!v) {
      why = "'" + text + "' is not a non-negative integer";
      return false;
    }
    s.**u = *v;
    return true;
  }
  s.*std::get<std::string S::*>(f->member) = text;
  return true;
}

std::span<const SettingField> controllerSettingFields() { return kFields; }

const SettingField* controllerSettingField(const std::string& key) {
  for (const SettingField& f : kFields) {
    if (key == f.key) return &f;
  }
  return nullptr;
}

std::optional<SettingsProblem> checkControllerSettings(const ControllerSettings& s) {
  if (!findControllerKind(s.kind)) {
    return SettingsProblem{"kind", refusal(kUnknownKind, {s.kind, controllerKindList()})};
  }
  if (const std::string err = validateSensorSpec(s.sensor); !err.empty()) {
    return SettingsProblem{"sensor", err};
  }
  if (const std::string err = validateTargetSensorSpec(s.target_sensor); !err.empty()) {
    return SettingsProblem{"target_sensor", err};
  }
  if (!tipFilterKind(s.filter)) {
    return SettingsProblem{"filter", refusal(kUnknownFilter, {s.filter, choiceList(tipFilterChoices())})};
  }
  std::string why;
  if (!parseInputSelection(s.inputs, why)) return SettingsProblem{"inputs", why};
  if (!parseOutputSelection(s.outputs, why)) return SettingsProblem{"outputs", why};
  if (!isRedundancyName(s.redundancy)) {
    return SettingsProblem{"redundancy",
                           refusal(kUnknownRedundancy, {s.redundancy, choiceList(redundancyChoices())})};
  }
  if (needsStretchSensitivity(s) && !familyInfo(findControllerKind(s.kind)->family).has_model) {
    return SettingsProblem{s.min_stretch > 0.0 ? "min_stretch" : "redundancy", refusal(kNeedsModel, {s.kind})};
  }
  if (s.kind == "mpc" && s.max_insertion_step_mm > 0.0 &&
      std::ceil(s.horizon_mm / s.max_insertion_step_mm - 1e-9) > kMaxHorizonSteps) {
    return SettingsProblem{"horizon_mm",
                           refusal(kHorizonSteps, {std::to_string(kMaxHorizonSteps),
                                                shortestDecimal(kMaxHorizonSteps * s.max_insertion_step_mm)})};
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

std::string controllerFieldText(const ControllerSettings& s, const SettingField& f) {
  return std::visit(
      [&](auto member) -> std::string {
        const auto& v = s.*member;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return shortestDecimal(v);
        } else if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
          return shortestDecimal(v[0]) + "," + shortestDecimal(v[1]) + "," + shortestDecimal(v[2]);
        } else {
          return std::to_string(v);
        }
      },
      f.member);
}

std::vector<std::pair<std::string, std::string>> settingsDifferingFromKind(const ControllerSettings& s) {
  std::vector<std::pair<std::string, std::string>> out;
  const ControllerKind* k = findControllerKind(s.kind);
  if (!k) return out;
  ControllerSettings defaults;
  defaults.kind = s.kind;
  defaults.model_modulus_scale = s.model_modulus_scale;  // part of the kind's name ("mech+50")
  const std::optional<ControllerSettings> parsed = k->parse(k->name_of(defaults));
  if (parsed) defaults = *parsed;
  for (const SettingField& f : kFields) {
    if (std::string_view(f.key) == "kind" || std::string_view(f.key) == "name") continue;
    const std::string text = controllerFieldText(s, f);
    if (text != controllerFieldText(defaults, f)) out.emplace_back(f.key, text);
  }
  return out;
}

std::string validateControllerSettings(const ControllerSettings& s) {
  const std::optional<SettingsProblem> p = checkControllerSettings(s);
  return p ? "controller." + p->key + ": " + p->what : std::string();
}

std::vector<const char*> settingsRefusalWords() {
  return {kUnknownKind, kUnknownFilter, kUnknownRedundancy, kNeedsModel, kHorizonSteps,
          kNotOneOf,    kGivenTwice,    kGiveOne,           kBevelNeedsInsert};
}

}  // namespace needlelab
