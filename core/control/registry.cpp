#include "control/registry.h"

#include <cmath>

#include <stdexcept>

#include "control/estimators/broyden.h"
#include "control/estimators/insertion_axis.h"
#include "control/estimators/model_based.h"
#include "control/estimators/predictive.h"
#include "control/predictive_law.h"
#include "io/numbers.h"
#include "refusal_words.h"

namespace needlelab {

namespace {

/// The reason controllerByName refuses a name with (refusal_words.h).
constexpr const char* kUnknownController = "unknown controller '%1' (accepted: %2)";

constexpr std::string_view kExactSuffix = "-exact";

// Data-driven kinds: one name each.
std::optional<ControllerSettings> parseData(std::string_view name) {
  if (name != "data") return std::nullopt;
  ControllerSettings s;
  s.kind = "data";
  s.name = std::string(name);
  s.regulate = true;
  return s;
}
std::optional<ControllerSettings> parseDataRaw(std::string_view name) {
  if (name != "data-raw") return std::nullopt;
  ControllerSettings s;
  s.kind = "data-raw";
  s.name = std::string(name);
  s.regulate = false;
  return s;
}
std::string nameData(const ControllerSettings&) { return "data"; }
std::string nameDataRaw(const ControllerSettings&) { return "data-raw"; }

// The open-loop baseline.
std::optional<ControllerSettings> parseNone(std::string_view name) {
  if (name != "none") return std::nullopt;
  ControllerSettings s;
  s.kind = "none";
  s.name = "none";
  s.regulate = false;
  return s;
}
std::string nameNone(const ControllerSettings&) { return "none"; }

// Mechanics-based kinds: "mech" with a model scale of "+50", "-50" or "*S", and "-exact" for
// the linearised Jacobian.
std::optional<ControllerSettings> parseMech(std::string_view name, bool exact) {
  std::string_view base = name;
  if (exact) {
    if (base.size() <= kExactSuffix.size() || !base.ends_with(kExactSuffix)) return std::nullopt;
    base.remove_suffix(kExactSuffix.size());
  }
  if (!base.starts_with("mech")) return std::nullopt;
  const std::string_view scale = base.substr(4);
  ControllerSettings s;
  s.kind = exact ? "mech-exact" : "mech";
  s.name = std::string(name);
  s.regulate = false;
  if (scale.empty()) {
    s.model_modulus_scale = 1.0;
  } else if (scale == "+50") {
    s.model_modulus_scale = 1.5;
  } else if (scale == "-50") {
    s.model_modulus_scale = 0.5;
  } else if (scale.starts_with("*")) {
    const std::optional<double> v = parseDecimal(scale.substr(1));
    if (!v || *v <= 0.0) return std::nullopt;
    s.model_modulus_scale = *v;
  } else {
    return std::nullopt;
  }
  return s;
}
std::string nameMech(const ControllerSettings& s, bool exact) {
  const double k = s.model_modulus_scale;
  std::string name = k == 1.0   ? "mech"
                     : k == 1.5 ? "mech+50"
                     : k == 0.5 ? "mech-50"
                                : "mech*" + shortestDecimal(k);
  return exact ? name + std::string(kExactSuffix) : name;
}

// The predictive family: "mpc" with a model scale as "mech" has ("mpc+50", "mpc-50",
// "mpc*S"); the model's exact linearisation along its rollout, no "-exact" variant.
std::optional<ControllerSettings> parseMpc(std::string_view name) {
  if (!name.starts_with("mpc")) return std::nullopt;
  // The scale as the mechanics-based names spell it.
  std::optional<ControllerSettings> s = parseMech("mech" + std::string(name.substr(3)), false);
  if (!s) return std::nullopt;
  s->kind = "mpc";
  s->name = std::string(name);
  return s;
}
std::string nameMpc(const ControllerSettings& s) { return "mpc" + nameMech(s, false).substr(4); }
std::unique_ptr<JacobianEstimator> makePredictive(const ControllerSettings& s, const Scene& nominal) {
  return std::make_unique<PredictiveEstimator>(s, nominal);
}
std::unique_ptr<Law> makePredictiveLaw(const ControllerSettings& s) {
  return std::make_unique<PredictiveLaw>(s);
}

std::unique_ptr<JacobianEstimator> makeBroyden(const ControllerSettings& s, const Scene&) {
  return std::make_unique<BroydenEstimator>(s);
}
std::unique_ptr<JacobianEstimator> makeCentralDifference(const ControllerSettings& s,
                                                         const Scene& nominal) {
  return std::make_unique<CentralDifferenceEstimator>(s, nominal);
}
std::unique_ptr<JacobianEstimator> makeExact(const ControllerSettings& s, const Scene& nominal) {
  return std::make_unique<ExactJacobianEstimator>(s, nominal);
}
std::unique_ptr<JacobianEstimator> makeInsertionAxis(const ControllerSettings&, const Scene&) {
  return std::make_unique<InsertionAxisEstimator>();
}
std::unique_ptr<Law> makeResolvedRate(const ControllerSettings& s) {
  return std::make_unique<ResolvedRateLaw>(s);
}
std::unique_ptr<Law> makeStraight(const ControllerSettings& s) {
  return std::make_unique<StraightInsertionLaw>(s);
}

// For people: the kind and its model, without the constraints. Every text here is one of
// kNameWords, which translators see.
constexpr const char* kNameWords[] = {
    "data-driven, regulated", "data-driven, unregulated", "no steering", "mechanics, true moduli",
    "mechanics %1 %",  // %1: the scale's change, signed ("−50")
    "mechanics ×%1",   // %1: the scale ("1.25")
    "%1, linearised J", "predictive, %1", "%1, λ ≥ %2", "%1, base ≤ %2 mm", "%1, template ≤ %2 mm",
    "target %1 · %2 · %3",  // target id · task · controller
    "path", "point"};

std::string displayData(const ControllerSettings&, const Words& w) { return w.say("data-driven, regulated"); }
std::string displayDataRaw(const ControllerSettings&, const Words& w) { return w.say("data-driven, unregulated"); }
std::string displayNone(const ControllerSettings&, const Words& w) { return w.say("no steering"); }
std::string displayMech(const ControllerSettings& s, bool exact, const Words& w) {
  const double k = s.model_modulus_scale;
  const double percent = std::round((k - 1.0) * 1000.0) / 10.0;
  std::string name = k == 1.0 ? w.say("mechanics, true moduli")
                     : std::abs(percent - (k - 1.0) * 100.0) < 1e-9
                         ? w.say("mechanics %1 %", {std::string(percent > 0 ? "+" : "−") + w.num(std::abs(percent))})
                         : w.say("mechanics ×%1", {w.num(k)});
  return exact ? w.say("%1, linearised J", {name}) : name;
}

std::string displayMpc(const ControllerSettings& s, const Words& w) {
  return w.say("predictive, %1", {displayMech(s, false, w)});
}

// The families. A new family: its value in ControllerFamily and a row here.
constexpr const char* kDataSettings[] = {"regulation_bound_mm", "probe_step_mm",
                                         "broyden_min_step_mm"};
constexpr const char* kModelSettings[] = {"model_modulus_scale", "fd_epsilon_mm", "min_stretch",
                                          "stretch_ascent_mm", "stretch_trust_region_mm"};
constexpr const char* kPredictiveSettings[] = {"model_modulus_scale", "min_stretch", "horizon_mm",
                                               "mpc_move_weight", "mpc_rate_weight"};
const ControllerFamilyInfo kFamilies[] = {
    {ControllerFamily::kDataDriven, "data-driven", "data-driven (Broyden)",
     "learns the Jacobian from its own moves: exploratory moves, then Broyden updates", false,
     kDataSettings},
    {ControllerFamily::kModelBased, "model-based", "mechanics-based (a model of the needle)",
     "takes the Jacobian from a mechanics model of its own, whose moduli are the plant's × a "
     "scale",
     true, kModelSettings},
    {ControllerFamily::kPredictive, "predictive", "predictive (a model, over a horizon)",
     "plans the moves of the next horizon of insertion with a mechanics model of its own and "
     "applies the first (receding horizon)",
     true, kPredictiveSettings},
    {ControllerFamily::kOpenLoop, "open-loop", "no steering",
     "the planned straight insertion, base and template held: the baseline", false, {}},
};

// The registry. A new controller: its estimator in control/estimators/, and a row here.
const ControllerKind kKinds[] = {
    {"data", ControllerFamily::kDataDriven, "data-driven (regulated)", "data",
     "Broyden-updated Jacobian from exploratory moves; lateral steps regulated to the bound",
     parseData, nameData, displayData, makeBroyden, makeResolvedRate},
    {"data-raw", ControllerFamily::kDataDriven, "data-driven (unregulated)", "data-raw",
     "Broyden-updated Jacobian from exploratory moves; lateral steps as computed", parseDataRaw,
     nameDataRaw, displayDataRaw, makeBroyden, makeResolvedRate},
    {"mech", ControllerFamily::kModelBased, "mechanics-based (central differences)",
     "mech, mech+50, mech-50, mech*S (S > 0)",
     "Jacobian by central differences of a model whose moduli are the plant's × scale (+50: "
     "×1.5, -50: ×0.5, *S: ×S)",
     [](std::string_view n) { return parseMech(n, false); },
     [](const ControllerSettings& s) { return nameMech(s, false); },
     [](const ControllerSettings& s, const Words& w) { return displayMech(s, false, w); },
     makeCentralDifference,
     makeResolvedRate},
    {"mech-exact", ControllerFamily::kModelBased, "mechanics-based (exact Jacobian)",
     "mech-exact, mech+50-exact, mech-50-exact, mech*S-exact (S > 0)",
     "Jacobian by linearising the model's equilibrium (one factorisation for all inputs)",
     [](std::string_view n) { return parseMech(n, true); },
     [](const ControllerSettings& s) { return nameMech(s, true); },
     [](const ControllerSettings& s, const Words& w) { return displayMech(s, true, w); }, makeExact,
     makeResolvedRate},
    {"mpc", ControllerFamily::kPredictive, "predictive (model predictive control)",
     "mpc, mpc+50, mpc-50, mpc*S (S > 0)",
     "Plans the moves of the next horizon_mm of insertion with a model whose moduli are the "
     "plant's × scale (+50: ×1.5, -50: ×0.5, *S: ×S); applies the first",
     parseMpc, nameMpc, displayMpc, makePredictive, makePredictiveLaw},
    {"none", ControllerFamily::kOpenLoop, "no steering (straight insertion)", "none",
     "The planned straight insertion to the target's depth, base and template held: the baseline",
     parseNone, nameNone, displayNone, makeInsertionAxis, makeStraight},
};

static_assert(std::size(kFamilies) == static_cast<std::size_t>(ControllerFamily::kOpenLoop) + 1,
              "a row in kFamilies for every ControllerFamily, in the enum's order");

}  // namespace

std::span<const ControllerKind> controllerKinds() { return kKinds; }

const ControllerKind* findControllerKind(std::string_view id) {
  for (const ControllerKind& k : kKinds) {
    if (id == k.id) return &k;
  }
  return nullptr;
}

std::string controllerKindList() {
  std::string out;
  for (const ControllerKind& k : kKinds) out += (out.empty() ? "" : ", ") + std::string(k.id);
  return out;
}

std::string acceptedControllerNames() {
  std::string out;
  for (const ControllerKind& k : kKinds) out += (out.empty() ? "" : ", ") + std::string(k.names);
  return out;
}

std::string controllerKindsHelp() {
  std::string out;
  for (const ControllerKind& k : kKinds) {
    out += (out.empty() ? "" : "; ") + std::string(k.names) + ": " + k.summary;
  }
  return out;
}

std::span<const ControllerFamilyInfo> controllerFamilies() { return kFamilies; }

const ControllerFamilyInfo& familyInfo(ControllerFamily family) {
  return kFamilies[static_cast<std::size_t>(family)];
}

bool familyReadsSetting(ControllerFamily family, std::string_view key) {
  bool someone_owns = false;
  for (const ControllerFamilyInfo& f : kFamilies) {
    for (const char* own : f.own_settings) {
      if (key != own) continue;
      if (f.family == family) return true;
      someone_owns = true;
    }
  }
  return !someone_owns;
}

ControllerSettings controllerByName(const std::string& name) {
  for (const ControllerKind& k : kKinds) {
    if (std::optional<ControllerSettings> s = k.parse(name)) return *s;
  }
  throw std::invalid_argument(refusal(kUnknownController, {name, acceptedControllerNames()}));
}

std::string controllerDisplayName(const ControllerSettings& s, const Words& w) {
  // The constraints that change what a run does, so that two runs differing only in them
  // are told apart on a legend.
  const ControllerKind* k = findControllerKind(s.kind);
  std::string name = k ? k->display_of(s, w) : s.name;
  if (s.min_stretch > 0.0) name = w.say("%1, λ ≥ %2", {name, w.num(s.min_stretch)});
  if (s.base_budget_mm > 0.0) name = w.say("%1, base ≤ %2 mm", {name, w.num(s.base_budget_mm)});
  if (s.template_budget_mm > 0.0) {
    name = w.say("%1, template ≤ %2 mm", {name, w.num(s.template_budget_mm)});
  }
  return name;
}

std::string runDisplayName(int target_id, Task task, const ControllerSettings& settings, const Words& w) {
  return w.say("target %1 · %2 · %3",
               {std::to_string(target_id), w.say(taskName(task)), controllerDisplayName(settings, w)});
}

std::span<const char* const> controllerNameWords() { return kNameWords; }

std::string controllerName(const ControllerSettings& settings) {
  const ControllerKind* k = findControllerKind(settings.kind);
  return k ? k->name_of(settings) : settings.name;
}

std::unique_ptr<JacobianEstimator> makeEstimator(const ControllerSettings& settings,
                                                 const Scene& nominal) {
  const ControllerKind* k = findControllerKind(settings.kind);
  if (!k) {
    throw std::invalid_argument("unknown controller kind '" + settings.kind + "' (" +
                                controllerKindList() + ")");
  }
  return k->make_estimator(settings, nominal);
}

std::unique_ptr<Law> makeLaw(const ControllerSettings& settings) {
  const ControllerKind* k = findControllerKind(settings.kind);
  if (!k) {
    throw std::invalid_argument("unknown controller kind '" + settings.kind + "' (" +
                                controllerKindList() + ")");
  }
  return k->make_law(settings);
}

std::vector<const char*> controllerNameRefusalWords() { return {kUnknownController}; }

}  // namespace needlelab
