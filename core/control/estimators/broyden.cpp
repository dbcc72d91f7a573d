#include "control/estimators/broyden.h"

#include <cmath>

namespace needlelab {

namespace {

/// A sensor that misses the tip is asked again (another image) up to this many times.
constexpr int kProbeAttempts = 20;

bool measureAgain(const MeasureTip& measure, TipState& y) {
  for (int i = 0; i < kProbeAttempts; ++i) {
    if (measure(y)) return true;
  }
  return false;
}

/// Moves the plant to `to`, measures the tip there into `y`, and moves it back to where it
/// was; false with `why` (named by `what`) if a move fails or the sensor never sees the tip.
bool exploratoryMove(Plant& plant, const Inputs& to, const MeasureTip& measure, const char* what,
                     TipState& y, std::string& why) {
  const Inputs start = plant.inputs();
  const SolveReport there = plant.moveTo(to);
  const bool seen = there.converged && measureAgain(measure, y);
  const SolveReport back = plant.moveTo(start);
  if (!there.converged || !back.converged) {
    why = std::string(what) + " failed: " + (there.converged ? back.message : there.message);
    return false;
  }
  if (!seen) {
    why = std::string(what) + ": the sensor did not see the tip";
    return false;
  }
  return true;
}

}  // namespace

bool BroydenEstimator::reset(Plant& plant, const MeasureTip& measure, bool& moved,
                             std::string& why) {
  // J⁽⁰⁾ from data: one small move per input on the plant, each undone before the next.
  j_.setZero();
  moved = true;
  const Inputs start = plant.inputs();
  TipState y0;
  if (!measureAgain(measure, y0)) {
    why = "exploratory move: the sensor did not see the tip at the start";
    return false;
  }
  for (int c = 0; c < 3; ++c) {
    if (!inputs_[c]) continue;
    Inputs u = start;
    u[c] += probe_mm_;
    TipState y1;
    if (!exploratoryMove(plant, u, measure, "exploratory move", y1, why)) return false;
    j_.col(c) = (y1 - y0) / probe_mm_;
  }
  if (bevel_ && !probeBevel(plant, measure, why)) return false;
  return true;
}

bool BroydenEstimator::probeBevel(Plant& plant, const MeasureTip& measure, std::string& why) {
  // j_F⁽⁰⁾: one insertion step with every new point turned, one with none, each undone.
  j_bevel_.setZero();
  const Inputs start = plant.inputs();
  Inputs ahead = start;
  ahead[0] += bevel_probe_mm_;
  TipState y[2];
  for (int side = 0; side < 2; ++side) {
    plant.setBevelTurnedFraction(side == 0 ? 1.0 : 0.0);
    if (!exploratoryMove(plant, ahead, measure, "exploratory bevel move", y[side], why)) return false;
  }
  plant.setBevelTurnedFraction(0.0);
  j_bevel_ = y[0] - y[1];
  return true;
}

void BroydenEstimator::updateWithBevel(const Eigen::Vector3d& dx, double fraction,
                                       const Eigen::Vector3d& dy) {
  const double n2 = dx.squaredNorm() + fraction * fraction;
  if (std::sqrt(n2) <= min_step_mm_) return;
  const Eigen::Vector3d residual = dy - j_ * dx - j_bevel_ * fraction;
  j_ += residual * dx.transpose() / n2;
  j_bevel_ += residual * (fraction / n2);
}

void BroydenEstimator::update(const Eigen::Vector3d& dx, const Eigen::Vector3d& dy) {
  const double n2 = dx.squaredNorm();
  if (std::sqrt(n2) > min_step_mm_) j_ += (dy - j_ * dx) * dx.transpose() / n2;
}

}  // namespace needlelab
