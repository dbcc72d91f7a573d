#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tissue/rest_path.h"
#include "tissue/tissue.h"

namespace needlelab {

/// Prescribed motion of one layer's tissue (phantoms/README.md, "Motion"; issue 27, "A tissue
/// that moves"): the tissue is displaced by (axial_mm, lateral_mm) times a ramp of the tip's
/// depth x_tip, 0 up to from_depth_mm and 1 from to_depth_mm on (linear between; equal
/// depths: a step at that depth; both 0: displaced from the start). Its contact points, the
/// targets and organs in it move with it; axially its boundaries move too and the touching
/// layers in front and behind stretch to stay in contact (no gap, no overlap).
struct LayerMotion {
  std::string layer;  ///< The moving layer's name.
  double lateral_mm = 0.0;
  double axial_mm = 0.0;
  double from_depth_mm = 0.0;
  double to_depth_mm = 0.0;
  /// Motion driven by the needle (instead of lateral_mm): the layer's tissue is held by a
  /// lateral spring of this stiffness K (N/mm), and its lateral displacement u is solved with
  /// the needle's equilibrium, K·u = F, F the needle's lateral force on the layer's tissue
  /// (NeedleModel; phantoms/README.md, "Motion"). Axial ramp motion may combine with it.
  std::optional<double> support_n_per_mm;

  /// The ramp at tip depth x_tip, in [0, 1].
  [[nodiscard]] double ramp(double x_tip_mm) const;
  /// Is the lateral displacement solved (a support) rather than prescribed?
  [[nodiscard]] bool supported() const { return support_n_per_mm.has_value(); }

  bool operator==(const LayerMotion&) const = default;
};

/// Where the moving tissue is now (part of the simulation state). Empty for a scene without
/// motion, which then behaves exactly as before motion existed.
struct TissueMotionState {
  std::vector<Layer> layers;       ///< The layers where they are now (only x_start/x_end move).
  std::vector<double> lateral_mm;  ///< Per layer, the lateral displacement of its tissue.
  /// Per layer, the needle's lateral force on a supported layer's tissue at the last
  /// equilibrium (N; 0 for the others). K·lateral_mm equals it to the solver's tolerance.
  std::vector<double> force_n;
  /// Which motion this is: a new value (unique in the process) whenever it changes, so that a
  /// solver cache keyed on it sees a change and copies of a state share it.
  std::uint64_t serial = 0;

  [[nodiscard]] bool active() const { return !layers.empty(); }
};

/// A new motion serial (TissueMotionState::serial), unique in the process; thread-safe.
[[nodiscard]] std::uint64_t nextMotionSerial();

/// One moving layer's displacement now, in the order of the scene's motion entries.
struct LayerShift {
  std::string layer;
  double lateral_mm = 0.0;
  double axial_mm = 0.0;  ///< Of the layer's start.
  /// For a supported layer, the needle's lateral force on its tissue (N); none otherwise.
  std::optional<double> force_n;

  bool operator==(const LayerShift&) const = default;
};

/// The layers and lateral displacements of the motion at tip depth x_tip (`planned` the
/// layers as planned). Throws nothing; the motion must have passed validateMotion.
[[nodiscard]] TissueMotionState motionAt(const std::vector<Layer>& planned,
                                         const std::vector<LayerMotion>& motion, double x_tip_mm);

/// Moves `state` (and the contact points of `path` in the layers that moved) to the motion at
/// x_tip; true if anything changed. A first call on an empty state starts it at the planned
/// layers. A supported layer keeps the lateral displacement (and force) the state has: the
/// needle's equilibrium solves it. Without prescribed displacement (supports only) a started
/// state never changes here, and the call allocates nothing. Each contact point in a layer that moved is mapped affinely from the layer's old
/// extent to its new one and displaced laterally by the change of the layer's lateral
/// displacement; points outside every layer stay.
bool advanceMotion(const std::vector<Layer>& planned, const std::vector<LayerMotion>& motion,
                   double x_tip_mm, TissueMotionState& state, RestPath& path);

/// The layer holding x, [x_start, x_end) or its end if no later layer starts there; −1 if
/// none (how contact points are assigned to the moving layers).
[[nodiscard]] int layerHoldingMm(const std::vector<Layer>& layers, double x_mm);

/// Where the tissue point planned at (x, y) is now (the identity without motion or outside
/// every layer).
[[nodiscard]] std::array<double, 2> movedPoint(const std::vector<Layer>& planned,
                                               const TissueMotionState& state, double x_mm,
                                               double y_mm);

/// Each motion entry's displacement now.
[[nodiscard]] std::vector<LayerShift> layerShifts(const std::vector<Layer>& planned,
                                                  const std::vector<LayerMotion>& motion,
                                                  const TissueMotionState& state);

/// Empty if the motion is acceptable for these layers, else what is wrong, naming the field
/// as the phantom file does ("motion[1].layer: no layer named 'prostat'"): a known layer,
/// each at most once, finite values, |lateral| and |axial| at most 50 mm, 0 <= from <= to
/// within the tissue depth range, no axial motion of two touching layers, and every layer
/// keeping a positive thickness in order at full displacement; a support's stiffness finite
/// and in (0, kMaxSupportNPerMm], and no lateral_mm beside it.
[[nodiscard]] std::string validateMotion(const std::vector<Layer>& layers,
                                         const std::vector<LayerMotion>& motion);

/// The largest |lateral_mm| and |axial_mm| a motion entry may have.
inline constexpr double kMaxMotionMm = 50.0;
/// The stiffest lateral support a motion entry may have (N/mm): far beyond any tissue, so that
/// a "rigid" support can be tried, short of overflowing K·u.
inline constexpr double kMaxSupportNPerMm = 1e12;

}  // namespace needlelab
