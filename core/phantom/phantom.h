#pragma once

#include <array>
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

  bool operator==(const Target&) const = default;
};

/// An organ outline for display only: a closed polygon in the (x, y) plane, mm.
struct Organ {
  std::string name;
  std::vector<std::array<double, 2>> outline_mm;

  bool operator==(const Organ&) const = default;
};

/// A phantom: the mechanics scene plus targets and display outlines (format:
/// phantoms/README.md, read and written by io/phantom_file.h).
struct Phantom {
  std::string name;
  std::string description;
  Scene scene;
  std::vector<Target> targets;
  std::vector<Organ> organs;

  /// The target with this id, or nullptr.
  [[nodiscard]] const Target* findTarget(int id) const;

  bool operator==(const Phantom&) const = default;
};

/// Validates targets against the scene: depth inside the tissue, finite, unique ids.
/// Returns an empty string or "targets[i].field: what".
[[nodiscard]] std::string validateTargets(const Scene& scene, const std::vector<Target>& targets);

}  // namespace needlelab
