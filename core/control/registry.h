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

namespace needlelab {

/// A kind of controller: how it is named, shown and built. The registry's table
/// (control/registry.cpp) is the one list the command line, the window, sessions and the
/// study read; a new controller is a new estimator file plus one row there.
struct ControllerKind {
  const char* id;            ///< Settings' `kind`: "data", "mech-exact", ...
  const char* display_name;  ///< For people: "data-driven (regulated)".
  const char* summary;       ///< One line for --help and tooltips.
  bool model_based;          ///< Uses model_modulus_scale (a model of its own).
  /// Settings of this kind for a study name ("mech+50-exact"), or nullopt if the name is
  /// not of this kind.
  std::optional<ControllerSettings> (*parse)(std::string_view name);
  /// The study name of settings of this kind ("mech+50" for a ×1.5 model).
  std::string (*name_of)(const ControllerSettings& settings);
  /// The Jacobian source of a run; the controller's model (if any) is `nominal` with the
  /// settings' modulus scale.
  std::unique_ptr<JacobianEstimator> (*make_estimator)(const ControllerSettings& settings,
                                                       const Scene& nominal);
  /// How it moves the inputs.
  std::unique_ptr<Law> (*make_law)(const ControllerSettings& settings);
};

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
[[nodiscard]] std::string controllerDisplayName(const ControllerSettings& settings);

/// A run for people: "target 9 · path · mechanics −50 %" (chart legends, kept runs).
[[nodiscard]] std::string runDisplayName(int target_id, Task task, const ControllerSettings& settings);

/// The accepted names, for --help and error messages.
[[nodiscard]] std::string acceptedControllerNames();

/// The Jacobian source of a run with these settings (throws std::invalid_argument for an
/// unknown kind).
[[nodiscard]] std::unique_ptr<JacobianEstimator> makeEstimator(const ControllerSettings& settings,
                                                               const Scene& nominal);
/// The law of a run with these settings (likewise).
[[nodiscard]] std::unique_ptr<Law> makeLaw(const ControllerSettings& settings);

}  // namespace needlelab
