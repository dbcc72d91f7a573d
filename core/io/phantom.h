#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace needlelab {

/// A biopsy target on the sagittal slice (MODEL.md §8).
struct Target {
  int id = 0;
  std::string name;         ///< Optional label; empty means "Target <id>".
  double depth_mm = 0.0;    ///< x_goal.
  double y_mm = 0.0;        ///< y_goal, lateral deflection from the entry axis.
  double slope = 0.0;       ///< Reference tip slope dy/dx (1, not percent); 0 if unknown.
  bool has_slope = false;
};

/// An organ outline for display only: a closed polygon in the (x, y) plane, mm.
struct Organ {
  std::string name;
  std::vector<std::array<double, 2>> outline_mm;
};

/// A phantom file: the mechanics scene plus targets and display outlines.
struct Phantom {
  std::string name;
  std::string description;
  Scene scene;
  std::vector<Target> targets;
  std::vector<Organ> organs;

  /// The target with this id, or nullptr.
  [[nodiscard]] const Target* findTarget(int id) const;
};

/// A phantom file that cannot be used; what() names the file, the field and the problem.
class PhantomError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates a phantom file (format: phantoms/README.md). Throws PhantomError.
[[nodiscard]] Phantom loadPhantom(const std::filesystem::path& file);

/// Parses phantom JSON text; `source` names it in error messages. Throws PhantomError.
[[nodiscard]] Phantom parsePhantom(const std::string& text, const std::string& source);

/// Reads a phantom from a parsed JSON object; error paths get `prefix` (e.g. "phantom.").
[[nodiscard]] Phantom phantomFromJson(const nlohmann::json& doc, const std::string& source,
                                      const std::string& prefix);
/// The phantom as a JSON object (what phantomToJson prints).
[[nodiscard]] nlohmann::json phantomJson(const Phantom& phantom);

/// Serialises a phantom to JSON text that parsePhantom reads back unchanged.
[[nodiscard]] std::string phantomToJson(const Phantom& phantom);

/// Writes a phantom file atomically (temporary file, then rename).
void savePhantom(const Phantom& phantom, const std::filesystem::path& file);

/// Validates targets against the scene: depth inside the tissue, finite, unique ids.
/// Returns an empty string or "targets[i].field: what".
[[nodiscard]] std::string validateTargets(const Scene& scene, const std::vector<Target>& targets);

}  // namespace needlelab
