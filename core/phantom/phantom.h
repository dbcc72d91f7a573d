#pragma once

#include <array>
#include <cstddef>
#include <optional>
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
  bool at_risk = false;  ///< Warn when a planned path or the needle passes near it.
  bool biopsy = false;   ///< The organ the targets should lie in (at most one).

  bool operator==(const Organ&) const = default;
};

/// Bounds on what a phantom holds, so that loading and drawing stay fast (phantoms/README.md,
/// "Ranges"; measured in BENCHMARKS.md, "Scale": 10⁴ targets open in the window in 0.6 s, 10⁵
/// took 26 s; 10⁵ organs took 9 s, 10⁵ outline points 0.5 s). The paper's phantom has 12 targets and 3
/// organs; a 13 × 13 template grid at 50 depths is 8,450 targets.
/// A slice image under the plan (MRI, ultrasound, a photograph of a gel phantom): pixel
/// (i, j) — column i, row j from the top-left — has its centre at
/// (origin_x + i·spacing_x, origin_y − j·spacing_y) mm (image rows run towards −y).
struct BackgroundImage {
  std::string file;  ///< Absolute in memory; written relative to the phantom or session file.
  bool has_spacing = false;  ///< false: a DICOM's own spacing (PixelSpacing, else ImagerPixelSpacing).
  std::array<double, 2> pixel_spacing_mm{1.0, 1.0};  ///< Along columns (x) and rows (y).
  std::array<double, 2> origin_mm{0.0, 0.0};          ///< Centre of the top-left pixel.
  double opacity = 0.6;
  /// The frame of a multi-frame DICOM shown (from 0); a PNG or JPEG has only frame 0.
  int frame = 0;

  bool operator==(const BackgroundImage&) const = default;
};
/// Empty when the background's numbers are in range, else what is wrong, naming the field as
/// the phantom file does ("background.pixel_spacing_mm[0]: …"): spacing 10⁻⁴–100 mm, origin
/// ±10⁴ mm, opacity 0–1, frame 0–kMaxBackgroundFrame, a file named.
[[nodiscard]] std::string validateBackground(const BackgroundImage& b);
/// The largest frame number a background may name (DICOM's NumberOfFrames is an IS, and
/// NeedleLab's pixel limit allows at most this many 1-pixel frames anyway).
inline constexpr int kMaxBackgroundFrame = 1 << 26;
/// The mm position of pixel (i, j)'s centre.
[[nodiscard]] std::array<double, 2> backgroundPixelToMm(const BackgroundImage& b, double i, double j);

inline constexpr std::size_t kMaxTargets = 10000;
inline constexpr std::size_t kMaxOrgans = 100;
inline constexpr std::size_t kMaxOutlinePoints = 100000;  ///< Per organ.

/// Where a plan's needle enters (phantoms/README.md, "Planning"): `kFree`, at the continuous
/// offset y_goal − δ(x_goal) that makes the straight insertion hit (MODEL.md §8); `kHole`, at
/// the centre of the template hole nearest to that offset (ties to the lower row), leaving
/// up to half a pitch for steering to correct.
enum class EntryMode { kFree, kHole };
/// "free" or "hole", as the phantom file and `--entry` spell it.
[[nodiscard]] const char* entryModeName(EntryMode mode);
/// The mode named "free" or "hole", or nullopt.
[[nodiscard]] std::optional<EntryMode> parseEntryMode(const std::string& name);

/// How the targets are planned (the phantom file's `planning` object).
struct PlanningParams {
  EntryMode entry = EntryMode::kFree;

  bool operator==(const PlanningParams&) const = default;
};

/// A phantom: the mechanics scene plus targets and display outlines (format:
/// phantoms/README.md, read and written by io/phantom_file.h).
struct Phantom {
  std::string name;
  std::string description;
  Scene scene;
  std::vector<Target> targets;
  std::vector<Organ> organs;
  std::optional<BackgroundImage> background;
  PlanningParams planning;

  /// The target with this id, or nullptr.
  [[nodiscard]] const Target* findTarget(int id) const;

  bool operator==(const Phantom&) const = default;
};

/// Validates targets against the scene: at most kMaxTargets, depth inside the tissue, finite,
/// unique ids.
/// Returns an empty string or "targets[i].field: what".
[[nodiscard]] std::string validateTargets(const Scene& scene, const std::vector<Target>& targets);

}  // namespace needlelab
