#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "control/jacobian_estimator.h"
#include "control/law.h"
#include "control/settings.h"
#include "control/task.h"
#include "sim/scene.h"
#include "words.h"

namespace needlelab {

/// The families of controllers: where a kind's Jacobian comes from. A new family is one
/// value here and one row in the family table (control/registry.cpp).
enum class ControllerFamily {
  kDataDriven,  ///< Learns J from its own moves (Broyden).
  kModelBased,  ///< J from a model of the needle and tissue of its own.
  kPredictive,  ///< Plans over a horizon with a model of its own (model predictive control).
  kOpenLoop,    ///< Does not steer (the baseline).
};

/// A family: how it is named and shown, and which settings only its kinds read.
struct ControllerFamilyInfo {
  ControllerFamily family;
  const char* id;            ///< "data-driven", "model-based", ...
  const char* display_name;  ///< For lists: "data-driven (Broyden)".
  const char* summary;       ///< One line for --help, tooltips and docs.
  /// It has a model of the tissue of its own, which predicts the stretch (min_stretch,
  /// max-stretch need one).
  bool has_model;
  /// The keys of the settings (controllerSettingFields()) that only this family reads; a
  /// setting no family lists is read by every kind.
  std::span<const char* const> own_settings;
};

/// A kind of controller: how it is named, shown and built. The registry's table
/// (control/registry.cpp) is the one list the command line, the window, sessions, the study
/// and the docs read; a new controller is a new estimator file plus one row there.
struct ControllerKind {
  const char* id;            ///< Settings' `kind`: "data", "mech-exact", ...
  ControllerFamily family;
  const char* display_name;  ///< For lists: "data-driven (regulated)".
  /// The study names it accepts, for --help and messages, ", "-separated; a number in them
  /// is S: "mech, mech+50, mech-50, mech*S (S > 0)".
  const char* names;
  const char* summary;  ///< One line for --help, tooltips and docs.
  /// Settings of this kind for a study name ("mech+50-exact"), or nullopt if the name is
  /// not of this kind.
  std::optional<ControllerSettings> (*parse)(std::string_view name);
  /// The study name of settings of this kind ("mech+50" for a ×1.5 model).
  std::string (*name_of)(const ControllerSettings& settings);
  /// The kind and its model for people, without the constraints: "mechanics −50 %".
  std::string (*display_of)(const ControllerSettings& settings, const Words& words);
  /// The Jacobian source of a run; the controller's model (if any) is `nominal` with the
  /// settings' modulus scale.
  std::unique_ptr<JacobianEstimator> (*make_estimator)(const ControllerSettings& settings,
                                                       const Scene& nominal);
  /// How it moves the inputs.
  std::unique_ptr<Law> (*make_law)(const ControllerSettings& settings);
};

/// Every family, in the order of the enum.
[[nodiscard]] std::span<const ControllerFamilyInfo> controllerFamilies();
/// The row of a family.
[[nodiscard]] const ControllerFamilyInfo& familyInfo(ControllerFamily family);
/// Whether kinds of this family read the setting `key` (the panel disables the others).
[[nodiscard]] bool familyReadsSetting(ControllerFamily family, std::string_view key);

/// Every kind, in the order the window lists them.
[[nodiscard]] std::span<const ControllerKind> controllerKinds();
/// The kind with this id, or nullptr.
[[nodiscard]] const ControllerKind* findControllerKind(std::string_view id);
/// "data, data-raw, mech, mech-exact" for messages.
[[nodiscard]] std::string controllerKindList();

/// Settings for a study name: "data" (regulated Broyden), "data-raw" (unregulated),
/// "mech+50", "mech-50", "mech" and "mech*S" (any scale S > 0), each mechanics-based one
/// with an "-exact" suffix for the linearised Jacobian ("mech+50-exact"), and "none" (the
/// planned straight insertion without steering). The settings'
/// `name` is the name as given. Throws std::invalid_argument naming the bad name and the
/// accepted ones.
[[nodiscard]] ControllerSettings controllerByName(const std::string& name);

/// The study name of the settings' kind and parameters (controllerByName(name) gives the
/// same kind and scale back).
[[nodiscard]] std::string controllerName(const ControllerSettings& settings);

/// The controller as people name it, for legends and tables: "data-driven, regulated",
/// "mechanics −50 %", "mechanics ×1.25, linearised J", "no steering".
/// In English unless `words` says otherwise (the window's language).
[[nodiscard]] std::string controllerDisplayName(const ControllerSettings& settings, const Words& words = {});

/// A run for people: "target 9 · path · mechanics −50 %" (chart legends, kept runs).
[[nodiscard]] std::string runDisplayName(int target_id, Task task, const ControllerSettings& settings,
                                         const Words& words = {});
/// Every text the two names above pass through Words::say, for translators.
[[nodiscard]] std::span<const char* const> controllerNameWords();

/// The accepted names, for --help and error messages: every kind's `names`.
[[nodiscard]] std::string acceptedControllerNames();
/// Every kind with its names and summary, for --help: "data: Broyden-updated ...; ...".
[[nodiscard]] std::string controllerKindsHelp();

/// The Jacobian source of a run with these settings (throws std::invalid_argument for an
/// unknown kind).
[[nodiscard]] std::unique_ptr<JacobianEstimator> makeEstimator(const ControllerSettings& settings,
                                                               const Scene& nominal);
/// The law of a run with these settings (likewise).
[[nodiscard]] std::unique_ptr<Law> makeLaw(const ControllerSettings& settings);

}  // namespace needlelab
