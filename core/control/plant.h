#pragma once

#include "sim/needle_model.h"

namespace needlelab {

/// The simulated needle in tissue that a controller steers: the mechanics (a model, which
/// must outlive the plant), its state and the solver's scratch. It moves to commanded
/// inputs with the tissue's memory tracked (MODEL.md §5).
class Plant {
 public:
  explicit Plant(const NeedleModel& model) : model_(&model), ws_(model.makeWorkspace()) {}

  /// Straight needle with the tip at the skin, base and template at y_entry.
  void reset(double y_entry_mm) { state_ = model_->initialState(y_entry_mm); }
  /// Moves the inputs to u, sub-stepped (NeedleModel::moveTo); on failure the state stays
  /// at the last equilibrium.
  SolveReport moveTo(const Inputs& u) { return model_->moveTo(u, state_, ws_); }
  /// The fraction of the contact points placed from now on with the bevel turned (issue 28,
  /// the bevel input; error diffusion spreads them, BevelRotation).
  void setBevelTurnedFraction(double f) { state_.bevel.turned_fraction = f; }

  [[nodiscard]] const NeedleModel& model() const { return *model_; }
  [[nodiscard]] const SimState& state() const { return state_; }
  [[nodiscard]] const Inputs& inputs() const { return state_.inputs; }
  /// The true tip y = [x_tip, y_tip, k_tip].
  [[nodiscard]] TipState tip() const { return model_->tip(state_); }
  [[nodiscard]] StretchSummary stretch() const { return model_->stretchSummary(state_); }

 private:
  const NeedleModel* model_;
  SimState state_;
  Workspace ws_;
};

}  // namespace needlelab
